// glint/wave_types.h: the plain types WaveSim (glint/wave_sim.h) and its CPU reference
// (glint/reference/wave.h) share. No Vulkan here.
//
// Grid conventions (everywhere in glint's water):
// - The grid is width x height cells, stored row-major: cell (x, y) is element y * width + x.
//   x runs along the image's columns, y along its rows (row 0 is the image's first row).
// - Positions in the grid (drops, bodies) are in cells: cell (x, y) covers [x, x+1) x [y, y+1), so its
//   centre is (x + 0.5, y + 0.5), and the grid covers [0, width] x [0, height].
// - Heights are in the caller's height unit (metres in a physical set-up); 0 is the rest level.
#pragma once

#include <cmath>
#include <cstdint>

namespace glint {

// How a grid edge treats the water that reaches it. Values match the shaders' kWaveBoundary* constants.
enum class WaveBoundary : uint32_t {
  // Neumann: the cell beyond the edge mirrors the edge cell. Waves reflect upright; volume is conserved.
  reflective = 0,
  // Dirichlet: the cell beyond the edge is held at 0 (a wall of obstacle cells just outside the grid).
  // Waves reflect inverted.
  fixed = 1,
  // The opposite edge's cells are the neighbours: tiling water. Must be set on both edges of an axis.
  // A drop or a body across the seam lands on both sides (reference::periodicCopies).
  periodic = 2,
  // Mur's first-order absorbing condition: an outgoing wave at normal incidence leaves the grid.
  // The edge cell follows h_edge_new = h_in + ((C - 1) / (C + 1)) (h_in_new - h_edge) with C = sqrt(k)
  // and h_in its inward neighbour; a corner where two absorbing edges meet uses its diagonal neighbour
  // with C / sqrt(2). Needs at least 3 cells across the axis.
  absorbing = 3,
  // A band of spongeWidth cells along the edge multiplies the velocity by
  // sigma(d) = 1 - spongeStrength * ((W - d) / W)^2 per step (d = cells from the edge, W = spongeWidth);
  // beyond the band the edge is reflective. Absorbs at every angle, at the cost of the band's cells, and
  // keeps the mean level. Only the velocity is damped: damping the height too makes the band a stiffer
  // medium that reflects (measured: 42% of a pulse's energy back with a 24-cell band, 1.5% without).
  sponge = 4,
};

const char* toString(WaveBoundary boundary);

// One mode per edge: xMin is column 0, xMax column width-1, yMin row 0, yMax row height-1.
struct WaveEdges {
  WaveBoundary xMin = WaveBoundary::reflective;
  WaveBoundary xMax = WaveBoundary::reflective;
  WaveBoundary yMin = WaveBoundary::reflective;
  WaveBoundary yMax = WaveBoundary::reflective;

  static constexpr WaveEdges all(WaveBoundary mode) { return {mode, mode, mode, mode}; }
};

// A drop: a smooth bump amplitude * (1 - (r / radius)^2)^2 for r < radius, centred at (x, y) in cells.
// Negative amplitudes make a dent (a falling drop pushes the water down).
struct WaveDrop {
  float x = 0;
  float y = 0;
  float radius = 3;
  float amplitude = -0.1f;
};

// A moving body (a boat): an elliptical footprint that displaces water where it is. Its first pose
// presses the footprint into the water (the water loses the body's displaced volume); each time its
// pose changes, the water gets the old footprint's volume back and loses the new footprint's; removing
// it gives the last footprint's volume back. So a move conserves the total exactly while both
// footprints lie in open water (a footprint cut by the grid's edge is rescaled to the part inside; one
// across a periodic seam lands whole, on both sides; one cut by obstacles is not rescaled), and a body
// leaves the total as it found it.
// The footprint's profile is depth * (1 - u^2)^2 with u the elliptical radius (u = 1 on the outline).
struct WaveBody {
  float x = 0;           // centre, in cells
  float y = 0;
  float heading = 0;     // radians; 0 points the length along +x, pi/2 along +y
  float halfLength = 4;  // semi-axis along the heading, in cells
  float halfWidth = 2;   // semi-axis across it, in cells
  float depth = 0.05f;   // how far the body pushes the surface down at its centre, in height units
};

// The stability bound of the explicit 5-point scheme in 2D: k = (c dt / dx)^2 <= 1/2.
inline constexpr float kMaxCourantSquared = 0.5f;
// What raiseStepRateForStability aims for: just under the bound, where the checkerboard mode of an
// undamped grid would otherwise grow linearly (a double root at exactly 1/2).
inline constexpr float kSafeCourantSquared = 0.49f;

// k = (c dt / dx)^2, computed in double as WaveSim and the reference both do.
inline double courantSquared(double waveSpeed, double stepSeconds, double cellSize) {
  const double courant = waveSpeed * stepSeconds / cellSize;
  return courant * courant;
}

// The per-step velocity factor d = exp(-gamma dt) for a damping rate gamma per second.
inline float dampingPerStep(double dampingPerSecond, double stepSeconds) {
  return static_cast<float>(std::exp(-dampingPerSecond * stepSeconds));
}

}  // namespace glint
