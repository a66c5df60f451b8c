// The pond's water: one glint::WaveSim set up the way a game would, with the scene's banks and rocks
// as obstacles, a boat driven along its loop, rain, and drops where the player clicks.
#pragma once

#include <glint/context.h>
#include <glint/wave_sim.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>

#include "pond_scene.h"

namespace pond {

struct PondSimulationDesc {
  uint32_t gridSize = 128;      // cells per side over the 2 x 2 water square
  uint32_t framesInFlight = 2;
  float waveSpeed = 0.18f;      // world units per second: ripples on a pond, slower than the boat
  float stepRate = 120.0f;      // two steps per 60 Hz frame, as in the seed
  float dampingPerSecond = 0.25f;
  float rainPerSecond = 5.0f;   // drops per second while it rains
  bool rain = true;
  bool boat = true;
  // WaveSimDesc::substepsPerDispatch. 0: 2 on a CPU device, WaveSim's automatic choice elsewhere (see
  // PondSimulation::substepsFor).
  uint32_t substepsPerDispatch = 0;
};

class PondSimulation {
 public:
  PondSimulation(glint::Context& context, const PondSimulationDesc& desc);

  // What the pond asks WaveSim for (PondSimulationDesc::substepsPerDispatch). On a CPU device such as
  // lavapipe it asks for 2 steps a dispatch: the seed's two steps, the footprints and the publish in one
  // dispatch a frame instead of four, each of which starts cold after lavapipe's long draw (README,
  // Performance), for about 24 ms more at creation. A GPU keeps WaveSim's automatic choice.
  static uint32_t substepsFor(const glint::Context& context, uint32_t requested);

  // Host side of a frame (rain, the boat's pose for `seconds`), then WaveSim::record. Returns the steps
  // recorded. Everything lands on the GPU; nothing is read back.
  uint32_t record(VkCommandBuffer cmd, float frameSeconds, float seconds,
                  const glint::WaveTimestamps* timestamps = nullptr);

  void addDrop(glm::vec2 worldXZ, float strength);
  void setRain(bool on) { rain_ = on; }
  void setBoat(bool on);
  bool rain() const { return rain_; }
  bool boat() const { return boat_; }
  BoatPose boatPose() const { return pose_; }

  const glint::WaveSurface& surface() const { return sim_->surface(); }
  glint::WaveSim& sim() { return *sim_; }
  const PondSimulationDesc& desc() const { return desc_; }

 private:
  glm::vec2 toCells(glm::vec2 worldXZ) const;
  void createSim(glint::Context& context);

  PondSimulationDesc desc_;
  std::optional<glint::WaveSim> sim_;
  bool rain_ = true;
  bool boat_ = true;
  BoatPose pose_{};
  float rainAccumulator_ = 0.0f;
  uint32_t rainSeed_ = 1;
};

}  // namespace pond
