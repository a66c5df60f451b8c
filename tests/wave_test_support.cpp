#include "wave_test_support.h"

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "gpu.h"

namespace glint::test {

namespace {

std::vector<float> readFloats(VkImage image, uint32_t width, uint32_t height, const ImageState& state) {
  ImageRegion region;
  region.image = image;
  region.format = VK_FORMAT_R32_SFLOAT;
  region.width = width;
  region.height = height;
  region.state = state;
  Result<std::vector<float>> values = device().readImageFloats(region);
  if (!values) {
    FAIL_CHECK("reading a height image: " << values.message());
    return {};
  }
  return std::move(values).value();
}

}  // namespace

HeightField readState(const WaveSim& sim) {
  const WaveStateImages images = sim.stateImages();
  HeightField field;
  field.current = readFloats(images.current, images.width, images.height, images.state);
  field.previous = readFloats(images.previous, images.width, images.height, images.state);
  return field;
}

std::vector<glm::vec4> readSurface(const WaveSim& sim) {
  const WaveSurface& surface = sim.surface();
  ImageRegion region;
  region.image = surface.image;
  region.format = surface.format;
  region.width = surface.width;
  region.height = surface.height;
  region.state = surface.state;
  Result<std::vector<float>> values = device().readImageFloats(region);
  if (!values) {
    FAIL_CHECK("reading the surface: " << values.message());
    return {};
  }
  std::vector<glm::vec4> texels(values->size() / 4);
  std::memcpy(texels.data(), values->data(), texels.size() * sizeof(glm::vec4));
  return texels;
}

std::vector<float> randomField(uint32_t width, uint32_t height, uint32_t seed, float amplitude, float noise) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  std::vector<float> field(size_t(width) * height, 0.0f);
  for (int mode = 0; mode < 4; ++mode) {
    const float a = uniform(random), kx = 0.5f + 2.0f * std::abs(uniform(random)), ky = 0.5f + 2.0f * std::abs(uniform(random));
    const float px = uniform(random) * 3.0f, py = uniform(random) * 3.0f;
    for (uint32_t y = 0; y < height; ++y)
      for (uint32_t x = 0; x < width; ++x)
        field[size_t(y) * width + x] += a * std::cos(kx * 6.2831853f * float(x) / float(width) + px) *
                                        std::cos(ky * 6.2831853f * float(y) / float(height) + py);
  }
  for (float& v : field) v += noise * uniform(random);
  const double peak = maxAbs(field);
  for (float& v : field) v = float(v * amplitude / peak);
  return field;
}

reference::WaveParameters referenceParameters(const WaveSim& sim, const WaveSimDesc& desc) {
  reference::WaveParameters p;
  p.width = desc.width;
  p.height = desc.height;
  p.courantSquared = sim.courantSquared();
  p.dampingPerStep = sim.dampingPerStep();
  // k and d come from the WaveSim, so that the reference runs on the very floats the GPU does; they are
  // held here to the description's own numbers, worked out independently, so a wrong derivation cannot
  // pass as a match: k as given or (c dt / dx)^2, d = exp(-gamma dt) at the rate the WaveSim steps at.
  const double dt = 1.0 / sim.stepRate();
  if (desc.courantSquared != 0.0f)
    REQUIRE(sim.courantSquared() == desc.courantSquared);
  else
    REQUIRE(sim.courantSquared() == Approx(std::pow(desc.waveSpeed * dt / desc.cellSize, 2)).epsilon(1e-6));
  REQUIRE(sim.dampingPerStep() == Approx(std::exp(-double(desc.dampingPerSecond) * dt)).epsilon(1e-6));
  p.edges = desc.edges;
  p.spongeWidth = desc.spongeWidth;
  p.spongeStrength = desc.spongeStrength;
  return p;
}

double maxAbsDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(double(a[i]) - double(b[i])));
  return worst;
}

double maxAbs(const std::vector<float>& a) {
  double worst = 0;
  for (float v : a) worst = std::max(worst, std::abs(double(v)));
  return worst;
}

double sum(const std::vector<float>& a) {
  double total = 0;
  for (float v : a) total += v;
  return total;
}

double discreteEnergy(const HeightField& field, uint32_t width, uint32_t height, float k, const WaveEdges& edges) {
  const std::vector<float>& h = field.current;
  const std::vector<float>& p = field.previous;
  auto at = [&](const std::vector<float>& v, uint32_t x, uint32_t y) { return double(v[size_t(y) * width + x]); };
  double kinetic = 0, potential = 0;
  auto pair = [&](double hi, double hj, double pi, double pj) { potential += (hi - hj) * (pi - pj); };
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const double dh = at(h, x, y) - at(p, x, y);
      kinetic += dh * dh;
      if (x + 1 < width) pair(at(h, x, y), at(h, x + 1, y), at(p, x, y), at(p, x + 1, y));
      if (y + 1 < height) pair(at(h, x, y), at(h, x, y + 1), at(p, x, y), at(p, x, y + 1));
    }
  }
  for (uint32_t y = 0; y < height; ++y) {
    if (edges.xMin == WaveBoundary::periodic) pair(at(h, width - 1, y), at(h, 0, y), at(p, width - 1, y), at(p, 0, y));
    if (edges.xMin == WaveBoundary::fixed) pair(at(h, 0, y), 0, at(p, 0, y), 0);
    if (edges.xMax == WaveBoundary::fixed) pair(at(h, width - 1, y), 0, at(p, width - 1, y), 0);
  }
  for (uint32_t x = 0; x < width; ++x) {
    if (edges.yMin == WaveBoundary::periodic) pair(at(h, x, height - 1), at(h, x, 0), at(p, x, height - 1), at(p, x, 0));
    if (edges.yMin == WaveBoundary::fixed) pair(at(h, x, 0), 0, at(p, x, 0), 0);
    if (edges.yMax == WaveBoundary::fixed) pair(at(h, x, height - 1), 0, at(p, x, height - 1), 0);
  }
  return kinetic + double(k) * potential;
}

}  // namespace glint::test
