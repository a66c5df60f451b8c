// What the WaveSim tests share: reading the GPU state back (tests only: a stall), random initial
// fields, the reference built from a WaveSim's parameters, and oracle quantities (discrete energy).
#pragma once

#include <glint/reference/wave.h>
#include <glint/wave_sim.h>

#include <glm/vec4.hpp>

#include <cstdint>
#include <vector>

namespace glint::test {

struct HeightField {
  std::vector<float> current;
  std::vector<float> previous;
};

// Reads h and h_prev (after the device is idle).
HeightField readState(const WaveSim& sim);
// Reads the published surface, converted from fp16.
std::vector<glm::vec4> readSurface(const WaveSim& sim);

// A smooth random field (a few low modes) plus cell noise, scaled so that max |h| = amplitude.
std::vector<float> randomField(uint32_t width, uint32_t height, uint32_t seed, float amplitude, float noise = 0.3f);

// The reference with exactly the parameters the simulation runs with; requires that its k and d are
// what `desc` (with any setPhysics since) gives, worked out here.
reference::WaveParameters referenceParameters(const WaveSim& sim, const WaveSimDesc& desc);

double maxAbsDifference(const std::vector<float>& a, const std::vector<float>& b);
double maxAbs(const std::vector<float>& a);
double sum(const std::vector<float>& a);

// The leapfrog scheme's conserved energy for (h, h_prev): sum (h - h_prev)^2 + k * sum over neighbour
// pairs (h_i - h_j)(h_prev_i - h_prev_j), pairs across periodic edges included and fixed edges as
// pairs with a zero cell. Reflective edges add nothing (the mirror cell equals the edge cell).
double discreteEnergy(const HeightField& field, uint32_t width, uint32_t height, float k, const WaveEdges& edges);

}  // namespace glint::test
