// glint/reference/wave.h: the CPU reference of WaveSim, plain C++ (no Vulkan).
//
// The same update rule, boundaries, obstacles, disturbances, non-finite guard and published encoding
// as the GPU, cell by cell and in the same order of operations, so that tools can run the simulation
// without a GPU and tests can hold the GPU to it. WaveSim's tests require the GPU to match this within
// 1e-5 of the wave's amplitude after 1,000 steps.
//
// One step, for every cell that is not an obstacle and not on an absorbing edge:
//     L     = (left + right) + down + up - 4 h          (neighbours beyond an edge per WaveBoundary)
//     v     = ((h - h_prev) + k L) * d                  (damping after the acceleration)
//     h_new = h + v                                      (in a sponge band v is also multiplied by sigma)
// Obstacle cells stay 0 (their neighbours see a fixed wall). A cell on an absorbing edge follows
// Mur's rule from its inward neighbour's old and new heights (see WaveBoundary::absorbing).
// Guard: every cell whose current height is not finite is counted, and any new height that is not
// finite is replaced by 0, so one bad value never spreads beyond the step that meets it. (The GPU
// counts only in the first step of a record, which finds the same cells: no step writes a bad value.)
//
// The reference trusts its inputs (WaveSim::create validates the same parameters and says what is
// wrong); sizes that do not match the grid are ignored.
#pragma once

#include <glint/wave_types.h>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace glint::reference {

struct WaveParameters {
  uint32_t width = 128;
  uint32_t height = 128;
  float courantSquared = 0.1f;  // k = (c dt / dx)^2 per step, at most kMaxCourantSquared
  float dampingPerStep = 1.0f;  // d in (0, 1]: the velocity factor per step
  WaveEdges edges;
  uint32_t spongeWidth = 12;
  float spongeStrength = 0.1f;
};

// Mur's reflection-free coefficient (C - 1) / (C + 1) for C = sqrt(k), and the diagonal one used at
// corners where two absorbing edges meet (C / sqrt(2): the diagonal neighbour is sqrt(2) cells away).
float murCoefficient(float courantSquared);
float murDiagonalCoefficient(float courantSquared);

// What every disturbance adds to a cell centred at (cx, cy): scale * (1 - q)^2 where
// q = (u / rx)^2 + (w / ry)^2 < 1 and (u, w) is the centre's offset in the footprint's rotated frame.
// Drops are round footprints; a moving body is two (the old pose added back, the new one taken away).
struct WaveFootprint {
  float x = 0, y = 0;
  float cosHeading = 1, sinHeading = 0;
  float inverseRadiusX = 1, inverseRadiusY = 1;
  float scale = 0;
  float extentX = 0, extentY = 0;  // half size of the axis-aligned box around the ellipse, in cells
};

inline float footprintValue(const WaveFootprint& f, float cellCentreX, float cellCentreY) {
  const float dx = cellCentreX - f.x;
  const float dy = cellCentreY - f.y;
  const float u = (f.cosHeading * dx + f.sinHeading * dy) * f.inverseRadiusX;
  const float w = (f.cosHeading * dy - f.sinHeading * dx) * f.inverseRadiusY;
  const float q = u * u + w * w;
  if (!(q < 1.0f)) return 0.0f;
  const float t = 1.0f - q;
  return f.scale * (t * t);
}

// The cells a footprint can touch, clamped to the grid: [x0, x1) x [y0, y1) (empty when x0 >= x1).
struct CellRect {
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};
CellRect footprintCells(const WaveFootprint& footprint, uint32_t width, uint32_t height);

// The footprints that land for f on a width x height grid with these edges: f itself, then, along each
// periodic axis, its copies one grid size to either side whose cells reach into the grid, so that a
// drop or a body across a periodic seam comes in on the far side too. Exact for a footprint up to a
// grid size across (its centre lies in the grid); a wider one lands no further than one grid size from
// its centre. WaveSim and WaveReference land every footprint through this.
struct FootprintCopies {
  std::array<WaveFootprint, 9> footprints;
  uint32_t count = 0;
};
FootprintCopies periodicCopies(const WaveFootprint& f, uint32_t width, uint32_t height, const WaveEdges& edges);
// At most this many footprints land for one (9 with both axes periodic).
uint32_t maxPeriodicCopies(const WaveEdges& edges);

WaveFootprint dropFootprint(const WaveDrop& drop);
// A body's footprint scaled so that the cells it lands on (periodicCopies included) hold exactly the
// body's displaced volume depth * pi * halfLength * halfWidth / 3, times `sign` (+1: given back, -1:
// taken away).
WaveFootprint bodyFootprint(const WaveBody& body, float sign, uint32_t width, uint32_t height, const WaveEdges& edges);

// What the GPU publishes per cell (see glint/wave_sim.h): the height, its central-difference slopes
// in height units per cell along x and y (neighbours beyond an edge per WaveBoundary: periodic wraps,
// fixed reads 0, the others repeat the edge cell), and the last step's change h - h_prev. Values that
// are not finite read as 0.
struct PublishedTexel {
  float height = 0;
  float slopeX = 0;
  float slopeY = 0;
  float velocity = 0;
};

// Drops, bodies and blended displacements queue up and land together in applyDisturbances(), as
// they do at the start of each WaveSim::record; every disturbance displaces the surface without
// changing its velocity (it is added to h and h_prev alike) and never lands in an obstacle cell.
class WaveReference {
 public:
  explicit WaveReference(const WaveParameters& parameters);

  const WaveParameters& parameters() const { return parameters_; }
  uint32_t width() const { return parameters_.width; }
  uint32_t height() const { return parameters_.height; }

  // The state at rest when previousHeight is empty (h_prev = h).
  void setState(std::span<const float> height, std::span<const float> previousHeight = {});
  // Non-zero = obstacle (fixed at 0). Obstacle cells are zeroed at the next applyDisturbances().
  void setObstacles(std::span<const uint8_t> mask);
  void clearObstacles();

  void addDrop(const WaveDrop& drop);
  // The first pose of a body lowers it into the water; each later pose moves it; removeBody lifts it
  // out (see WaveBody).
  void setBody(uint32_t index, const WaveBody& body);
  void removeBody(uint32_t index);
  // Added into the water (and then forgotten) by the next applyDisturbances(): the blending path.
  void addDisplacement(std::span<const float> delta);

  // Lands everything queued (and zeroes obstacle cells), as the GPU does at the start of a record.
  void applyDisturbances();
  void step(uint32_t count = 1);

  float heightAt(uint32_t x, uint32_t y) const { return current_[index(x, y)]; }
  const std::vector<float>& heights() const { return current_; }
  const std::vector<float>& previousHeights() const { return previous_; }
  const std::vector<uint8_t>& obstacles() const { return obstacles_; }
  uint64_t nonFiniteCells() const { return nonFiniteCells_; }
  uint64_t stepsTaken() const { return steps_; }

  PublishedTexel published(uint32_t x, uint32_t y) const;

  // The footprints the next applyDisturbances() will add, in the order WaveSim sends them to the GPU:
  // drops in queue order, then each moved body's old and new pose by body index.
  std::vector<WaveFootprint> pendingFootprints() const;

 private:
  size_t index(uint32_t x, uint32_t y) const { return size_t(y) * parameters_.width + x; }
  float neighbour(int32_t x, int32_t y) const;
  float spongeFactor(int32_t x, int32_t y) const;
  float updateCell(int32_t x, int32_t y);
  void writeMurCell(int32_t edgeX, int32_t edgeY, int32_t inX, int32_t inY, float inNew, float coefficient);

  struct Body {
    std::optional<WaveBody> applied;  // pressed into the water
    std::optional<WaveBody> pending;
    std::optional<WaveBody> lifted;   // removed: gives its volume back at the next applyDisturbances()
  };

  WaveParameters parameters_;
  float mur_ = 0, murDiagonal_ = 0;
  std::vector<float> current_, previous_, next_;
  std::vector<uint8_t> obstacles_;
  bool anyObstacle_ = false;
  std::vector<WaveDrop> drops_;
  std::vector<Body> bodies_;
  std::vector<float> displacement_;
  bool displacementPending_ = false;
  uint64_t nonFiniteCells_ = 0;
  uint64_t steps_ = 0;
};

}  // namespace glint::reference
