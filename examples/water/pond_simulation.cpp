#include "pond_simulation.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace pond {

namespace {

template <class T>
T orDie(glint::Result<T>&& result) {
  if (!result) throw std::runtime_error(result.message());
  return std::move(result).value();
}

void orDie(const glint::Status& status) {
  if (!status) throw std::runtime_error(status.message());
}

}  // namespace

PondSimulation::PondSimulation(glint::Context& context, const PondSimulationDesc& desc)
    : desc_(desc), rain_(desc.rain), boat_(desc.boat) {
  glint::WaveSimDesc wave;
  wave.width = wave.height = desc.gridSize;
  wave.cellSize = 2.0f * kHalfExtent / float(desc.gridSize);
  wave.waveSpeed = desc.waveSpeed;
  wave.stepRate = desc.stepRate;
  wave.raiseStepRateForStability = true;  // a finer grid keeps the same water, with more steps
  wave.dampingPerSecond = desc.dampingPerSecond;
  wave.maxStepsPerFrame = 8;
  wave.framesInFlight = desc.framesInFlight;
  wave.maxDropsPerFrame = 64;
  wave.maxBodies = 1;
  wave.substepsPerDispatch = substepsFor(context, desc.substepsPerDispatch);
  sim_.emplace(orDie(glint::WaveSim::create(context, wave)));
  // The banks, the beach and the rocks that reach the surface are fixed cells.
  const std::vector<uint8_t> mask = obstacleMask(desc.gridSize, desc.gridSize);
  orDie(sim_->setObstacles(mask));
}

uint32_t PondSimulation::substepsFor(const glint::Context& context, uint32_t requested) {
  if (requested != 0) return requested;
  return context.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? 2u : 0u;
}

glm::vec2 PondSimulation::toCells(glm::vec2 worldXZ) const {
  return (worldXZ / (2.0f * kHalfExtent) + 0.5f) * float(desc_.gridSize);
}

void PondSimulation::addDrop(glm::vec2 worldXZ, float strength) {
  const glm::vec2 cell = toCells(worldXZ);
  const float cellsPerUnit = float(desc_.gridSize) / (2.0f * kHalfExtent);
  glint::WaveDrop drop;
  drop.x = cell.x;
  drop.y = cell.y;
  drop.radius = 0.035f * cellsPerUnit;  // the same size on any grid
  drop.amplitude = -0.02f * strength;
  // Off the grid or too many this frame: a drop that does not land is no harm in a demo.
  (void)sim_->addDrop(drop);
}

void PondSimulation::setBoat(bool on) {
  boat_ = on;
  if (!on) (void)sim_->removeBody(0);
}

uint32_t PondSimulation::record(VkCommandBuffer cmd, float frameSeconds, float seconds,
                                const glint::WaveTimestamps* timestamps) {
  if (rain_) {
    rainAccumulator_ += frameSeconds * desc_.rainPerSecond;
    for (; rainAccumulator_ >= 1.0f; rainAccumulator_ -= 1.0f) {
      const glm::vec2 xz(hash(rainSeed_) * 2.0f - 1.0f, hash(rainSeed_ + 1) * 2.0f - 1.0f);
      const float strength = 0.25f + 0.35f * hash(rainSeed_ + 2);
      rainSeed_ += 3;
      addDrop(xz * kHalfExtent * 0.95f, strength);
    }
  }
  pose_ = pond::boatPose(seconds);
  if (boat_) {
    const glm::vec2 cell = toCells(pose_.position);
    const float cellsPerUnit = float(desc_.gridSize) / (2.0f * kHalfExtent);
    glint::WaveBody body;
    body.x = cell.x;
    body.y = cell.y;
    body.heading = std::atan2(pose_.heading.y, pose_.heading.x);
    body.halfLength = 0.5f * kBoatLength * cellsPerUnit;
    body.halfWidth = 0.5f * kBoatBeam * cellsPerUnit;
    body.depth = 0.04f;
    orDie(sim_->setBody(0, body));
  }
  return sim_->record(cmd, frameSeconds, timestamps);
}

}  // namespace pond
