#include <glint/reference/specular_lut.h>
#include <glint/toksvig.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace glint {

const char* toString(SpecularLutLayout layout) {
  switch (layout) {
    case SpecularLutLayout::seed: return "seed";
    case SpecularLutLayout::warped: return "warped";
  }
  return "unknown";
}

}  // namespace glint

namespace glint::reference {

namespace {

// The smallest normal float, 2^-126: the cosine below which the warped axis stops.
const float kSmallestCosine = std::ldexp(1.0f, -126);

// 1 - 1/sqrt(1 + 126 s): the a = 1 end of the cosine axis before normalization.
float cosineRange(float s) { return 1.0f - 1.0f / std::sqrt(1.0f + kWarpMaxOctaves * s); }

float axisCoordinate(uint32_t index, uint32_t count) { return float(index) / float(count - 1); }

}  // namespace

LutCoordinates seedCoordinates(float nDotH, float nDotN) {
  return {std::clamp(nDotH, 0.0f, 1.0f), std::clamp(nDotN, 0.0f, 1.0f)};
}

LutCoordinates warpedCoordinates(float nDotH, float nDotN, float s) {
  const float r = std::sqrt(std::clamp(nDotN, 0.0f, 1.0f));
  const float cosine = r > 0.0f ? std::min(std::max(nDotH, 0.0f) / r, 1.0f) : 0.0f;
  const float octaves = -std::log2(std::max(cosine, kSmallestCosine));
  LutCoordinates c;
  c.a = (1.0f - 1.0f / std::sqrt(1.0f + s * octaves)) / cosineRange(s);
  c.b = std::sqrt(toksvig::factor(r, s));
  return c;
}

LutPoint seedPoint(float a, float b) { return {a, b}; }

LutCosineAndLength warpedCosineAndLength(float a, float b, float s) {
  const float remaining = 1.0f - a * cosineRange(s);  // 1/sqrt(1 + s z)
  const float octaves = (1.0f / (remaining * remaining) - 1.0f) / s;
  LutCosineAndLength out;
  out.cosine = std::exp2(-std::min(octaves, kWarpMaxOctaves));
  // The inverse of ft = r / (r + s (1 - r)).
  const float factor = b * b;
  out.length = s * factor / (1.0f - factor + s * factor);
  return out;
}

LutPoint warpedPoint(float a, float b, float s) {
  const LutCosineAndLength p = warpedCosineAndLength(a, b, s);
  return {p.cosine * p.length, p.length * p.length};
}

float texelValue(SpecularLutLayout layout, uint32_t width, uint32_t height, float s, uint32_t i, uint32_t j) {
  const float a = axisCoordinate(i, width);
  const float b = axisCoordinate(j, height);
  if (layout == SpecularLutLayout::seed) return toksvig::specularFromDots(a, b, s);
  const LutCosineAndLength p = warpedCosineAndLength(a, b, s);
  return toksvig::specularFromCosine(p.cosine, p.length, s);
}

std::vector<float> bakeTable(SpecularLutLayout layout, uint32_t width, uint32_t height, float s) {
  std::vector<float> texels(size_t(width) * height);
  for (uint32_t j = 0; j < height; ++j)
    for (uint32_t i = 0; i < width; ++i) texels[size_t(j) * width + i] = texelValue(layout, width, height, s, i, j);
  return texels;
}

float roundToHalf(float v, HalfRounding rounding) {
  // Through the bits, so the result does not depend on the compiler's _Float16 support.
  uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  const uint32_t sign = bits & 0x80000000u;
  const uint32_t magnitude = bits & 0x7fffffffu;
  float out = 0;
  if (magnitude >= 0x7f800000u) return v;  // inf, nan
  const float a = std::fabs(v);
  if (a >= (rounding == HalfRounding::towardZero ? 65536.0f : 65520.0f)) {
    out = rounding == HalfRounding::towardZero ? 65504.0f : INFINITY;
  } else if (a < std::ldexp(1.0f, -14)) {
    // Subnormal half: a multiple of 2^-24, rounded to nearest even by the FPU's own rounding.
    const float scaled = a * std::ldexp(1.0f, 24);
    out = (rounding == HalfRounding::towardZero ? std::trunc(scaled) : std::nearbyint(scaled)) * std::ldexp(1.0f, -24);
  } else {
    // Keep 10 of float's 23 mantissa bits, rounding to nearest even.
    const uint32_t dropped = 13;
    const uint32_t half = 1u << (dropped - 1);
    uint32_t m = magnitude;
    const uint32_t rest = m & ((1u << dropped) - 1);
    m &= ~((1u << dropped) - 1);
    if (rounding == HalfRounding::nearestEven && (rest > half || (rest == half && (m & (1u << dropped)))))
      m += 1u << dropped;
    std::memcpy(&out, &m, sizeof out);
  }
  uint32_t outBits = 0;
  std::memcpy(&outBits, &out, sizeof outBits);
  outBits |= sign;
  std::memcpy(&out, &outBits, sizeof out);
  return out;
}

float halfBitsToFloat(uint16_t bits) {
  const uint32_t exponent = (bits >> 10) & 0x1fu, mantissa = bits & 0x3ffu;
  float magnitude = 0;
  if (exponent == 0) magnitude = std::ldexp(float(mantissa), -24);
  else if (exponent == 31) magnitude = mantissa == 0 ? INFINITY : NAN;
  else magnitude = std::ldexp(float(mantissa | 0x400u), int(exponent) - 25);
  return (bits & 0x8000u) ? -magnitude : magnitude;
}

float sampleBilinear(std::span<const float> texels, uint32_t width, uint32_t height, float u, float v) {
  const double px = double(u) * width - 0.5;
  const double py = double(v) * height - 0.5;
  const double fx = std::floor(px);
  const double fy = std::floor(py);
  const double wx = px - fx;
  const double wy = py - fy;
  auto clampIndex = [](double index, uint32_t count) {
    return static_cast<uint32_t>(std::clamp(index, 0.0, double(count - 1)));
  };
  const uint32_t x0 = clampIndex(fx, width), x1 = clampIndex(fx + 1, width);
  const uint32_t y0 = clampIndex(fy, height), y1 = clampIndex(fy + 1, height);
  auto at = [&](uint32_t x, uint32_t y) { return double(texels[size_t(y) * width + x]); };
  const double top = at(x0, y0) * (1 - wx) + at(x1, y0) * wx;
  const double bottom = at(x0, y1) * (1 - wx) + at(x1, y1) * wx;
  return float(top * (1 - wy) + bottom * wy);
}

float lookup(SpecularLutLayout layout, std::span<const float> texels, uint32_t width, uint32_t height, float s,
             float nDotH, float nDotN) {
  LutCoordinates c;
  if (layout == SpecularLutLayout::seed) {
    c = seedCoordinates(nDotH, nDotN);
  } else {
    if (nDotH <= 0.0f || nDotN <= 0.0f) return 0.0f;
    c = warpedCoordinates(nDotH, nDotN, s);
  }
  const float u = (c.a * float(width - 1) + 0.5f) / float(width);
  const float v = (c.b * float(height - 1) + 0.5f) / float(height);
  return sampleBilinear(texels, width, height, u, v);
}

LookupError measureLookupError(SpecularLutLayout layout, std::span<const float> texels, uint32_t width,
                               uint32_t height, float s, uint32_t subdivisions) {
  LookupError out;
  double sumSquares = 0;
  uint64_t gridSamples = 0;
  auto probe = [&](float nDotH, float nDotN, bool onGrid) {
    const double error =
        std::fabs(double(lookup(layout, texels, width, height, s, nDotH, nDotN)) -
                  double(toksvig::specularFromDots(nDotH, nDotN, s)));
    if (error > out.maxError) {
      out.maxError = error;
      out.maxAtNDotH = nDotH;
      out.maxAtNDotN = nDotN;
    }
    ++out.samples;
    if (onGrid) {
      sumSquares += error * error;
      ++gridSamples;
    }
  };
  const uint32_t columns = subdivisions * (width - 1);
  const uint32_t rows = subdivisions * (height - 1);
  // The uniform grid in (x, y): the seed's cells, and the area measure for the RMS.
  for (uint32_t n = 1; n <= rows; ++n) {
    const float y = float(n) / float(rows);
    const float r = std::sqrt(y);
    for (uint32_t m = 0; m <= columns; ++m) {
      const float x = float(m) / float(columns);
      if (x > r) break;
      probe(x, y, true);
    }
    probe(r, y, false);  // the boundary x = sqrt(y) itself
  }
  // The warped cells.
  for (uint32_t n = 1; n <= rows; ++n) {
    for (uint32_t m = 0; m <= columns; ++m) {
      const LutPoint p = warpedPoint(float(m) / float(columns), float(n) / float(rows), s);
      if (p.nDotN <= 0.0f) continue;
      probe(std::min(p.nDotH, std::sqrt(p.nDotN)), p.nDotN, false);
    }
  }
  out.rmsError = gridSamples > 0 ? std::sqrt(sumSquares / double(gridSamples)) : 0.0;
  return out;
}

}  // namespace glint::reference
