#version 460
#extension GL_GOOGLE_include_directive : require
// Runs every function of glint/toksvig.glsl and glint/specular_lut.glsl on a list of cases, so a test can
// hold the GLSL that engines include to the C++ reference (tests/test_specular_lut.cpp).
#include "shader_interface.h"
#include "glint/specular_lut.glsl"

layout(local_size_x = kToksvigFunctionsGroupSize) in;

struct Case {
  vec3 na;  // unnormalized averaged normal
  float s;
  vec3 h;  // half vector
  float alpha;
  float nDotH;  // computed on the host, so the scalar functions get the very same inputs as the C++
  float nDotN;
  int layer;
  float cosine;
};
layout(std430, binding = 0) readonly buffer Cases { Case cases[]; };
layout(std430, binding = 1) writeonly buffer Results { float results[]; };
layout(binding = 2) uniform sampler2DArray seedLut;
layout(binding = 3) uniform sampler2DArray warpedLut;
layout(push_constant) uniform Block { ToksvigFunctionsConstants pc; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  Case c = cases[i];
  float r = sqrt(c.nDotN);
  uint o = i * kToksvigFunctionsOutputs;
  results[o + 0] = toksvigVariance(r);
  results[o + 1] = toksvigFactor(r, c.s);
  results[o + 2] = toksvigSpecular(c.nDotH, r, c.s);
  results[o + 3] = toksvigSpecular(c.na, c.h, c.s);
  results[o + 4] = toksvigSpecularFromCosine(c.cosine, r, c.s);
  results[o + 5] = toksvigExponentFromAlpha(c.alpha);
  results[o + 6] = toksvigAlphaFromExponent(c.s);
  results[o + 7] = toksvigGgxAlphaSquared(c.alpha, r);
  results[o + 8] = toksvigGgxAlpha(c.alpha, r);
  results[o + 9] = toksvigSpecularLutSeed(seedLut, c.layer, c.nDotH, c.nDotN);
  results[o + 10] = toksvigSpecularLutWarped(warpedLut, c.layer, c.nDotH, c.nDotN, c.s);
  vec2 ab = toksvigLutWarpedCoordinates(c.nDotH, c.nDotN, c.s);
  results[o + 11] = ab.x;
  results[o + 12] = ab.y;
  vec2 back = toksvigLutWarpedCosineAndLength(ab, c.s);
  results[o + 13] = back.x;
  results[o + 14] = back.y;
  results[o + 15] = toksvigLengthFromMip(vec4(c.na, 0.1 * c.alpha));
  vec3 mipNormal = toksvigNormalFromMip(vec4(c.na, 0.1 * c.alpha));
  results[o + 16] = mipNormal.x;
  results[o + 17] = mipNormal.y;
  results[o + 18] = mipNormal.z;
}
