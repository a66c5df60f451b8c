#include <glint/grid_mesh.h>

#include <catch2/catch.hpp>

TEST_CASE("the grid mesh puts vertices at texel centres and faces up", "[grid]") {
  glint::Result<glint::GridMesh> mesh = glint::buildGridMesh(5, 3);
  REQUIRE(mesh.ok());
  CHECK(mesh->uvs.size() == 5 * 3 * 2);
  CHECK(mesh->indices.size() == 4 * 2 * 6);
  CHECK(mesh->uvs[0] == Approx(0.1f));
  CHECK(mesh->uvs[1] == Approx(1.0f / 6.0f));
  CHECK(mesh->uvs[(5 * 3 - 1) * 2] == Approx(0.9f));
  CHECK(mesh->uvs[(5 * 3 - 1) * 2 + 1] == Approx(5.0f / 6.0f));
  for (size_t t = 0; t < mesh->indices.size(); t += 3) {
    // With u as x and v as z, the y component of (p1 - p0) x (p2 - p0) must be positive.
    const float* p0 = &mesh->uvs[mesh->indices[t] * 2];
    const float* p1 = &mesh->uvs[mesh->indices[t + 1] * 2];
    const float* p2 = &mesh->uvs[mesh->indices[t + 2] * 2];
    const float ax = p1[0] - p0[0], az = p1[1] - p0[1], bx = p2[0] - p0[0], bz = p2[1] - p0[1];
    CHECK(az * bx - ax * bz > 0.0f);
  }
}

TEST_CASE("the grid mesh refuses degenerate and huge sizes", "[grid][errors]") {
  glint::Result<glint::GridMesh> tooSmall = glint::buildGridMesh(1, 8);
  CHECK(tooSmall.status().code() == glint::ErrorCode::invalidArgument);
  CHECK(tooSmall.message().find("columns = 1") != std::string::npos);
  glint::Result<glint::GridMesh> tooLarge = glint::buildGridMesh(8, 5000);
  CHECK(tooLarge.message().find("rows = 5000") != std::string::npos);
}
