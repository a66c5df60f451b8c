// The demo's scene: a pond in a square of the x-z plane, [-halfExtent, halfExtent]^2, water at rest at
// y = 0, y up. One terrain height field (a CPU function, sampled once into a texture) is the single
// source of truth for the floor that is drawn, the floor that refraction and caustics hit, and the
// obstacle mask (banks, a beach and rocks that reach the surface) handed to WaveSim.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace pond {

inline constexpr float kHalfExtent = 1.0f;         // the water square is 2 x 2 world units
inline constexpr float kTerrainHalfExtent = 1.6f;  // the land around it reaches further
inline constexpr float kWaterLevel = 0.0f;

// Terrain height (world units) at a point of the square, and how much of it is rock (0..1).
struct TerrainPoint {
  float height;
  float rock;
};
TerrainPoint terrainAt(glm::vec2 xz);
inline float terrainHeight(glm::vec2 xz) { return terrainAt(xz).height; }

// The terrain sampled at texel centres of a size x size grid over [-kTerrainHalfExtent,
// kTerrainHalfExtent]^2, row by row (z outer): height and rock, interleaved.
std::vector<float> sampleTerrain(uint32_t size);

// 1 where the terrain reaches the water surface (a fixed cell for the simulation), else 0; a
// width x height grid over the square at texel centres.
std::vector<uint8_t> obstacleMask(uint32_t width, uint32_t height);

// The boat's loop: a closed path around the pond that keeps clear of the rocks. t in seconds.
struct BoatPose {
  glm::vec2 position;  // x, z
  glm::vec2 heading;   // unit direction of travel
};
BoatPose boatPose(float seconds);

// A simple hull (triangle list; position and normal per vertex, 6 floats), bow along +x, in a boat frame
// with the waterline at y = 0.
std::vector<float> boatHullVertices();
inline constexpr float kBoatLength = 0.18f;
inline constexpr float kBoatBeam = 0.07f;

// Uniform [0, 1) pseudo-random numbers from a seed, for rain.
float hash(uint32_t seed);

}  // namespace pond
