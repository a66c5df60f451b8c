// Small descriptions of glint's objects for the reliability tests (resource accounting, failure paths,
// threads): each one exercises every resource its object can hold (blend image, bodies and obstacle
// ring for WaveSim; every output chain and the roughness path for ToksvigMipGenerator; two layers for
// SpecularLutBaker), at a size that creates quickly on lavapipe.
#pragma once

#include <glint/specular_lut.h>
#include <glint/toksvig_mip_generator.h>
#include <glint/wave_sim.h>

#include <cstdint>
#include <vector>

namespace glint::test {

inline WaveSimDesc smallWaveSimDesc() {
  WaveSimDesc desc;
  desc.width = 24;
  desc.height = 16;
  desc.edges = WaveEdges::all(WaveBoundary::absorbing);
  desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  desc.maxBodies = 2;
  return desc;
}

// Creates a WaveSim and has it allocate its upload ring too (setObstacles), then destroys it.
inline Status createAndDestroyWaveSim(Context& context) {
  Result<WaveSim> sim = WaveSim::create(context, smallWaveSimDesc());
  if (!sim) return sim.status();
  const std::vector<uint8_t> mask(size_t(24) * 16, 0);
  return sim->setObstacles(mask);
}

inline ToksvigMipGeneratorDesc smallToksvigDesc(MipPath path = MipPath::singlePass) {
  ToksvigMipGeneratorDesc desc;
  desc.width = 19;  // odd, so the single pass's edge completion runs too
  desc.height = 12;
  desc.exponent = 32.0f;
  desc.roughness = RoughnessSource::host;
  desc.path = path;
  return desc;
}

inline SpecularLutDesc smallLutDesc() {
  SpecularLutDesc desc;
  desc.exponents = {8.0f, 128.0f};
  desc.width = 16;
  desc.height = 8;
  return desc;
}

}  // namespace glint::test
