#include <glint/io.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace glint;

namespace {

const std::string kNormals = std::string(GLINT_EXAMPLE_DATA_DIR) + "/normals/";
const std::string kOutput = std::string(GLINT_TEST_OUTPUT_DIR) + "/";

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("a real normal map reads as floats in [0, 1]", "[io]") {
  Result<io::FloatImage> image = io::readImage(kNormals + "pmndrs_normals_0007.png");
  INFO(image.message());
  REQUIRE(image.ok());
  CHECK(image->width == 501);
  CHECK(image->height == 512);
  CHECK(image->channels == 3);
  float lowest = 1, highest = 0;
  for (float v : image->pixels) {
    lowest = std::min(lowest, v);
    highest = std::max(highest, v);
  }
  CHECK(lowest >= 0.0f);
  CHECK(highest <= 1.0f);
  CHECK(highest > lowest);
}

TEST_CASE("EXR subimages round-trip exactly", "[io]") {
  std::vector<io::FloatImage> levels;
  for (uint32_t size : {5u, 2u, 1u}) {
    io::FloatImage level{size, size + 1, 4, {}};
    for (uint32_t i = 0; i < size * (size + 1) * 4; ++i) level.pixels.push_back(float(i) * 0.125f - 1.0f);
    levels.push_back(level);
  }
  const std::string path = kOutput + "round_trip.exr";
  Status written = io::writeSubimages(path, levels);
  INFO(written.message());
  REQUIRE(written.ok());
  Result<std::vector<io::FloatImage>> read = io::readSubimages(path);
  REQUIRE(read.ok());
  REQUIRE(read->size() == levels.size());
  for (size_t i = 0; i < levels.size(); ++i) {
    CHECK((*read)[i].width == levels[i].width);
    CHECK((*read)[i].height == levels[i].height);
    CHECK((*read)[i].pixels == levels[i].pixels);
  }
}

TEST_CASE("an RGBA PNG keeps its colour where alpha is below one", "[io]") {
  // Maps store data in the colour channels: writing must not divide them by alpha (premultiplied
  // input is OpenImageIO's default assumption), and reading must not multiply them back.
  io::FloatImage image{4, 2, 4, {}};
  for (uint32_t i = 0; i < 8; ++i) {
    const float alpha = float(i) / 7.0f;
    for (float v : {0.25f, 0.5f, 0.75f, alpha}) image.pixels.push_back(v);
  }
  const std::string path = kOutput + "straight_alpha.png";
  Status written = io::writeImage(path, image);
  INFO(written.message());
  REQUIRE(written.ok());
  Result<io::FloatImage> read = io::readImage(path);
  INFO(read.message());
  REQUIRE(read.ok());
  REQUIRE(read->pixels.size() == image.pixels.size());
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    INFO("value " << i);
    CHECK(std::abs(read->pixels[i] - image.pixels[i]) <= 0.5f / 255.0f + 1e-6f);
  }
}

TEST_CASE("bad files get errors that name the file and the problem", "[io][errors]") {
  SECTION("missing") {
    Result<io::FloatImage> image = io::readImage(kOutput + "does_not_exist.png");
    CHECK(image.status().code() == ErrorCode::ioError);
    CHECK(image.message().find("does_not_exist.png") != std::string::npos);
    CHECK(image.message().find("no such file") != std::string::npos);
  }
  SECTION("empty") {
    writeBytes(kOutput + "empty.png", "");
    Result<io::FloatImage> image = io::readImage(kOutput + "empty.png");
    CHECK(image.status().code() == ErrorCode::invalidFile);
    CHECK(image.message().find("empty file") != std::string::npos);
  }
  SECTION("not an image") {
    writeBytes(kOutput + "garbage.png", "this is not a PNG file at all, just text");
    Result<io::FloatImage> image = io::readImage(kOutput + "garbage.png");
    CHECK(image.status().code() == ErrorCode::invalidFile);
    CHECK(image.message().find("garbage.png") != std::string::npos);
  }
  SECTION("truncated") {
    const std::string whole = readBytes(kNormals + "pmndrs_normals_0001.png");
    writeBytes(kOutput + "truncated.png", whole.substr(0, whole.size() / 3));
    Result<io::FloatImage> image = io::readImage(kOutput + "truncated.png");
    CHECK_FALSE(image.ok());
    CHECK(image.message().find("truncated.png") != std::string::npos);
  }
  SECTION("a directory") {
    Result<io::FloatImage> image = io::readImage(kOutput);
    CHECK(image.status().code() == ErrorCode::ioError);
    CHECK(image.message().find("directory") != std::string::npos);
  }
}

TEST_CASE("a failed write leaves no file behind", "[io][errors]") {
  const std::string path = kOutput + "no_such_dir/out.exr";
  io::FloatImage image{2, 2, 1, {0, 1, 2, 3}};
  Status status = io::writeImage(path, image);
  CHECK_FALSE(status.ok());
  CHECK(status.message().find("out.exr") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(path));

  io::FloatImage inconsistent{4, 4, 1, {0, 1}};
  Status wrongSize = io::writeImage(kOutput + "inconsistent.exr", inconsistent);
  CHECK(wrongSize.code() == ErrorCode::invalidArgument);
  CHECK_FALSE(std::filesystem::exists(kOutput + "inconsistent.exr"));
}
