// glint/reference/specular_lut.h: the CPU reference of the Toksvig specular lookup table (plain C++, no
// Vulkan): both layouts' tables, their lookups with the sampler emulated exactly, and the error of a
// lookup against the analytic function. SpecularLutBaker (glint/specular_lut.h) bakes the same tables on
// the GPU and shaders/include/glint/specular_lut.glsl looks them up; tests hold all three together.
//
// What a table holds: glint::toksvig::specularFromDots(x, y, s) (glint/toksvig.h), the Toksvig-filtered
// Blinn-Phong highlight, with x = Na.H and y = Na.Na of an unnormalized averaged normal Na, one table per
// exponent s. The reachable domain is 0 <= x <= sqrt(y), 0 < y <= 1.
//
// Both layouts put texel centres on the end points of their axes: texel (i, j) of a W x H table stands for
// the table coordinates (a, b) = (i / (W-1), j / (H-1)), and a lookup at table coordinates (a, b) samples at
// the normalized texture coordinates (a (W-1) + 0.5) / W, (b (H-1) + 0.5) / H with a bilinear, clamp-to-edge
// sampler. Layouts differ only in how (x, y) maps to (a, b).
//
// - seed (exactly the seed's slide): a = x, b = y. Where x > sqrt(y) (unreachable) a texel holds the value at
//   x = sqrt(y), so that filtering next to the diagonal stays smooth; the row y = 0 holds 0.
// - warped (glint's): a follows the cosine t = x / sqrt(y) on a doubly compressed scale, b is the square
//   root of the exponent's own Toksvig factor:
//       z = -log2(max(t, 2^-126))               octaves below t = 1, 0..126 (2^-126: the smallest normal float)
//       a = (1 - 1/sqrt(1 + s z)) / (1 - 1/sqrt(1 + 126 s))
//       b = sqrt(ft),  ft = toksvig::factor(sqrt(y), s)
//   Why: with e = ft s the value is ft 2^(-e z), so along z the highlight is ~1/e octaves wide, for every e in
//   (0, s]. The 1/sqrt(1 + s z) scale spaces texels ~1/s octaves apart next to t = 1, where e = s is
//   sharpest, and lets the spacing grow like z^1.5 further out, which is what the wider lobes of smaller e
//   (and smaller amplitude ft = e/s) allow, all the way to the near-step that tiny e makes next to t = 0 and
//   that no polynomial axis resolves. Along b, the value is ft times a function of e = s b^2: the square root
//   crowds texels at small ft, where the value's slope in ft (~s z) is largest. x <= 0 or y <= 0 looks up 0
//   (the exact value there); for 0 < t < 2^-126 (denormal) the lookup reads the t = 2^-126 column, which
//   still keeps the error under 7.6e-4 (measured at s = 1, where it is largest).
//   Its lookup costs rsqrt, log2, rsqrt, rcp and sqrt: more ALU than the analytic path (rcp, log2, exp2), in
//   exchange for the accuracy below; the seed layout costs nothing but the fetch.
//
// Measured error of the bilinear lookup against toksvig::specularFromDots at 128 x 128: warped max <= 6.9e-5
// (R32F) and <= 5.1e-4 (R16F stored toward zero) for every s in 1..512; seed max 1.5e-2 (s = 8) to 0.41
// (s = 512). glint/specular_lut.h and README.md ("Specular LUT") have the table; tests assert it.
//
// GPU precision note: near t = 1 the warped a = f(-log2 t) is sensitive to log2's absolute error, by about
// s/2 per unit. On lavapipe a differs from this reference by at most 1.5e-5 at s = 512 (0.002 texel; 1.8e-6
// at s = 40), measured over the GLSL test's cases. A GPU whose log2 only meets Vulkan's minimum precision
// (2^-21 absolute near 1) may move a by up to ~1.2e-4 at s = 512 (0.016 texel).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace glint {

// Which of the two layouts above a table has.
enum class SpecularLutLayout { seed, warped };

const char* toString(SpecularLutLayout layout);

}  // namespace glint

namespace glint::reference {

// The warped layout's octave range (read the header comment); specular_lut.glsl states it again and a GPU
// test holds the two together.
inline constexpr float kWarpMaxOctaves = 126.0f;

// Table coordinates (a, b) in [0, 1] of a lookup at x = Na.H, y = Na.Na.
struct LutCoordinates {
  float a = 0;
  float b = 0;
};
// The (x, y) = (Na.H, Na.Na) that table coordinates (a, b) stand for.
struct LutPoint {
  float nDotH = 0;
  float nDotN = 0;
};

LutCoordinates seedCoordinates(float nDotH, float nDotN);
LutCoordinates warpedCoordinates(float nDotH, float nDotN, float s);
LutPoint seedPoint(float a, float b);
LutPoint warpedPoint(float a, float b, float s);
// The warped inverse before forming (x, y): the cosine t and |Na| that (a, b) stand for. This is what the
// warped texels are baked from (x = t |Na| underflows for tiny t and |Na|).
struct LutCosineAndLength {
  float cosine = 0;
  float length = 0;
};
LutCosineAndLength warpedCosineAndLength(float a, float b, float s);

// The value texel (i, j) of a width x height table holds.
float texelValue(SpecularLutLayout layout, uint32_t width, uint32_t height, float s, uint32_t i, uint32_t j);

// One layer: width * height texels, row j (b = j / (height-1)) after row j-1.
std::vector<float> bakeTable(SpecularLutLayout layout, uint32_t width, uint32_t height, float s);

// The value an R16F texel stores for v. Vulkan lets a shader's imageStore convert float to half either
// to nearest even or toward zero (lavapipe: toward zero), so the error figures for R16F use the worse.
enum class HalfRounding { nearestEven, towardZero };
float roundToHalf(float v, HalfRounding rounding = HalfRounding::nearestEven);
// The float an fp16 bit pattern stands for (what an R16F texel read back from the GPU holds).
float halfBitsToFloat(uint16_t bits);

// Vulkan's bilinear sampling with clamp to edge and no mips, at normalized texture coordinates (u, v):
// texel centres at (i + 0.5) / width, exact weights (a GPU quantizes them to its subTexelPrecisionBits).
float sampleBilinear(std::span<const float> texels, uint32_t width, uint32_t height, float u, float v);

// The full lookup an engine's shader does (specular_lut.glsl), on a table baked in `layout`.
float lookup(SpecularLutLayout layout, std::span<const float> texels, uint32_t width, uint32_t height, float s,
             float nDotH, float nDotN);

// The error of `lookup` against toksvig::specularFromDots over the reachable domain.
// Samples: a uniform grid in (x, y) of `subdivisions` points per seed texel interval (which is also every
// seed cell's sub-grid), and every warped cell's `subdivisions` x `subdivisions` sub-grid mapped to (x, y);
// x = 0 and x = sqrt(y) are among them. maxError is over all samples, rmsError over the uniform grid (so it
// weighs the domain by area).
struct LookupError {
  double maxError = 0;
  double rmsError = 0;
  float maxAtNDotH = 0;  // where maxError was found
  float maxAtNDotN = 0;
  uint64_t samples = 0;
};
LookupError measureLookupError(SpecularLutLayout layout, std::span<const float> texels, uint32_t width,
                               uint32_t height, float s, uint32_t subdivisions = 8);

}  // namespace glint::reference
