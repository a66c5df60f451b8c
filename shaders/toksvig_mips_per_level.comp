#version 460
#extension GL_GOOGLE_include_directive : require
#include "toksvig_mips_common.glsl"

// One dispatch per level: an invocation computes texel p of level pc.level as the area-weighted average
// of its 1 to 3 x 1 to 3 children of the level below (the base, decoded, for level 1; fp32 averages
// kept in `averagesBelow` above that). Weights are the children's footprint areas, so each level is the
// plain average of the base texels it covers. Level 0 is the decoded base itself.
layout(local_size_x = kToksvigMipGroupSize, local_size_y = kToksvigMipGroupSize) in;

layout(binding = 2, rgba16f) uniform writeonly image2D normalLevel;
layout(binding = 3, rg16f) uniform writeonly image2D factorLevel;
layout(binding = 4, r16f) uniform writeonly image2D alphaLevel;
// fp32 (Na.xyz, mean alpha^2) of level - 1 and of level, so no level is averaged from fp16-rounded values.
layout(binding = 5, rgba32f) uniform readonly image2D averagesBelow;
layout(binding = 6, rgba32f) uniform writeonly image2D averages;

vec4 child(uint level, uvec2 c) {
  return level == 1u ? decodeBase(ivec2(c)) : imageLoad(averagesBelow, ivec2(c));
}

void main() {
  pc = pushed;
  uvec2 p = gl_GlobalInvocationID.xy;
  uint level = pc.level;
  uvec2 size = uvec2(mipSize(pc.width, level), mipSize(pc.height, level));
  if (p.x >= size.x || p.y >= size.y) return;

  vec4 mean;
  if (level == 0u) {
    mean = decodeBase(ivec2(p));
  } else {
    uvec2 below = uvec2(mipSize(pc.width, level - 1u), mipSize(pc.height, level - 1u));
    // Children 2p and 2p + 1; the last texel of an odd-sized axis also takes child 2p + 2.
    uvec2 first = 2u * p;
    uvec2 end = uvec2(p.x + 1u == size.x ? below.x : first.x + 2u, p.y + 1u == size.y ? below.y : first.y + 2u);
    vec4 sum = vec4(0.0);
    float weights = 0.0;
    for (uint y = first.y; y < end.y; ++y) {
      for (uint x = first.x; x < end.x; ++x) {
        float weight = footprintArea(level - 1u, uvec2(x, y));
        sum += weight * child(level, uvec2(x, y));
        weights += weight;
      }
    }
    mean = sum / weights;
    imageStore(averages, ivec2(p), mean);
  }
  imageStore(normalLevel, ivec2(p), normalTexel(mean));
  if (kWriteFactor) imageStore(factorLevel, ivec2(p), factorTexel(mean));
  if (kRoughness != kToksvigRoughnessNone) imageStore(alphaLevel, ivec2(p), alphaTexel(mean));
}
