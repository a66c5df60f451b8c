// glint/io.h: image files through OpenImageIO (target glint::io, separate from the core so that an
// engine that does not want OpenImageIO never links it).
//
// Pixels travel as interleaved 32-bit floats, rows top to bottom. Integer formats are converted to
// [0, 1] (an 8-bit value c becomes c / 255), as OpenImageIO does.
#pragma once

#include <glint/normal_map.h>
#include <glint/status.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace glint::io {

struct FloatImage {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 0;
  std::vector<float> pixels;  // width * height * channels, interleaved

  float& at(uint32_t x, uint32_t y, uint32_t c) { return pixels[(size_t(y) * width + x) * channels + c]; }
  float at(uint32_t x, uint32_t y, uint32_t c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

// The largest width or height readImage accepts, so that a corrupt header cannot ask for terabytes.
inline constexpr uint32_t kMaxImageDimension = 32768;
// The most values (width * height * channels) one image may hold: 4 GiB of floats, 16384 x 16384 RGBA.
// readSubimages applies it to the sum over the subimages.
inline constexpr uint64_t kMaxImageValues = uint64_t(1) << 30;

// Reads the first subimage of any file OpenImageIO reads (PNG, TGA, JPEG, TIFF, EXR, ...). Errors name the
// file and the problem: missing, unreadable, truncated or corrupt, zero or absurd size. Pixels are decoded
// a band of rows at a time, so a small file whose header claims a large image costs no more memory than
// the pixels it really holds.
Result<FloatImage> readImage(const std::string& path);

// Writes one image; the format follows the extension. EXR and TIFF get 32-bit float channels, other
// formats 8 bits per channel (values clamped to [0, 1]). Channel names: R, G, B, A (or Y for one channel
// unless `channelNames` is given).
Status writeImage(const std::string& path, const FloatImage& image,
                  std::span<const std::string> channelNames = {});

// Writes several images as the subimages of one file (EXR or TIFF), e.g. the levels of a mip chain.
Status writeSubimages(const std::string& path, std::span<const FloatImage> images,
                      std::span<const std::string> channelNames = {});

// Reads every subimage of a file (the inverse of writeSubimages).
Result<std::vector<FloatImage>> readSubimages(const std::string& path);

// A tangent-space normal map read from a file, as texels in one NormalEncoding (glint/normal_map.h),
// ready for ToksvigMipGenerator or its CPU reference. The texels keep the file's precision: 8-bit codes
// stay 8-bit, 16-bit PNG and TIFF stay 16-bit, half and float files stay half and float.
struct NormalMapFile {
  uint32_t width = 0;
  uint32_t height = 0;
  NormalEncoding encoding = NormalEncoding::rgba8Unorm;
  std::vector<std::byte> bytes;  // NormalMapPixels layout of `encoding`
  uint32_t fileChannels = 0;     // what the file holds, for messages
  std::string fileType;          // "8-bit", "16-bit", "half" or "float"

  NormalMapPixels pixels() const { return {width, height, bytes}; }
};

// Reads a normal map. With no `encoding`, the file decides: 8-bit files with 2, 3 or 4 channels become
// rg8Unorm, rgb8Unorm or rgba8Unorm; 16-bit files rg16Unorm (2 channels) or rgba16Unorm (3 or 4);
// half files with 3 or 4 channels rgba16Float and float files rgba32Float (float files hold x, y, z as
// signed values, not as 2c - 1). A given encoding must suit the file: rgb8Unorm and rgba8Unorm take an
// 8-bit file with 3 or 4 channels (the file's count decides which), rg8Unorm and rg16Unorm the first two
// channels of an 8- or 16-bit file, rgba16Unorm a 16-bit file with 3 or 4, rgba16Float and rgba32Float a
// half or float file with 3 or 4. Errors name the file and the problem: every error readImage gives, 1
// channel or more than 4, a pixel type other than 8- or 16-bit unsigned, half or float, an encoding the
// file does not suit.
Result<NormalMapFile> readNormalMap(const std::string& path, std::optional<NormalEncoding> encoding = std::nullopt);

}  // namespace glint::io
