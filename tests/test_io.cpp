#include <glint/io.h>

#include <OpenImageIO/imageio.h>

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
    CHECK(image.message().find("not an image") != std::string::npos);
  }
  SECTION("truncated") {
    const std::string whole = readBytes(kNormals + "pmndrs_normals_0001.png");
    writeBytes(kOutput + "truncated.png", whole.substr(0, whole.size() / 3));
    Result<io::FloatImage> image = io::readImage(kOutput + "truncated.png");
    CHECK(image.status().code() == ErrorCode::invalidFile);
    CHECK(image.message().find("truncated.png") != std::string::npos);
    CHECK(image.message().find("cannot read the pixels (truncated or corrupt?)") != std::string::npos);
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

namespace {

// A PNG of `width` x `height` RGBA that claims that size in its header but holds only the first bytes of
// its pixels: what a truncated download or a corrupt header looks like.
std::string truncatedPng(uint32_t width, uint32_t height) {
  auto crc = [](const std::string& bytes) {
    uint32_t value = 0xffffffffu;
    for (unsigned char byte : bytes) {
      value ^= byte;
      for (int bit = 0; bit < 8; ++bit) value = (value >> 1) ^ (0xedb88320u & (0u - (value & 1u)));
    }
    return ~value;
  };
  auto bigEndian = [](uint32_t value) {
    return std::string{char(value >> 24), char(value >> 16), char(value >> 8), char(value)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    return bigEndian(uint32_t(data.size())) + type + data + bigEndian(crc(type + data));
  };
  const std::string header = bigEndian(width) + bigEndian(height) + std::string{8, 6, 0, 0, 0};  // 8-bit RGBA
  // The start of a zlib stream (no compression) that stops long before the pixels do.
  const std::string pixels = std::string{0x78, 0x01, 0x00, 0x00, 0x40, char(0xff), char(0xbf)} + std::string(64, '\0');
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", header) + chunk("IDAT", pixels);
}

// The most resident memory the process has had (VmHWM), in bytes.
int64_t peakResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  return 0;
}

}  // namespace

TEST_CASE("a small file that claims a huge image is refused without allocating it", "[io][errors]") {
  // Regression (found while fuzzing glint::io): readImage allocated width * height * channels floats as
  // soon as it had read the header, so a 62-byte PNG claiming 32768 x 32768 RGBA took 16 GiB (all of it
  // zero-filled, two minutes here; std::bad_alloc, which ends a tool, under a memory limit).

  // Memory follows the pixels the file really holds, not what its header says: 8192 x 8192 RGBA would
  // be 1 GiB of floats. First, so that the peak is this read's (and so that a regression stops here,
  // before the next read could take 16 GiB).
  writeBytes(kOutput + "claims_8192.png", truncatedPng(8192, 8192));
  const int64_t peakBefore = peakResidentBytes();
  Result<io::FloatImage> large = io::readImage(kOutput + "claims_8192.png");
  const int64_t peakGrowth = peakResidentBytes() - peakBefore;
  CHECK_FALSE(large.ok());
  CHECK(large.status().code() == ErrorCode::invalidFile);
  INFO(large.message());
  INFO("peak resident memory grew by " << peakGrowth << " bytes");
  REQUIRE(peakGrowth < (256 << 20));

  // Beyond the size limit, refused from the header alone.
  writeBytes(kOutput + "claims_32768.png", truncatedPng(32768, 32768));
  Result<io::FloatImage> huge = io::readImage(kOutput + "claims_32768.png");
  REQUIRE_FALSE(huge.ok());
  INFO(huge.message());
  CHECK(huge.status().code() == ErrorCode::invalidFile);
  CHECK(huge.message().find("32768 x 32768") != std::string::npos);
}

TEST_CASE("a small file that claims a huge normal map is refused without allocating it", "[io][errors]") {
  // Regression: readNormalMap (the Toksvig tools' reader, which keeps the file's bit depth) allocated
  // the whole map from the header, so a 62-byte PNG claiming 16384 x 16384 RGBA took 1 GiB, zero-filled.
  // It now reads a band of rows at a time, as readImage does.
  writeBytes(kOutput + "claims_16384_normals.png", truncatedPng(16384, 16384));
  const int64_t peakBefore = peakResidentBytes();
  Result<io::NormalMapFile> map = io::readNormalMap(kOutput + "claims_16384_normals.png");
  const int64_t peakGrowth = peakResidentBytes() - peakBefore;
  REQUIRE_FALSE(map.ok());
  INFO(map.message());
  CHECK(map.status().code() == ErrorCode::invalidFile);
  INFO("peak resident memory grew by " << peakGrowth << " bytes");
  CHECK(peakGrowth < (256 << 20));
}

TEST_CASE("tiled files read the same as scanline files, across band boundaries", "[io]") {
  // readImage decodes a band of rows (of tiles) at a time: an image taller than a band, in tiles whose
  // height does not divide it, checks that the bands meet exactly.
  io::FloatImage image{1000, 600, 4, {}};  // 9.6 MB: two bands of rows
  image.pixels.resize(size_t(image.width) * image.height * image.channels);
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float(i % 65521) * 0.25f;
  for (const char* extension : {".exr", ".tif"}) {
    INFO(extension);
    const std::string path = kOutput + "tiled" + extension;
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), OIIO::TypeDesc::FLOAT);
    spec.tile_width = 64;
    spec.tile_height = 48;
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    REQUIRE(out->open(path, spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()));
    REQUIRE(out->close());
    Result<io::FloatImage> read = io::readImage(path);
    INFO(read.message());
    REQUIRE(read.ok());
    CHECK(read->width == image.width);
    CHECK(read->height == image.height);
    CHECK(read->pixels == image.pixels);
  }
  // And a scanline file of the same size.
  const Status written = io::writeImage(kOutput + "scanlines.exr", image);
  INFO(written.message());
  REQUIRE(written.ok());
  Result<io::FloatImage> read = io::readImage(kOutput + "scanlines.exr");
  REQUIRE(read.ok());
  CHECK(read->pixels == image.pixels);
}

TEST_CASE("8-bit files read back as c / 255, whatever their format", "[io]") {
  // OpenImageIO multiplies by 1 / 255, which can differ from c / 255 in the last bit.
  io::FloatImage image{7, 3, 3, {}};
  for (uint32_t i = 0; i < image.width * image.height * image.channels; ++i)
    image.pixels.push_back(float((i * 37) % 256) / 255.0f);
  for (const char* extension : {".png", ".tga"}) {
    INFO(extension);
    const std::string path = kOutput + "eight_bit" + extension;
    const Status written = io::writeImage(path, image);
    INFO(written.message());
    REQUIRE(written.ok());
    Result<io::FloatImage> read = io::readImage(path);
    INFO(read.message());
    REQUIRE(read.ok());
    REQUIRE(read->pixels.size() == image.pixels.size());
    for (size_t i = 0; i < image.pixels.size(); ++i) CHECK(read->pixels[i] == Approx(image.pixels[i]).epsilon(1e-6));
  }
}

namespace {

// The start of an OpenEXR file: magic, version (with `flags`), then attributes given as name, type and
// declared size, each followed by `value`.
struct ExrAttribute {
  std::string name, type;
  int32_t size;
  std::string value;
};

std::string exrHeader(uint32_t flags, const std::vector<ExrAttribute>& attributes) {
  auto little = [](uint32_t value) {
    return std::string{char(value), char(value >> 8), char(value >> 16), char(value >> 24)};
  };
  std::string bytes = little(20000630) + little(2 | flags);
  for (const ExrAttribute& attribute : attributes)
    bytes += attribute.name + '\0' + attribute.type + '\0' + little(uint32_t(attribute.size)) + attribute.value;
  return bytes + '\0';
}

}  // namespace

TEST_CASE("an OpenEXR header that claims more than the file holds is refused before OpenEXR allocates it",
          "[io][errors]") {
  // Regression (found by the image_files fuzzer): OpenEXR allocates an attribute at its declared size
  // before reading it, so a 1.5 KB file with string attributes claiming 985 MB each made readSubimages
  // take 2 GiB. The same holds for any extension: OpenImageIO falls back to every reader.
  for (const char* extension : {".exr", ".png"}) {
    INFO(extension);
    const std::string path = kOutput + "exr_bomb" + extension;
    writeBytes(path, exrHeader(0, {{"comments", "string", 1 << 30, "short"}}));
    const int64_t peakBefore = peakResidentBytes();
    Result<io::FloatImage> image = io::readImage(path);
    REQUIRE_FALSE(image.ok());
    INFO(image.message());
    CHECK(image.status().code() == ErrorCode::invalidFile);
    CHECK(image.message().find("'comments'") != std::string::npos);
    CHECK(peakResidentBytes() - peakBefore < (64 << 20));
  }
  // A data window past the size limit, which would size OpenEXR's offset tables.
  std::string window;
  for (int32_t value : {0, 0, 99999, 9})
    window += std::string{char(value), char(value >> 8), char(value >> 16), char(value >> 24)};
  writeBytes(kOutput + "exr_wide.exr", exrHeader(0, {{"dataWindow", "box2i", 16, window}}));
  Result<std::vector<io::FloatImage>> wide = io::readSubimages(kOutput + "exr_wide.exr");
  REQUIRE_FALSE(wide.ok());
  INFO(wide.message());
  CHECK(wide.message().find("100000 x 10") != std::string::npos);
}

TEST_CASE("an OpenEXR channel of a pixel type OpenEXR does not define is refused before OpenImageIO sees it",
          "[io][errors]") {
  // Regression (found by the image_files fuzzer): OpenImageIO 2.4 aborts the process on such a channel.
  auto little = [](int32_t value) {
    return std::string{char(value), char(value >> 8), char(value >> 16), char(value >> 24)};
  };
  // One channel "B": pixel type, pLinear and 3 reserved bytes, x and y sampling; then the list's end.
  auto channels = [&](int32_t pixelType) {
    return std::string("B") + '\0' + little(pixelType) + std::string(4, '\0') + little(1) + little(1) + '\0';
  };
  for (int32_t pixelType : {3, 514, -1}) {
    const std::string path = kOutput + "exr_pixel_type_" + std::to_string(pixelType) + ".exr";
    writeBytes(path, exrHeader(0, {{"channels", "chlist", 19, channels(pixelType)}}));
    Result<std::vector<io::FloatImage>> images = io::readSubimages(path);
    REQUIRE_FALSE(images.ok());
    INFO(images.message());
    CHECK(images.status().code() == ErrorCode::invalidFile);
    CHECK(images.message().find("channel 'B' has pixel type " + std::to_string(pixelType)) != std::string::npos);
  }
}
