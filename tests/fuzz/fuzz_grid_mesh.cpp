// Fuzz target: a description built from raw bytes, validated by the function that takes it. The pattern
// every glint description follows (WaveSimDesc, the specular LUT and Toksvig mip descriptions copy this
// file):
//   1. build the description from the input, every field from raw bytes (any value of its type, so that
//      the limits, and the overflows just past them, are reachable);
//   2. call the function that validates it: the object's create, or better a validate(desc, limits)
//      that needs no device, so that the fuzzer runs thousands of descriptions a second;
//   3. hold the answer to the contract the header documents: an error has the right code and names the
//      bad field and its value; a success is exactly what was asked for.
// Input: columns (4 bytes, little-endian), rows (4 bytes).
#include <glint/grid_mesh.h>

#include <algorithm>
#include <string>

#include "fuzz_input.h"

namespace {

constexpr uint32_t kLeast = 2;  // the range glint/grid_mesh.h documents
constexpr uint32_t kMost = 4096;

bool inRange(uint32_t value) { return value >= kLeast && value <= kMost; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  glint::fuzz::FuzzInput input(data, size);
  const uint32_t columns = input.takeUint32();
  const uint32_t rows = input.takeUint32();

  glint::Result<glint::GridMesh> mesh = glint::buildGridMesh(columns, rows);

  if (!inRange(columns) || !inRange(rows)) {
    GLINT_FUZZ_CHECK(!mesh.ok(), "%u x %u was accepted", columns, rows);
    GLINT_FUZZ_CHECK(mesh.status().code() == glint::ErrorCode::invalidArgument, "%s", mesh.message().c_str());
    const std::string named = !inRange(columns) ? "columns = " + std::to_string(columns) : "rows = " + std::to_string(rows);
    GLINT_FUZZ_CHECK(mesh.message().find(named) != std::string::npos, "'%s' does not name '%s'", mesh.message().c_str(),
                     named.c_str());
    return 0;
  }
  GLINT_FUZZ_CHECK(mesh.ok(), "%u x %u was refused: %s", columns, rows, mesh.message().c_str());
  const size_t vertices = size_t(columns) * rows;
  GLINT_FUZZ_CHECK(mesh->columns == columns && mesh->rows == rows, "size");
  GLINT_FUZZ_CHECK(mesh->uvs.size() == vertices * 2, "%zu uvs", mesh->uvs.size());
  GLINT_FUZZ_CHECK(mesh->indices.size() == size_t(columns - 1) * (rows - 1) * 6, "%zu indices", mesh->indices.size());
  // Every element of a small mesh; of a large one (the fuzzer finds 4096 x 4096 at once), a stride
  // through it that still visits every row, so that a big input costs about what a small one does.
  const size_t stride = std::max<size_t>(1, vertices / 65536) | 1;
  for (size_t i = 0; i < mesh->indices.size(); i += stride)
    GLINT_FUZZ_CHECK(mesh->indices[i] < vertices, "index %u of %zu vertices", mesh->indices[i], vertices);
  GLINT_FUZZ_CHECK(mesh->indices.back() == vertices - 1, "the last index is %u", mesh->indices.back());
  for (size_t i = 0; i < mesh->uvs.size(); i += stride)
    GLINT_FUZZ_CHECK(mesh->uvs[i] > 0.0f && mesh->uvs[i] < 1.0f, "uv %g outside the texture", mesh->uvs[i]);
  return 0;
}
