// Fuzz target: image files through glint::io. The input's bytes become a file with one of the
// extensions below and glint::io reads it; it must never crash, hang or leak, only return an error that
// names the file, or an image that holds what its size says.
// Every image read then goes through ToksvigMipGenerator's CPU reference path (consumeImage).
// Input: one selector byte (its low 6 bits pick the extension; bit 7: readSubimages instead of
// readImage; bit 6: readNormalMap instead, then the reference mip chain of the map), then the file's bytes. tests/fuzz/corpus/image_files/ holds small real files so prefixed.
#include <glint/io.h>
#include <glint/reference/toksvig_mips.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz_input.h"

namespace {

// The formats glint's tools read, and one OpenImageIO does not know by name (it then tries every reader).
const char* const kExtensions[] = {".png", ".exr", ".tga", ".tif", ".jpg", ".hdr", ".bin", ".PNG"};

std::string g_directory;

// ToksvigMipGenerator's CPU path, as glint-bake mips --cpu runs it on a file: the reference chain and
// its derived maps, from what readImage or readNormalMap returned. The footprints and the decode must
// hold for any size and any values (NaN and infinities included) without reading out of bounds.
void consumeNormals(uint32_t width, uint32_t height, std::vector<float> normals) {
  std::vector<glint::reference::MipLevel> chain = glint::reference::toksvigMipChain(width, height, normals);
  GLINT_FUZZ_CHECK(chain.size() == glint::reference::mipLevelCount(width, height), "%zu levels for %u x %u",
                   chain.size(), width, height);
  GLINT_FUZZ_CHECK(chain.back().width == 1 && chain.back().height == 1, "the last level is %u x %u",
                   chain.back().width, chain.back().height);
  (void)glint::reference::toksvigFactorMaps(chain, 64.0f);
  (void)glint::reference::ggxAlphaMaps(chain, 0.3f);
}

void consumeImage(const glint::io::FloatImage& image) {
  // The first three channels as a normal (fewer: the missing ones 1), as the CPU reference takes them.
  std::vector<float> normals(size_t(image.width) * image.height * 3, 1.0f);
  for (size_t texel = 0; texel < size_t(image.width) * image.height; ++texel)
    for (uint32_t c = 0; c < std::min(image.channels, 3u); ++c)
      normals[texel * 3 + c] = image.pixels[texel * image.channels + c] * 2.0f - 1.0f;
  consumeNormals(image.width, image.height, std::move(normals));
}

void consumeNormalMap(const glint::io::NormalMapFile& map, const std::string& path) {
  GLINT_FUZZ_CHECK(map.bytes.size() == size_t(map.width) * map.height * glint::bytesPerTexel(map.encoding),
                   "%s: %zu bytes for %u x %u %s", path.c_str(), map.bytes.size(), map.width, map.height,
                   glint::toString(map.encoding));
  glint::NormalDecoding decoding;
  decoding.encoding = map.encoding;
  glint::Result<std::vector<glint::reference::MipLevel>> chain = glint::reference::toksvigMipChain(map.pixels(), decoding);
  GLINT_FUZZ_CHECK(chain.ok(), "%s: the reference refused what readNormalMap returned: %s", path.c_str(),
                   chain.message().c_str());
  GLINT_FUZZ_CHECK(chain->size() == glint::reference::mipLevelCount(map.width, map.height), "%s: %zu levels",
                   path.c_str(), chain->size());
  (void)glint::reference::toksvigFactorMaps(chain.value(), 16.0f);
}

void checkImage(const glint::io::FloatImage& image, const std::string& path) {
  GLINT_FUZZ_CHECK(image.width >= 1 && image.width <= glint::io::kMaxImageDimension, "%s: width %u", path.c_str(),
                   image.width);
  GLINT_FUZZ_CHECK(image.height >= 1 && image.height <= glint::io::kMaxImageDimension, "%s: height %u", path.c_str(),
                   image.height);
  GLINT_FUZZ_CHECK(image.channels >= 1 && image.channels <= 16, "%s: %u channels", path.c_str(), image.channels);
  GLINT_FUZZ_CHECK(image.pixels.size() == size_t(image.width) * image.height * image.channels,
                   "%s: %zu floats for %u x %u x %u", path.c_str(), image.pixels.size(), image.width, image.height,
                   image.channels);
  consumeImage(image);
}

void checkError(const glint::Status& status, const std::string& path) {
  GLINT_FUZZ_CHECK(status.code() == glint::ErrorCode::ioError || status.code() == glint::ErrorCode::invalidFile,
                   "%s: code %s", path.c_str(), glint::toString(status.code()));
  GLINT_FUZZ_CHECK(status.message().find(path) != std::string::npos, "'%s' does not name the file",
                   status.message().c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // One thread: reproducible runs, and no thread pool for LeakSanitizer to wonder about.
  OIIO::attribute("threads", 1);
  OIIO::attribute("exr_threads", 1);
  g_directory = (std::filesystem::temp_directory_path() / ("glint-fuzz-image-" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(g_directory);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(g_directory, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  glint::fuzz::FuzzInput input(data, size);
  const uint8_t selector = input.takeByte();
  const std::string path = g_directory + "/input" + kExtensions[(selector & 0x3f) % std::size(kExtensions)];
  const std::span<const uint8_t> bytes = input.takeRest();
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  if (selector & 0x40) {
    glint::Result<glint::io::NormalMapFile> map = glint::io::readNormalMap(path);
    if (map) {
      consumeNormalMap(map.value(), path);
    } else {
      checkError(map.status(), path);
    }
  } else if (selector & 0x80) {
    glint::Result<std::vector<glint::io::FloatImage>> images = glint::io::readSubimages(path);
    if (images) {
      for (const glint::io::FloatImage& image : images.value()) checkImage(image, path);
    } else {
      checkError(images.status(), path);
    }
  } else {
    glint::Result<glint::io::FloatImage> image = glint::io::readImage(path);
    if (image) {
      checkImage(image.value(), path);
    } else {
      checkError(image.status(), path);
    }
  }
  return 0;
}
