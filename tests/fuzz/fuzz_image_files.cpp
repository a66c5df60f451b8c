// Fuzz target: image files through glint::io. The input's bytes become a file with one of the
// extensions below and glint::io reads it; it must never crash, hang or leak, only return an error that
// names the file, or an image that holds what its size says.
// Input: one selector byte (its low bits pick the extension, its top bit readSubimages instead of
// readImage), then the file's bytes. tests/fuzz/corpus/image_files/ holds small real files so prefixed.
#include <glint/io.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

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

// Where the CPU paths that consume a read image plug in: ToksvigMipGenerator's CPU reference (from
// glint/reference/) builds a mip chain from `image` here when it lands. Until then every pixel is
// read, so that AddressSanitizer checks the whole buffer is there.
void consumeImage(const glint::io::FloatImage& image) {
  volatile float sum = 0.0f;
  for (float value : image.pixels) sum = sum + (std::isfinite(value) ? value : 0.0f);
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
  const std::string path = g_directory + "/input" + kExtensions[(selector & 0x7f) % std::size(kExtensions)];
  const std::span<const uint8_t> bytes = input.takeRest();
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  if (selector & 0x80) {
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
