// Private to glint::io: opening an image file for reading and checking what its header claims, shared
// by every reader so that each bad file gets the same clear error.
#pragma once

#include <glint/io.h>
#include <glint/status.h>

#include <OpenImageIO/imageio.h>

#include <memory>
#include <string>

namespace glint::io::detail {

// "'<path>': <problem>"
Status fileError(ErrorCode code, const std::string& path, const std::string& problem);
// OpenImageIO's last error for `in` (or the global one when null), without trailing newlines.
std::string lastError(const OIIO::ImageInput* in);
// Missing, a directory, empty, or not an image OpenImageIO reads: each its own error.
Result<std::unique_ptr<OIIO::ImageInput>> openImage(const std::string& path);
// Zero or absurd size (more than kMaxImageDimension a side, or 3D), a channel count outside 1..16, or
// more than `budget` values (width * height * channels; a multi-image read passes what is left of it).
Status checkSpec(const OIIO::ImageSpec& spec, const std::string& path, uint64_t budget = kMaxImageValues);

}  // namespace glint::io::detail
