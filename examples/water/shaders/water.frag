#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
#include "glint/toksvig.glsl"
// Per-pixel normals from the bilinearly filtered surface; Fresnel (Schlick, F0 = 0.02) between the
// reflected sky and the refracted floor, absorbed and scattered by the water on the way; the sun's
// highlight on top.
layout(location = 0) in vec3 worldPosition;
layout(location = 1) in vec2 surfaceUv;
layout(location = 0) out vec4 color;
void main() {
  vec3 n = normalize(surfaceAt(surfaceUv).yzw);
  vec3 toEye = normalize(u.cameraPosition.xyz - worldPosition);
  if (dot(n, toEye) < 0.0) n = normalize(n - 2.0 * dot(n, toEye) * toEye * 0.5);
  float cosine = max(dot(n, toEye), 0.0);
  float fresnel = 0.02 + 0.98 * pow(1.0 - cosine, 5.0);

  vec3 reflected = reflect(-toEye, n);
  reflected.y = abs(reflected.y);
  vec3 reflection = sky(reflected);

  vec3 refracted = refract(-toEye, n, kAirToWater);
  vec3 floorPoint = traceTerrain(worldPosition, refracted);
  float travelled = length(floorPoint - worldPosition);
  vec3 floorColor = shadeTerrain(floorPoint, terrainNormalAt(floorPoint.xz));
  vec3 absorbed = exp(-vec3(3.2, 1.2, 0.9) * travelled);
  vec3 deepWater = vec3(0.02, 0.10, 0.13);
  vec3 refraction = floorColor * absorbed + deepWater * (1.0 - absorbed);

  vec3 h = normalize(toEye + sunDirection());
  // Normalized Blinn-Phong: (s + 8) / (8 pi) keeps the highlight's energy as s changes. Far away a
  // pixel covers many cells whose normals disagree; the mip chain's average Na (not renormalized)
  // widens and dims the lobe by Toksvig's factor instead of letting single cells sparkle.
  float s = u.water.z;
  float lobe;
  if (u.caustics.w > 0.5) {
    vec4 texel = texture(normalMips, surfaceUv);                // trilinear over the chain
    vec3 na = toksvigNormalFromMip(texel).rbg;                  // at |Na| = r; tangent space to world (y up)
    lobe = toksvigSpecular(na, h, s);                           // r = length(na)
  } else {
    lobe = pow(max(dot(n, h), 0.0), s);
  }
  float highlight = lobe * (s + 8.0) / (8.0 * 3.14159265);
  vec3 sun = vec3(1.0, 0.95, 0.85) * u.sunDirection.w;
  vec3 result = mix(refraction, reflection, fresnel) + sun * highlight * fresnel;
  color = vec4(toneMap(result), 1.0);
}
