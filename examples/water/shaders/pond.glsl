// What every pass of the pond demo shares: the uniform block, the textures, world <-> texture mapping,
// the sky, the terrain's shape and shading.
#ifndef POND_GLSL
#define POND_GLSL
#extension GL_GOOGLE_include_directive : require
#include "pond_interface.h"
#include "glint/water_surface.glsl"

layout(set = 0, binding = 0, std140) uniform Uniforms { PondUniforms u; };
layout(set = 0, binding = 1) uniform sampler2D surfaceTexture;  // WaveSim's published surface
layout(set = 0, binding = 2) uniform sampler2D terrainTexture;  // terrain: r = height, g = rock
layout(set = 0, binding = 3) uniform sampler2D causticsTexture; // light on the floor relative to flat water
layout(set = 0, binding = 4) uniform sampler2D normalMips;      // the water's normals, Toksvig-averaged mips

const float kAirToWater = 1.0 / 1.333;

vec2 uvFromWorld(vec2 xz) { return xz / (2.0 * u.water.x) + 0.5; }
vec2 worldFromUv(vec2 uv) { return (uv * 2.0 - 1.0) * u.water.x; }

// The terrain texture covers a larger square than the water.
vec2 terrainUvFromWorld(vec2 xz) { return xz / (2.0 * u.caustics.z) + 0.5; }
vec2 worldFromTerrainUv(vec2 uv) { return (uv * 2.0 - 1.0) * u.caustics.z; }

float terrainHeightAt(vec2 xz) { return textureLod(terrainTexture, terrainUvFromWorld(xz), 0.0).r; }

vec3 terrainNormalAt(vec2 xz) {
  vec2 texel = 2.0 * u.caustics.z / vec2(textureSize(terrainTexture, 0));
  float hx = terrainHeightAt(xz + vec2(texel.x, 0)) - terrainHeightAt(xz - vec2(texel.x, 0));
  float hz = terrainHeightAt(xz + vec2(0, texel.y)) - terrainHeightAt(xz - vec2(0, texel.y));
  return normalize(vec3(-hx, 2.0 * texel.x, -hz));
}

vec3 sunDirection() { return u.sunDirection.xyz; }

// The published surface at uv through glint's own include: x = height above the rest level, yzw =
// unit normal (world, y up). The include's plane starts at its local origin; the pond's is centred.
vec4 surfaceAt(vec2 uv) {
  GlintWaterVertex water = glintWaterSurface(surfaceTexture, uv, vec2(2.0 * u.water.x), 1.0);
  return vec4(water.position.y, water.normal);
}

// A clear afternoon sky with a sun disk; the water reflects the same function.
vec3 sky(vec3 direction) {
  direction = normalize(direction);
  float up = max(direction.y, 0.0);
  vec3 horizon = vec3(0.58, 0.72, 0.90);
  vec3 zenith = vec3(0.12, 0.30, 0.68);
  vec3 color = mix(horizon, zenith, pow(up, 0.45));
  float sunCosine = max(dot(direction, sunDirection()), 0.0);
  color += vec3(1.0, 0.85, 0.6) * (0.25 * pow(sunCosine, 8.0) + 0.6 * pow(sunCosine, 64.0));
  color += vec3(1.0, 0.95, 0.85) * 40.0 * smoothstep(0.9995, 0.9998, sunCosine);
  if (direction.y < 0.0) color = mix(horizon, vec3(0.35, 0.38, 0.35), min(-direction.y * 4.0, 1.0));
  return color;
}

float hash12(vec2 p) {
  vec3 p3 = fract(vec3(p.xyx) * 0.1031);
  p3 += dot(p3, p3.yzx + 33.33);
  return fract((p3.x + p3.y) * p3.z);
}

float valueNoise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  vec2 w = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash12(i), hash12(i + vec2(1, 0)), w.x), mix(hash12(i + vec2(0, 1)), hash12(i + vec2(1, 1)), w.x), w.y);
}

float rockAt(vec2 xz) { return textureLod(terrainTexture, terrainUvFromWorld(xz), 0.0).g; }

// Sand with pebbles under water and on the beach, grass on the banks, rock on the boulders.
vec3 terrainAlbedo(vec3 p, vec3 n) {
  float grain = 0.75 + 0.25 * valueNoise(p.xz * 90.0);
  float pebbles = smoothstep(0.62, 0.78, valueNoise(p.xz * 28.0 + 7.0));
  vec3 sand = vec3(0.78, 0.68, 0.48) * grain;
  sand = mix(sand, vec3(0.52, 0.48, 0.42) * (0.8 + 0.4 * valueNoise(p.xz * 160.0)), pebbles * 0.8);
  vec3 grass = vec3(0.22, 0.42, 0.14) * (0.7 + 0.5 * valueNoise(p.xz * 60.0));
  vec3 rock = vec3(0.42, 0.40, 0.38) * (0.7 + 0.4 * valueNoise(p.xz * 45.0 + 3.0));
  vec3 color = mix(sand, grass, smoothstep(0.07, 0.09, p.y));
  float rocky = max(rockAt(p.xz), 1.0 - smoothstep(0.45, 0.7, n.y));
  return mix(color, rock, rocky);
}

// Light on a terrain point: direct sun above the water; below it the sun refracted through the
// surface (the caustics texture holds how much the waves concentrate it) and absorbed on the way down.
vec3 shadeTerrain(vec3 p, vec3 n) {
  vec3 albedo = terrainAlbedo(p, n);
  vec3 sun = vec3(1.0, 0.95, 0.85) * u.sunDirection.w;
  vec3 ambient = vec3(0.30, 0.36, 0.45);
  float level = u.water.y;
  if (p.y >= level) return albedo * (ambient + sun * max(dot(n, sunDirection()), 0.0));
  vec3 refracted = -refract(-sunDirection(), vec3(0, 1, 0), kAirToWater);
  float depth = level - p.y;
  vec3 transmittance = exp(-vec3(1.2, 0.45, 0.30) * depth / max(refracted.y, 0.2));
  float caustic = texture(causticsTexture, uvFromWorld(p.xz)).r;
  return albedo * (ambient * transmittance + sun * transmittance * caustic * max(dot(n, refracted), 0.0));
}

// Where a ray from `origin` along `direction` (pointing down) meets the terrain: a march down to the
// deepest floor, then a bisection. The pond is at most 0.45 deep, so the march is short.
vec3 traceTerrain(vec3 origin, vec3 direction) {
  float far = (origin.y + 0.45) / max(-direction.y, 0.05);
  float t = 0.0, step = far / 20.0;
  float previous = 0.0;
  for (int i = 0; i < 21; ++i) {
    vec3 p = origin + direction * t;
    if (p.y <= terrainHeightAt(p.xz)) {
      float lo = previous, hi = t;
      for (int j = 0; j < 5; ++j) {
        float mid = 0.5 * (lo + hi);
        vec3 q = origin + direction * mid;
        if (q.y <= terrainHeightAt(q.xz)) hi = mid; else lo = mid;
      }
      return origin + direction * hi;
    }
    previous = t;
    t += step;
  }
  return origin + direction * far;
}

// A filmic curve (Narkowicz's fit of ACES): keeps colours saturated and rolls the sun's glint off
// smoothly instead of clipping it.
vec3 toneMap(vec3 color) {
  color *= u.water.w;
  return clamp(color * (2.51 * color + 0.03) / (color * (2.43 * color + 0.59) + 0.14), 0.0, 1.0);
}

#endif
