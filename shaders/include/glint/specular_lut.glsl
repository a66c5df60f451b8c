// glint/specular_lut.glsl: looking up the Toksvig specular tables that SpecularLutBaker bakes
// (glint/specular_lut.h). Both layouts and their conventions are stated in glint/reference/specular_lut.h,
// whose CPU reference these functions match (a GPU test holds them together):
// - x = nDotH = dot(Na, H) and y = nDotN = dot(Na, Na) of the unnormalized averaged normal Na (from a
//   normalMips() texel, Na = toksvigNormalFromMip(texel) of glint/toksvig.glsl: nDotN = r * r with
//   r = toksvigLengthFromMip(texel));
// - the table is a sampler2DArray (one layer per exponent, in SpecularLutDesc::exponents order) with
//   SpecularLutBaker's sampler: bilinear, clamp to edge, no mips;
// - texel centres sit on the end points of each axis, so table coordinates ab in [0, 1]^2 sample at
//   (ab (size - 1) + 0.5) / size.
// The value returned is toksvigSpecular(nDotH, sqrt(nDotN), s) of glint/toksvig.glsl, up to the layout's
// measured error (README, "Specular LUT").
#ifndef GLINT_SPECULAR_LUT_GLSL
#define GLINT_SPECULAR_LUT_GLSL

#include "toksvig.glsl"

// The warped layout's octave range: the cosine axis ends at 2^-126, the smallest normal float.
const float kToksvigLutMaxOctaves = 126.0;

vec2 toksvigLutTexcoord(vec2 ab, vec2 size) { return (ab * (size - 1.0) + 0.5) / size; }

// The seed's layout: a = nDotH along the width, b = nDotN along the height. No ALU beyond the fetch.
float toksvigSpecularLutSeed(sampler2DArray lut, int layer, float nDotH, float nDotN) {
  vec2 ab = clamp(vec2(nDotH, nDotN), 0.0, 1.0);
  return texture(lut, vec3(toksvigLutTexcoord(ab, vec2(textureSize(lut, 0).xy)), float(layer))).r;
}

// 1 - 1/sqrt(1 + 126 s): the a = 1 end of the warped cosine axis before normalization.
float toksvigLutCosineRange(float s) { return 1.0 - 1.0 / sqrt(1.0 + kToksvigLutMaxOctaves * s); }

// The warped layout's table coordinates of (nDotH, nDotN) for exponent s:
//   z = -log2(max(t, 2^-126)) with t = nDotH / sqrt(nDotN), a = (1 - 1/sqrt(1 + s z)) / (1 - 1/sqrt(1 + 126 s)),
//   b = sqrt(toksvigFactor(sqrt(nDotN), s)).
vec2 toksvigLutWarpedCoordinates(float nDotH, float nDotN, float s) {
  float r = sqrt(clamp(nDotN, 0.0, 1.0));
  float cosine = r > 0.0 ? min(max(nDotH, 0.0) / r, 1.0) : 0.0;
  float octaves = -log2(max(cosine, uintBitsToFloat(0x00800000u)));  // 2^-126
  return vec2((1.0 - 1.0 / sqrt(1.0 + s * octaves)) / toksvigLutCosineRange(s), sqrt(toksvigFactor(r, s)));
}

// The inverse, for baking: the (cosine, |Na|) that table coordinates ab stand for.
vec2 toksvigLutWarpedCosineAndLength(vec2 ab, float s) {
  float remaining = 1.0 - ab.x * toksvigLutCosineRange(s);
  float octaves = (1.0 / (remaining * remaining) - 1.0) / s;
  float factor = ab.y * ab.y;
  return vec2(exp2(-min(octaves, kToksvigLutMaxOctaves)), s * factor / (1.0 - factor + s * factor));
}

// glint's warped layout: texels where the highlight is, max error under 1e-3 for every s in 1..512 at
// 128 x 128. s must be the exponent the layer was baked for. Costs rsqrt, log2, rsqrt, rcp and sqrt: more
// ALU than toksvigSpecular itself; use it where the table is what the engine wants (e.g. one layout for both
// paths) or to compare with the analytic path.
float toksvigSpecularLutWarped(sampler2DArray lut, int layer, float nDotH, float nDotN, float s) {
  if (nDotH <= 0.0 || nDotN <= 0.0) return 0.0;
  vec2 ab = toksvigLutWarpedCoordinates(nDotH, nDotN, s);
  return texture(lut, vec3(toksvigLutTexcoord(ab, vec2(textureSize(lut, 0).xy)), float(layer))).r;
}

#endif
