#include <glint/grid_mesh.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <utility>

TEST_CASE("the grid mesh puts vertices at texel centres and faces up", "[grid]") {
  glint::Result<glint::GridMesh> mesh = glint::buildGridMesh(5, 3);
  REQUIRE(mesh.ok());
  CHECK(mesh->columns == 5);
  CHECK(mesh->rows == 3);
  REQUIRE(mesh->uvs.size() == 5 * 3 * 2);
  REQUIRE(mesh->indices.size() == 4 * 2 * 6);
  // Every vertex, row by row (v outer, u inner), at its texel centre.
  for (uint32_t j = 0; j < 3; ++j)
    for (uint32_t i = 0; i < 5; ++i) {
      INFO("vertex " << i << ", " << j);
      CHECK(mesh->uvs[(j * 5 + i) * 2] == Approx((i + 0.5f) / 5.0f));
      CHECK(mesh->uvs[(j * 5 + i) * 2 + 1] == Approx((j + 0.5f) / 3.0f));
    }
  // The triangles face up and tile the rectangle between the first and last centres: their areas add up
  // to 0.8 x 2/3 and no two share a centroid (a missing triangle, or one drawn twice, breaks one of these).
  double area = 0.0;
  std::set<std::pair<long, long>> centroids;
  for (size_t t = 0; t < mesh->indices.size(); t += 3) {
    for (size_t k = 0; k < 3; ++k) REQUIRE(mesh->indices[t + k] < 5 * 3);
    // With u as x and v as z, the y component of (p1 - p0) x (p2 - p0) must be positive.
    const float* p0 = &mesh->uvs[mesh->indices[t] * 2];
    const float* p1 = &mesh->uvs[mesh->indices[t + 1] * 2];
    const float* p2 = &mesh->uvs[mesh->indices[t + 2] * 2];
    const float ax = p1[0] - p0[0], az = p1[1] - p0[1], bx = p2[0] - p0[0], bz = p2[1] - p0[1];
    const float twiceArea = az * bx - ax * bz;
    CHECK(twiceArea > 0.0f);
    area += 0.5 * twiceArea;
    centroids.insert({std::lround((p0[0] + p1[0] + p2[0]) * 3000.0f), std::lround((p0[1] + p1[1] + p2[1]) * 3000.0f)});
  }
  CHECK(area == Approx(0.8 * 2.0 / 3.0));
  CHECK(centroids.size() == 4 * 2 * 2);
}

TEST_CASE("the grid mesh refuses degenerate and huge sizes", "[grid][errors]") {
  glint::Result<glint::GridMesh> tooSmall = glint::buildGridMesh(1, 8);
  CHECK(tooSmall.status().code() == glint::ErrorCode::invalidArgument);
  CHECK(tooSmall.message().find("columns = 1") != std::string::npos);
  glint::Result<glint::GridMesh> tooLarge = glint::buildGridMesh(8, 5000);
  CHECK(tooLarge.message().find("rows = 5000") != std::string::npos);
}
