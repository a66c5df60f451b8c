// glint/toksvig.glsl: Toksvig-filtered specular for engines' shaders.
// The math and conventions of include/glint/toksvig.h (its header comment says which C++ function each
// of these, named with a toksvig prefix, states):
// r = |Na| of an average of unit normals (not renormalized), sigma2 = (1 - r) / r, Blinn-Phong exponent
// s > 0, ft = r / (r + s (1 - r)), spec = ft * (max(Na.H, 0) / r)^(ft s), GGX alpha'^2 = alpha^2 + 2 sigma2.
#ifndef GLINT_TOKSVIG_GLSL
#define GLINT_TOKSVIG_GLSL

float toksvigVariance(float r) {
  r = clamp(r, 0.0, 1.0);
  return r > 0.0 ? (1.0 - r) / r : uintBitsToFloat(0x7f800000u);  // +infinity
}

float toksvigFactor(float r, float s) {
  r = clamp(r, 0.0, 1.0);
  return r / (r + s * (1.0 - r));
}

// r = |Na| of a (filtered) normalMips() texel (Na.xyz, 1 - |Na|): 1 - a holds the shortening within each
// texel to fp16's precision, length(rgb) the spread between the texels the fetch blended. fp16 storage
// shortens each of x, y, z by up to 2^-10 of itself (rounding toward zero, which Vulkan allows and
// lavapipe does), so length(rgb) counts only once divided by 1 - 2^-10: on one texel r is then 1 - a,
// where the rounded length alone took a third off ft at s = 1024. A spread below about 2^-10 of |Na|
// between blended texels no longer shortens r (glint/toksvig.h, lengthFromMip).
float toksvigLengthFromMip(vec4 texel) { return min(1.0 - texel.a, length(texel.rgb) * 1.000977517); }

// Na of a (filtered) normalMips() texel at that length r: the stored direction, scaled to r. Its dot
// products (Na.H, Na.Na) are then the ones the formulas below and glint/specular_lut.glsl expect; the
// stored vector's own, short by up to 2^-10, would lower the cosine Na.H / r and with it the highlight
// by about s ft 2^-10 of itself. (0, 0, 0) where the stored vector is.
vec3 toksvigNormalFromMip(vec4 texel) {
  float stored = length(texel.rgb);
  return stored > 0.0 ? texel.rgb * (toksvigLengthFromMip(texel) / stored) : vec3(0.0);
}

// The same highlight from the cosine t = Na.H / r, already divided (clamped to [0, 1]).
float toksvigSpecularFromCosine(float cosine, float r, float s) {
  r = clamp(r, 0.0, 1.0);
  if (r <= 0.0) return 0.0;
  float ft = toksvigFactor(r, s);
  return ft * pow(clamp(cosine, 0.0, 1.0), ft * s);
}

// The analytic path: one pow, one division (for a normalMips() texel: nDotH = dot(Na, h) and r = |Na|
// with Na = toksvigNormalFromMip(texel)).
float toksvigSpecular(float nDotH, float r, float s) {
  r = clamp(r, 0.0, 1.0);
  if (r <= 0.0) return 0.0;
  return toksvigSpecularFromCosine(max(nDotH, 0.0) / r, r, s);
}

// From the vectors, with r = length(na): na is the filtered (unnormalized) normal, h the half vector. For
// a normalMips() texel, na = toksvigNormalFromMip(texel).
float toksvigSpecular(vec3 na, vec3 h, float s) { return toksvigSpecular(dot(na, h), length(na), s); }

float toksvigExponentFromAlpha(float alpha) { return 2.0 / max(alpha * alpha, 1e-8) - 2.0; }
float toksvigAlphaFromExponent(float s) { return sqrt(2.0 / (s + 2.0)); }

// GGX alpha'^2 = alpha^2 + 2 sigma2, clamped to 1 (alpha = perceptual roughness squared).
float toksvigGgxAlphaSquared(float alpha, float r) {
  r = clamp(r, 0.0, 1.0);
  if (r <= 0.0) return 1.0;
  return min(alpha * alpha + 2.0 * (1.0 - r) / r, 1.0);
}
float toksvigGgxAlpha(float alpha, float r) { return sqrt(toksvigGgxAlphaSquared(alpha, r)); }

#endif
