// glint::io::readNormalMap: encodings picked from the file or asked for, bit depth kept, and every kind
// of bad file refused with an error that names the file and the problem.
#include <glint/io.h>

#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

using namespace glint;

namespace {

const std::string kNormals = std::string(GLINT_EXAMPLE_DATA_DIR) + "/normals/";
const std::string kOutput = std::string(GLINT_TEST_OUTPUT_DIR) + "/";

// Writes `pixels` (interleaved T) as a file of `type`, an alpha channel left as it is (not premultiplied).
template <class T>
void writeFile(const std::string& path, int width, int height, int channels, OIIO::TypeDesc type,
               const std::vector<T>& pixels) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  OIIO::ImageSpec spec(width, height, channels, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  REQUIRE(out->open(path, spec));
  REQUIRE(out->write_image(OIIO::TypeDesc(OIIO::BaseTypeFromC<T>::value), pixels.data()));
  REQUIRE(out->close());
}

void writeBytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// An uncompressed 24-bit TGA header claiming width x height, with no pixels after it.
std::string tgaHeader(uint16_t width, uint16_t height) {
  std::string header(18, '\0');
  header[2] = 2;  // uncompressed true colour
  header[12] = char(width & 0xff);
  header[13] = char(width >> 8);
  header[14] = char(height & 0xff);
  header[15] = char(height >> 8);
  header[16] = 24;
  return header;
}

template <class T>
std::vector<T> values(const io::NormalMapFile& file) {
  std::vector<T> out(file.bytes.size() / sizeof(T));
  std::memcpy(out.data(), file.bytes.data(), file.bytes.size());
  return out;
}

void expectError(const Result<io::NormalMapFile>& result, const std::string& file, const std::string& problem) {
  REQUIRE_FALSE(result.ok());
  INFO(result.message());
  CHECK(result.message().find(file) != std::string::npos);
  CHECK(result.message().find(problem) != std::string::npos);
}

// A file that is there but wrong: invalidFile (io.h), as opposed to one that cannot be opened (ioError).
void expectInvalidFile(const Result<io::NormalMapFile>& result, const std::string& file, const std::string& problem) {
  expectError(result, file, problem);
  CHECK(result.status().code() == ErrorCode::invalidFile);
}

}  // namespace

TEST_CASE("a real 8-bit normal map reads as its own 8-bit codes", "[io][normals]") {
  Result<io::NormalMapFile> map = io::readNormalMap(kNormals + "pmndrs_normals_0007.png");
  INFO(map.message());
  REQUIRE(map.ok());
  CHECK(map->width == 501);
  CHECK(map->height == 512);
  CHECK(map->encoding == NormalEncoding::rgb8Unorm);
  CHECK(map->fileChannels == 3);
  CHECK(map->fileType == "8-bit");
  Result<io::FloatImage> floats = io::readImage(kNormals + "pmndrs_normals_0007.png");
  REQUIRE(floats.ok());
  REQUIRE(map->bytes.size() == floats->pixels.size());
  size_t mismatches = 0;
  for (size_t i = 0; i < map->bytes.size(); ++i)
    mismatches += uint8_t(map->bytes[i]) != uint8_t(std::lround(floats->pixels[i] * 255.0f));
  CHECK(mismatches == 0);
  CHECK(map->pixels().bytes.size() == size_t(501) * 512 * bytesPerTexel(map->encoding));
}

TEST_CASE("the file's type and channels pick the encoding, and 16 bits stay 16 bits", "[io][normals]") {
  const int w = 3, h = 2;
  SECTION("8-bit, 2 and 4 channels") {
    writeFile(kOutput + "rg8.png", w, h, 2, OIIO::TypeDesc::UINT8, std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
    Result<io::NormalMapFile> rg = io::readNormalMap(kOutput + "rg8.png");
    REQUIRE(rg.ok());
    CHECK(rg->encoding == NormalEncoding::rg8Unorm);
    CHECK(values<uint8_t>(*rg) == std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
    std::vector<uint8_t> rgba(w * h * 4);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 9);
    writeFile(kOutput + "rgba8.png", w, h, 4, OIIO::TypeDesc::UINT8, rgba);
    Result<io::NormalMapFile> map = io::readNormalMap(kOutput + "rgba8.png");
    REQUIRE(map.ok());
    CHECK(map->encoding == NormalEncoding::rgba8Unorm);
    CHECK(values<uint8_t>(*map) == rgba);
    // The fourth channel is data: it comes back as stored, and is not multiplied into the others.
    Result<io::FloatImage> floats = io::readImage(kOutput + "rgba8.png");
    REQUIRE(floats.ok());
    for (size_t i = 0; i < rgba.size(); ++i) CHECK(std::lround(floats->pixels[i] * 255.0f) == rgba[i]);
    // Asked for two channels of it: x and y, z to be reconstructed.
    Result<io::NormalMapFile> asRg = io::readNormalMap(kOutput + "rgba8.png", NormalEncoding::rg8Unorm);
    REQUIRE(asRg.ok());
    CHECK(values<uint8_t>(*asRg)[2] == rgba[4]);
  }
  SECTION("JPEG and TGA") {
    std::vector<uint8_t> rgb(w * h * 3, 128);
    for (const char* name : {"rgb8.jpg", "rgb8.tga"}) {
      INFO(name);
      writeFile(kOutput + name, w, h, 3, OIIO::TypeDesc::UINT8, rgb);
      Result<io::NormalMapFile> map = io::readNormalMap(kOutput + name);
      REQUIRE(map.ok());
      CHECK(map->encoding == NormalEncoding::rgb8Unorm);
      CHECK(map->width == uint32_t(w));
      CHECK(map->bytes.size() == rgb.size());
    }
  }
  SECTION("16-bit PNG and TIFF") {
    std::vector<uint16_t> rgb(w * h * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint16_t(12345 + 1001 * i);  // not multiples of 257
    writeFile(kOutput + "rgb16.png", w, h, 3, OIIO::TypeDesc::UINT16, rgb);
    Result<io::NormalMapFile> map = io::readNormalMap(kOutput + "rgb16.png");
    INFO(map.message());
    REQUIRE(map.ok());
    CHECK(map->encoding == NormalEncoding::rgba16Unorm);
    CHECK(map->fileType == "16-bit");
    const std::vector<uint16_t> read = values<uint16_t>(*map);
    for (size_t i = 0; i < size_t(w * h); ++i) {
      for (int c = 0; c < 3; ++c) CHECK(read[i * 4 + c] == rgb[i * 3 + c]);
      CHECK(read[i * 4 + 3] == 65535);
    }
    std::vector<uint16_t> rg(w * h * 2);
    for (size_t i = 0; i < rg.size(); ++i) rg[i] = uint16_t(40000 + 3 * i);
    writeFile(kOutput + "rg16.tif", w, h, 2, OIIO::TypeDesc::UINT16, rg);
    Result<io::NormalMapFile> twoChannels = io::readNormalMap(kOutput + "rg16.tif");
    REQUIRE(twoChannels.ok());
    CHECK(twoChannels->encoding == NormalEncoding::rg16Unorm);
    CHECK(values<uint16_t>(*twoChannels) == rg);
  }
  SECTION("half and float") {
    std::vector<float> xyz = {0.5f, -0.25f, 0.75f, 0.0f, 0.0f, 1.0f, -1.0f, 0.0f, 0.0f,
                              0.1f, 0.2f,   0.3f,  0.0f, 1.0f, 0.0f, 0.6f,  0.0f, 0.8f};
    writeFile(kOutput + "xyz_float.exr", w, h, 3, OIIO::TypeDesc::FLOAT, xyz);
    Result<io::NormalMapFile> floats = io::readNormalMap(kOutput + "xyz_float.exr");
    REQUIRE(floats.ok());
    CHECK(floats->encoding == NormalEncoding::rgba32Float);
    const std::vector<float> read = values<float>(*floats);
    for (size_t i = 0; i < size_t(w * h); ++i)
      for (int c = 0; c < 3; ++c) CHECK(read[i * 4 + c] == xyz[i * 3 + c]);
    writeFile(kOutput + "xyz_half.exr", w, h, 3, OIIO::TypeDesc::HALF, xyz);
    Result<io::NormalMapFile> halves = io::readNormalMap(kOutput + "xyz_half.exr");
    REQUIRE(halves.ok());
    CHECK(halves->encoding == NormalEncoding::rgba16Float);
    CHECK(values<uint16_t>(*halves)[3] == 0x3c00);  // the added fourth channel: 1.0
    Result<io::NormalMapFile> widened = io::readNormalMap(kOutput + "xyz_half.exr", NormalEncoding::rgba32Float);
    REQUIRE(widened.ok());
    CHECK(values<float>(*widened)[1] == -0.25f);
  }
}

TEST_CASE("an encoding the file does not suit is refused, naming both", "[io][normals][errors]") {
  writeFile(kOutput + "rgb16_small.png", 2, 2, 3, OIIO::TypeDesc::UINT16, std::vector<uint16_t>(12, 30000));
  expectError(io::readNormalMap(kOutput + "rgb16_small.png", NormalEncoding::rgb8Unorm), "rgb16_small.png",
              "3-channel 16-bit file cannot be read as rgb8Unorm");
  expectError(io::readNormalMap(kNormals + "pmndrs_normals_0001.png", NormalEncoding::rgba32Float),
              "pmndrs_normals_0001.png", "8-bit file cannot be read as rgba32Float");
  expectError(io::readNormalMap(kNormals + "pmndrs_normals_0001.png", NormalEncoding::rg16Unorm),
              "pmndrs_normals_0001.png", "needs a 16-bit file");
  writeFile(kOutput + "xy_float.exr", 2, 2, 2, OIIO::TypeDesc::FLOAT, std::vector<float>(8, 0.1f));
  expectError(io::readNormalMap(kOutput + "xy_float.exr"), "xy_float.exr", "reconstructs z only");
}

TEST_CASE("bad normal-map files get a clear error, never a crash", "[io][normals][errors]") {
  SECTION("missing, empty, not an image, a directory") {
    expectError(io::readNormalMap(kOutput + "no_such_normals.png"), "no_such_normals.png", "no such file");
    writeBytes(kOutput + "empty_normals.png", "");
    expectError(io::readNormalMap(kOutput + "empty_normals.png"), "empty_normals.png", "empty file");
    writeBytes(kOutput + "corrupt_normals.png", "\x89PNG\r\n\x1a\n but then nothing a PNG has");
    expectInvalidFile(io::readNormalMap(kOutput + "corrupt_normals.png"), "corrupt_normals.png",
                      "not an image OpenImageIO can read");
    expectError(io::readNormalMap(kOutput), kOutput, "directory");
  }
  SECTION("truncated") {
    std::ifstream in(kNormals + "pmndrs_normals_0020.png", std::ios::binary);
    const std::string whole((std::istreambuf_iterator<char>(in)), {});
    writeBytes(kOutput + "truncated_normals.png", whole.substr(0, whole.size() / 2));
    expectInvalidFile(io::readNormalMap(kOutput + "truncated_normals.png"), "truncated_normals.png",
                      "cannot read the pixels (truncated or corrupt?)");
  }
  SECTION("zero and absurd sizes") {
    writeBytes(kOutput + "absurd.tga", tgaHeader(40000, 40000));
    expectError(io::readNormalMap(kOutput + "absurd.tga"), "absurd.tga", "absurd size 40000 x 40000");
    writeBytes(kOutput + "zero.tga", tgaHeader(0, 16));
    expectInvalidFile(io::readNormalMap(kOutput + "zero.tga"), "zero.tga", "zero size (0 x 16)");
    // A size within the limits whose pixels are not there.
    writeBytes(kOutput + "no_pixels.tga", tgaHeader(2000, 2000));
    expectError(io::readNormalMap(kOutput + "no_pixels.tga"), "no_pixels.tga", "truncated or corrupt");
  }
  SECTION("wrong channel counts and pixel types") {
    writeFile(kOutput + "height.png", 4, 4, 1, OIIO::TypeDesc::UINT8, std::vector<uint8_t>(16, 100));
    expectError(io::readNormalMap(kOutput + "height.png"), "height.png", "1 channel");
    writeFile(kOutput + "five.tif", 2, 2, 5, OIIO::TypeDesc::UINT8, std::vector<uint8_t>(20, 7));
    expectError(io::readNormalMap(kOutput + "five.tif"), "five.tif", "5 channels");
    writeFile(kOutput + "signed.tif", 2, 2, 3, OIIO::TypeDesc::INT16, std::vector<int16_t>(12, -5));
    expectError(io::readNormalMap(kOutput + "signed.tif"), "signed.tif", "pixel type");
  }
}
