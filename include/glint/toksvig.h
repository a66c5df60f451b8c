// glint/toksvig.h: the Toksvig formulas and the conventions every part of glint uses for them.
//
// These plain functions are the single C++ statement of the math. shaders/include/glint/toksvig.glsl
// states the same math in GLSL, each function named with a toksvig prefix (variance is toksvigVariance,
// ggxAlpha is toksvigGgxAlpha, normalFromMip is toksvigNormalFromMip, ...) and with one more overload,
// toksvigSpecular(Na, H, s) from the vectors; clampLength, specularFromDots and blinnPhongNormalization
// are C++ only.
// tests/test_specular_lut.cpp holds each GLSL function to its C++ counterpart on the GPU.
//
// Conventions:
// - Na is the average of unit normals (a mip texel of a normal map averaged WITHOUT renormalizing).
//   r = |Na| in [0, 1]: 1 where the normals agree, smaller where they disagree.
// - Toksvig variance: sigma2 = (1 - r) / r (infinite at r = 0).
// - Blinn-Phong exponent s > 0. Toksvig factor ft = 1 / (1 + s * sigma2) = r / (r + s (1 - r)), computed
//   in the second form so r = 0 gives ft = 0 without a division by zero. r is clamped to [0, 1] first, so
//   ft <= 1 (8-bit decoded normals can be a little longer than 1: glint/normal_map.h).
// - Filtered specular: spec = ft * (max(Na.H, 0) / r)^(ft * s); 0 when r = 0. Not energy-normalized;
//   multiply by blinnPhongNormalization(ft * s) / blinnPhongNormalization(s) = (1 + ft s)/(1 + s) when the
//   lobe must keep its normalized energy (ft alone is that ratio's large-s limit).
// - GGX: alpha is the GGX roughness parameter (the alpha in D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2),
//   i.e. "perceptual roughness" squared). The Toksvig form adds the variance to alpha^2:
//   alpha'^2 = alpha^2 + 2 sigma2, clamped to 1. Equivalent Blinn-Phong exponent: s = 2 / alpha^2 - 2.
#pragma once

#include <algorithm>
#include <cmath>

namespace glint::toksvig {

inline float clampLength(float r) { return std::clamp(r, 0.0f, 1.0f); }

// r = |Na| of a texel fetched from ToksvigMipGenerator::normalMips(), (x, y, z, a) with a = 1 - |Na|:
// 1 - a carries the shortening within each texel at full precision, and the length of (x, y, z) the
// spread between the texels a bilinear or trilinear fetch blends (it averages a); the shorter wins.
// fp16 storage shortens each of x, y, z by up to 2^-10 of itself (toward zero, which Vulkan allows; a
// subnormal component, below 2^-14, by up to 6e-8), so the length is divided by 1 - 2^-10 (times
// 1.000977517) first: on one texel r is then 1 - a, where the rounded length alone took a third off
// ft at s = 1024 (0.68 for a flat texel on lavapipe). The price: a spread between blended texels
// smaller than about 2^-10 of |Na| no longer shortens r (two texels 3 degrees apart: ft 1 instead of
// 0.74 at s = 1024); the coarser level's a, which trilinear filtering blends in, still carries it.
inline float lengthFromMip(float x, float y, float z, float a) {
  return std::min(1.0f - a, std::sqrt(x * x + y * y + z * z) * 1.000977517f);
}

// Na of a normalMips() texel at the length lengthFromMip gives it: the stored direction scaled to r, so
// that Na.H / r is the stored direction's cosine (the stored length, short by up to 2^-10, would lower
// it and the highlight by about s ft 2^-10 of itself). (0, 0, 0) where the stored vector is.
struct MipNormal {
  float x = 0.0f, y = 0.0f, z = 0.0f;
};
inline MipNormal normalFromMip(float x, float y, float z, float a) {
  const float stored = std::sqrt(x * x + y * y + z * z);
  if (!(stored > 0.0f)) return {};
  const float scale = lengthFromMip(x, y, z, a) / stored;
  return {x * scale, y * scale, z * scale};
}

// sigma2 = (1 - r) / r; +infinity at r = 0.
inline float variance(float r) {
  r = clampLength(r);
  return r > 0.0f ? (1.0f - r) / r : INFINITY;
}

// ft = 1 / (1 + s sigma2), in [0, 1].
inline float factor(float r, float s) {
  r = clampLength(r);
  return r / (r + s * (1.0f - r));
}

// The same highlight from the cosine t = Na.H / r, already divided (clamped to [0, 1]): what a table
// indexed by the cosine bakes, without forming Na.H = t r, which underflows for tiny t and r.
inline float specularFromCosine(float cosine, float r, float s) {
  r = clampLength(r);
  if (r <= 0.0f) return 0.0f;
  const float ft = factor(r, s);
  return ft * std::pow(std::clamp(cosine, 0.0f, 1.0f), ft * s);
}

// ft * (max(Na.H, 0) / r)^(ft s): the Toksvig-filtered Blinn-Phong highlight.
inline float specular(float nDotH, float r, float s) {
  r = clampLength(r);
  if (r <= 0.0f) return 0.0f;
  return specularFromCosine(std::max(nDotH, 0.0f) / r, r, s);
}

// The same highlight from the LUT's coordinates: x = Na.H, y = Na.Na (= r^2).
inline float specularFromDots(float nDotH, float nDotN, float s) {
  return specular(nDotH, std::sqrt(std::max(nDotN, 0.0f)), s);
}

// (s + 1): the factor that normalizes a Blinn-Phong lobe max(N.H, 0)^s up to the constant 1/(2 pi)
// (the (s + 2)/(2 pi) and (s + 8)/(8 pi) variants differ only in constants).
inline float blinnPhongNormalization(float s) { return s + 1.0f; }

// Blinn-Phong exponent <-> GGX alpha (alpha^2 = 2 / (s + 2)).
inline float exponentFromAlpha(float alpha) { return 2.0f / std::max(alpha * alpha, 1e-8f) - 2.0f; }
inline float alphaFromExponent(float s) { return std::sqrt(2.0f / (s + 2.0f)); }

// alpha'^2 = alpha^2 + 2 sigma2, clamped to 1: the GGX roughness that carries the normals' spread.
inline float ggxAlphaSquared(float alpha, float r) {
  const float sigma2 = variance(r);
  return std::min(alpha * alpha + 2.0f * sigma2, 1.0f);
}
inline float ggxAlpha(float alpha, float r) { return std::sqrt(ggxAlphaSquared(alpha, r)); }

}  // namespace glint::toksvig
