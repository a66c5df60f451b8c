// glint/grid_mesh.h: the tessellated plane that a WaveSim surface displaces.
//
// Each vertex carries only its uv, at texel centres of a columns x rows texture:
// uv = ((i + 0.5) / columns, (j + 0.5) / rows). Built with the same size as the simulation grid, each
// vertex reads exactly one texel of the published surface (the seed's 128 x 128 plane); built finer or
// coarser, the sampler's bilinear filter interpolates. The vertex shader maps uv to the plane's position
// (see shaders/include/glint/water_surface.glsl) and adds the height.
//
// Triangles: an indexed triangle list, two per quad, wound counter-clockwise when seen from +y with
// u along +x and v along +z (a right-handed, y-up world). Upload the two arrays as you upload any mesh.
#pragma once

#include <glint/status.h>

#include <cstdint>
#include <vector>

namespace glint {

struct GridMesh {
  uint32_t columns = 0;           // vertices along u
  uint32_t rows = 0;              // vertices along v
  std::vector<float> uvs;         // 2 floats per vertex, row by row (v outer, u inner)
  std::vector<uint32_t> indices;  // 6 per quad
};

// columns, rows in [2, 4096]. Errors name the bad argument.
Result<GridMesh> buildGridMesh(uint32_t columns, uint32_t rows);

}  // namespace glint
