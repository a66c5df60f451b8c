// What both Toksvig mip paths share (toksvig_mips_per_level.comp, toksvig_mips_single_pass.comp): the
// variant constants, the decode of a base texel, and what one averaged texel becomes in each output.
// The contract is glint/toksvig_mip_generator.h and glint/reference/toksvig_mips.h; the formulas are
// glint/toksvig.glsl's.
#ifndef GLINT_TOKSVIG_MIPS_COMMON_GLSL
#define GLINT_TOKSVIG_MIPS_COMMON_GLSL

#include "glint/toksvig.glsl"
#include "shader_interface.h"

// Specialization constants pick what changes the shader's shape (what is read and written); choices
// that only change a value (the green sign, renormalization, the roughness unit) are push constants,
// so that they do not multiply the pipelines a device compiles.
layout(constant_id = 0) const uint kDecode = kToksvigDecodeUnormXyz;
layout(constant_id = 1) const uint kRoughness = kToksvigRoughnessNone;
layout(constant_id = 2) const bool kWriteFactor = false;

layout(push_constant) uniform Block { ToksvigMipConstants pushed; };
ToksvigMipConstants pc;  // = pushed, read once at the top of main (shader_interface.h says why)

uint mipSize(uint size, uint level) { return max(size >> level, 1u); }

// Base texels along an axis that texel i of `level` covers: 2^level, except the level's last texel,
// which also takes what floor sizing leaves over (reference::mipFootprint).
uint footprintSize(uint size, uint level, uint i) {
  return i + 1u == mipSize(size, level) ? size - (i << level) : (1u << level);
}

float footprintArea(uint level, uvec2 p) {
  return float(footprintSize(pc.width, level, p.x)) * float(footprintSize(pc.height, level, p.y));
}

// The decoded base normal (glint/normal_map.h) from a texel as the sampler returns it (UNORM formats
// as c / (2^bits - 1)).
vec3 decodeNormal(vec4 texel) {
  vec3 n;
  if (kDecode == kToksvigDecodeFloatXyz) {
    n = texel.xyz;
  } else if (kDecode == kToksvigDecodeUnormXy) {
    n.xy = texel.xy * 2.0 - 1.0;
    n.z = sqrt(max(1.0 - dot(n.xy, n.xy), 0.0));
  } else {
    n = texel.xyz * 2.0 - 1.0;
  }
  n.y *= pc.greenSign;
  if (kDecode != kToksvigDecodeFloatXyz) {
    // UNORM codes give finite components, none exactly 0 (2c/(2^b - 1) - 1 never is), so |n| > 0.
    if (pc.renormalize != 0u) n *= inversesqrt(dot(n, n));
  } else if (any(isnan(n)) || any(isinf(n))) {
    n = vec3(0.0);
  } else {
    // Scaled by the largest component first, so a finite but huge float normal cannot overflow.
    float largest = max(max(abs(n.x), abs(n.y)), abs(n.z));
    if (largest > 0.0 && pc.renormalize != 0u) {
      vec3 scaled = n / largest;
      n = scaled / length(scaled);
    }
  }
  return n;
}

#ifndef GLINT_TOKSVIG_PACKED_SOURCE
// Read with texelFetch: the sampler is never used to filter.
layout(binding = 0) uniform sampler2D sourceMap;
layout(binding = 1) uniform sampler2D roughnessMap;  // the source again when there is no roughness map

// xyz: the decoded base normal; w: the base alpha^2 when a roughness map is read.
vec4 decodeBase(ivec2 p) {
  vec3 n = decodeNormal(texelFetch(sourceMap, p, 0));
  float alphaSquared = 0.0;
  if (kRoughness == kToksvigRoughnessMap) {
    float roughness = texelFetch(roughnessMap, p, 0)[pc.roughnessChannel];
    roughness = isnan(roughness) || isinf(roughness) ? 1.0 : clamp(roughness, 0.0, 1.0);
    float alpha = pc.roughnessIsPerceptual != 0u ? roughness * roughness : roughness;
    alphaSquared = alpha * alpha;
  }
  return vec4(n, alphaSquared);
}
#endif

// mean: the average over a texel's footprint of decodeBase (fp32). The outputs:
// normals (Na, 1 - |Na|), computed before fp16 storage so the shortening keeps its precision.
vec4 normalTexel(vec4 mean) { return vec4(mean.xyz, 1.0 - length(mean.xyz)); }
// (ft, ft s)
vec4 factorTexel(vec4 mean) {
  float ft = toksvigFactor(length(mean.xyz), pc.exponent);
  return vec4(ft, ft * pc.exponent, 0.0, 0.0);
}
// alpha'
vec4 alphaTexel(vec4 mean) {
  float alpha = kRoughness == kToksvigRoughnessMap ? sqrt(max(mean.w, 0.0)) : pc.baseAlpha;
  return vec4(toksvigGgxAlpha(alpha, length(mean.xyz)), 0.0, 0.0, 0.0);
}

#endif
