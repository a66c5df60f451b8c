#version 460
#extension GL_GOOGLE_include_directive : require
// glint-toksvig-compare's image: a large plane carrying a tiled normal map under a low sun, seen at a grazing
// angle, ray traced per pixel (no rasterizer). Four panels side by side, one per invocation's panel index:
//   0 renormalized mips (before), 1 Toksvig through the LUT, 2 Toksvig analytic, 3 supersampled ground truth
//   (gtSide^2 stratified samples per pixel, each the base texel under it, nearest).
// Panels 0..2 take the mip level from the uv footprint of the pixel (its neighbours' rays), trilinear.
#include "glint/specular_lut.glsl"
#include "glint/toksvig.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D normalMips;   // ToksvigMipGenerator::normalMips(), repeat, trilinear
layout(set = 0, binding = 1) uniform sampler2DArray lut;     // SpecularLutBaker (warped)
layout(set = 0, binding = 2, rgba8) uniform writeonly image2D target;

layout(push_constant) uniform Push {
  int panelWidth;
  int panelHeight;
  int gtSide;
  int lutLayer;
  float exponent;
  float tilesPerUnit;   // map repeats per world unit
  float cameraHeight;
  float pitch;          // radians, negative looks down
  float tanHalfFov;     // vertical
  float sunElevation;   // radians
  float sunAzimuth;     // radians, 0 = straight ahead (-z)
  float exposure;
} pc;

const float kPi = 3.14159265358979;

// The ray through panel pixel coordinate p (pixel centres at +0.5), camera at (0, h, 0) looking toward -z.
vec3 rayDirection(vec2 p) {
  vec2 ndc = vec2(2.0 * p.x / float(pc.panelWidth) - 1.0, 1.0 - 2.0 * p.y / float(pc.panelHeight));
  float aspect = float(pc.panelWidth) / float(pc.panelHeight);
  vec3 d = normalize(vec3(ndc.x * aspect * pc.tanHalfFov, ndc.y * pc.tanHalfFov, -1.0));
  float c = cos(pc.pitch), s = sin(pc.pitch);
  return vec3(d.x, c * d.y - s * d.z, s * d.y + c * d.z);
}

// Plane y = 0: the hit's map uv (unwrapped) or a negative distance for a ray that misses.
bool hitPlane(vec3 d, out vec2 uv) {
  if (d.y >= -1e-6) return false;
  float t = pc.cameraHeight / -d.y;
  vec3 x = vec3(0.0, pc.cameraHeight, 0.0) + t * d;
  uv = vec2(x.x, -x.z) * pc.tilesPerUnit;  // tangent +x, bitangent -z (away from the camera)
  return true;
}

// Tangent space (x, y, z) -> world: T = +x, B = -z, N = +y.
vec3 toWorld(vec3 n) { return vec3(n.x, n.z, -n.y); }

vec3 sunDirection() {
  float ce = cos(pc.sunElevation);
  return vec3(ce * sin(pc.sunAzimuth), sin(pc.sunElevation), -ce * cos(pc.sunAzimuth));
}

vec3 sky(vec3 d) { return mix(vec3(0.55, 0.65, 0.8), vec3(0.2, 0.35, 0.65), clamp(d.y * 3.0, 0.0, 1.0)); }

// What every panel shares: a dim diffuse term on the macro normal, so that panels differ only in specular.
vec3 shade(float specular) {
  vec3 l = sunDirection();
  return vec3(0.04, 0.045, 0.05) + 0.08 * max(l.y, 0.0) + pc.exposure * specular * vec3(1.0, 0.9, 0.75);
}

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (pixel.x >= 4 * pc.panelWidth || pixel.y >= pc.panelHeight) return;
  int panel = pixel.x / pc.panelWidth;
  vec2 p = vec2(pixel.x - panel * pc.panelWidth, pixel.y) + 0.5;
  vec3 d = rayDirection(p);
  vec2 uv;
  vec3 color;
  vec3 l = sunDirection();
  float s = pc.exponent;
  if (!hitPlane(d, uv)) {
    color = sky(d);
  } else if (panel == 3) {
    ivec2 size = textureSize(normalMips, 0);
    float sum = 0.0;
    int n = 0;
    for (int j = 0; j < pc.gtSide; ++j)
      for (int i = 0; i < pc.gtSide; ++i) {
        // Stratified, with a hashed jitter inside each stratum.
        uint hsh = uint(pixel.x * 73856093) ^ uint(pixel.y * 19349663) ^ uint((j * pc.gtSide + i) * 83492791);
        hsh = (hsh ^ (hsh >> 13)) * 0x5bd1e995u;
        vec2 jitter = vec2(float(hsh & 0xffffu), float(hsh >> 16)) / 65536.0;
        vec2 q = p - 0.5 + (vec2(i, j) + jitter) / float(pc.gtSide);
        vec3 dq = rayDirection(q);
        vec2 uq;
        if (!hitPlane(dq, uq)) continue;
        ivec2 texel = ivec2(floor(fract(uq) * vec2(size))) % size;
        vec3 nb = toWorld(texelFetch(normalMips, texel, 0).rgb);
        vec3 h = normalize(l - dq);
        sum += pow(max(dot(nb, h), 0.0), s);
        ++n;
      }
    color = shade(n > 0 ? sum / float(n) : 0.0);
  } else {
    // The uv footprint of the pixel from its right and lower neighbours' rays.
    vec2 ux, uy;
    float lod = 0.0;
    if (hitPlane(rayDirection(p + vec2(1.0, 0.0)), ux) && hitPlane(rayDirection(p + vec2(0.0, 1.0)), uy)) {
      vec2 size = vec2(textureSize(normalMips, 0));
      float footprint = max(length((ux - uv) * size), length((uy - uv) * size));
      lod = log2(max(footprint, 1e-6));
    } else {
      lod = float(textureQueryLevels(normalMips) - 1);
    }
    vec4 texel = textureLod(normalMips, uv, lod);
    vec3 h = normalize(l - d);
    vec3 na = toWorld(texel.rgb);
    float spec;
    if (panel == 0) {
      spec = pow(max(dot(normalize(na), h), 0.0), s);
    } else {
      // Filtering blends the texels' shortening (alpha) and the spread between them (length of rgb);
      // Na at its length r: r = |Na| and Na.H as the LUT and the analytic form expect them.
      vec3 naAtR = toWorld(toksvigNormalFromMip(texel));
      float r = length(naAtR), nDotH = dot(naAtR, h);
      spec = panel == 1 ? toksvigSpecularLutWarped(lut, pc.lutLayer, nDotH, r * r, s) : toksvigSpecular(nDotH, r, s);
    }
    color = shade(spec);
  }
  // A simple filmic curve, then sRGB-ish gamma for the 8-bit PNG.
  color = color / (1.0 + color);
  imageStore(target, pixel, vec4(pow(color, vec3(1.0 / 2.2)), 1.0));
}
