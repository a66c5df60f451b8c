// glint/io.h: image files through OpenImageIO (target glint::io, separate from the core so that an
// engine that does not want OpenImageIO never links it).
//
// Pixels travel as interleaved 32-bit floats, rows top to bottom. Integer formats are converted to
// [0, 1] (an 8-bit value c becomes c / 255), as OpenImageIO does.
#pragma once

#include <glint/status.h>

#include <cstdint>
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

}  // namespace glint::io
