#include <glint/grid_mesh.h>

#include <string>

namespace glint {

Result<GridMesh> buildGridMesh(uint32_t columns, uint32_t rows) {
  constexpr uint32_t kLargest = 4096;
  for (auto [name, value] : {std::pair{"columns", columns}, std::pair{"rows", rows}}) {
    if (value < 2 || value > kLargest)
      return Status::error(ErrorCode::invalidArgument, std::string("buildGridMesh: ") + name + " = " +
                                                           std::to_string(value) + ": must be in [2, " +
                                                           std::to_string(kLargest) + "]");
  }
  GridMesh mesh;
  mesh.columns = columns;
  mesh.rows = rows;
  // Filled in place rather than appended: at 4096 x 4096 that is 33 million floats and 100 million
  // indices, and per-element appends made the largest mesh take seconds.
  mesh.uvs.resize(size_t(columns) * rows * 2);
  float* uv = mesh.uvs.data();
  for (uint32_t j = 0; j < rows; ++j) {
    const float v = (float(j) + 0.5f) / float(rows);
    for (uint32_t i = 0; i < columns; ++i) {
      *uv++ = (float(i) + 0.5f) / float(columns);
      *uv++ = v;
    }
  }
  mesh.indices.resize(size_t(columns - 1) * (rows - 1) * 6);
  uint32_t* index = mesh.indices.data();
  for (uint32_t j = 0; j + 1 < rows; ++j) {
    for (uint32_t i = 0; i + 1 < columns; ++i) {
      const uint32_t a = j * columns + i;  // (u, v)
      const uint32_t b = a + 1;            // (u + 1, v)
      const uint32_t c = a + columns;      // (u, v + 1)
      const uint32_t d = c + 1;            // (u + 1, v + 1)
      // (c - a) x (b - a) = +z x +x = +y: counter-clockwise seen from above.
      index[0] = a;
      index[1] = c;
      index[2] = b;
      index[3] = b;
      index[4] = c;
      index[5] = d;
      index += 6;
    }
  }
  return mesh;
}

}  // namespace glint
