#include <glint/io.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <memory>
#include <new>

#include "image_input.h"

namespace glint::io {

namespace detail {

Status fileError(ErrorCode code, const std::string& path, const std::string& problem) {
  return Status::error(code, "'" + path + "': " + problem);
}

std::string lastError(const OIIO::ImageInput* in) {
  std::string text = in != nullptr ? in->geterror() : OIIO::geterror();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text.empty() ? "unknown OpenImageIO error" : text;
}

Status checkSpec(const OIIO::ImageSpec& spec, const std::string& path) {
  if (spec.width <= 0 || spec.height <= 0)
    return fileError(ErrorCode::invalidFile, path,
                     "zero size (" + std::to_string(spec.width) + " x " + std::to_string(spec.height) + ")");
  if (spec.width > int(kMaxImageDimension) || spec.height > int(kMaxImageDimension) || spec.depth > 1)
    return fileError(ErrorCode::invalidFile, path,
                     "absurd size " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + " x " +
                         std::to_string(spec.depth) + " (at most " + std::to_string(kMaxImageDimension) +
                         " per side, 2D only)");
  if (spec.nchannels <= 0 || spec.nchannels > 16)
    return fileError(ErrorCode::invalidFile, path, std::to_string(spec.nchannels) + " channels");
  return {};
}

}  // namespace detail

namespace {

using detail::fileError;
using detail::lastError;

Result<FloatImage> readCurrentSubimage(OIIO::ImageInput& in, const std::string& path) {
  const OIIO::ImageSpec& spec = in.spec();
  if (Status status = detail::checkSpec(spec, path); !status) return status;
  FloatImage image;
  image.width = uint32_t(spec.width);
  image.height = uint32_t(spec.height);
  image.channels = uint32_t(spec.nchannels);
  image.pixels.resize(size_t(image.width) * image.height * image.channels);
  if (!in.read_image(in.current_subimage(), 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    return fileError(ErrorCode::invalidFile, path, "cannot read the pixels (truncated or corrupt?): " + lastError(&in));
  return image;
}

}  // namespace

Result<std::unique_ptr<OIIO::ImageInput>> detail::openImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fileError(ErrorCode::ioError, path, "no such file");
  if (std::filesystem::is_directory(path, ec)) return fileError(ErrorCode::ioError, path, "is a directory");
  if (std::filesystem::file_size(path, ec) == 0) return fileError(ErrorCode::invalidFile, path, "empty file");
  // Image files here are data (normals, roughness), not pictures: a fourth channel must come back as
  // stored, not multiplied into the other three as OpenImageIO does by default for PNG.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return fileError(ErrorCode::invalidFile, path, "not an image OpenImageIO can read: " + lastError(nullptr));
  return in;
}

namespace {

std::vector<std::string> defaultNames(uint32_t channels) {
  if (channels == 1) return {"Y"};
  std::vector<std::string> names;
  const char* rgba[] = {"R", "G", "B", "A"};
  for (uint32_t c = 0; c < channels; ++c) names.push_back(c < 4 ? rgba[c] : "C" + std::to_string(c));
  return names;
}

Status checkImage(const std::string& path, const FloatImage& image) {
  if (image.width == 0 || image.height == 0 || image.channels == 0)
    return fileError(ErrorCode::invalidArgument, path, "nothing to write: an image of size 0");
  if (image.pixels.size() != size_t(image.width) * image.height * image.channels)
    return fileError(ErrorCode::invalidArgument, path,
                     "the image holds " + std::to_string(image.pixels.size()) + " floats, not width * height * channels");
  return {};
}

OIIO::ImageSpec specFor(const FloatImage& image, std::span<const std::string> names, bool floatFile) {
  OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels),
                       floatFile ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  std::vector<std::string> channelNames = names.empty() ? defaultNames(image.channels)
                                                        : std::vector<std::string>(names.begin(), names.end());
  spec.channelnames = channelNames;
  if (image.channels == 4) spec.alpha_channel = 3;
  // Our colour channels are data (normals, heights), never premultiplied: without this OpenImageIO
  // divides them by alpha when it writes formats that store straight alpha, such as PNG.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  return spec;
}

bool isFloatFormat(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr" || ext == ".tif" || ext == ".tiff" || ext == ".hdr";
}

}  // namespace

namespace {
Result<std::vector<FloatImage>> readAllSubimages(const std::string& path);
}  // namespace

Result<FloatImage> readImage(const std::string& path) {
  auto in = detail::openImage(path);
  if (!in) return in.status();
  // A header may claim a size within the limits that memory still cannot hold.
  Result<FloatImage> image = fileError(ErrorCode::outOfMemory, path, "too large to read into memory");
  try {
    image = readCurrentSubimage(*in.value(), path);
  } catch (const std::bad_alloc&) {
  }
  in.value()->close();
  return image;
}

Result<std::vector<FloatImage>> readSubimages(const std::string& path) {
  try {
    return readAllSubimages(path);
  } catch (const std::bad_alloc&) {
    return fileError(ErrorCode::outOfMemory, path, "too large to read into memory");
  }
}

namespace {

Result<std::vector<FloatImage>> readAllSubimages(const std::string& path) {
  auto in = detail::openImage(path);
  if (!in) return in.status();
  std::vector<FloatImage> images;
  for (int subimage = 0; in.value()->seek_subimage(subimage, 0); ++subimage) {
    Result<FloatImage> image = readCurrentSubimage(*in.value(), path);
    if (!image) return image.status();
    images.push_back(std::move(image).value());
  }
  in.value()->close();
  return images;
}

}  // namespace

Status writeImage(const std::string& path, const FloatImage& image, std::span<const std::string> channelNames) {
  return writeSubimages(path, std::span(&image, 1), channelNames);
}

namespace {

// Writes into `temporary` (same extension as path, so OpenImageIO picks the same format).
Status writeSubimagesTo(const std::string& path, const std::string& temporary, std::span<const FloatImage> images,
                        std::span<const std::string> channelNames) {
  const bool floatFile = isFloatFormat(path);
  auto out = OIIO::ImageOutput::create(temporary);
  if (!out) return fileError(ErrorCode::ioError, path, "no OpenImageIO writer for this extension");
  if (images.size() > 1 && !out->supports("multiimage"))
    return fileError(ErrorCode::invalidArgument, path, "this format cannot hold several subimages (use .exr or .tif)");

  std::vector<OIIO::ImageSpec> specs;
  for (const FloatImage& image : images) {
    specs.push_back(specFor(image, channelNames, floatFile));
    // Multi-part EXR wants one display window for all parts: the first (largest) image's.
    specs.back().full_width = int(images[0].width);
    specs.back().full_height = int(images[0].height);
  }
  const bool opened = images.size() == 1 ? out->open(temporary, specs[0])
                                         : out->open(temporary, int(specs.size()), specs.data());
  if (!opened) return fileError(ErrorCode::ioError, path, "cannot open for writing: " + out->geterror());
  for (size_t i = 0; i < images.size(); ++i) {
    if (i > 0 && !out->open(temporary, specs[i], OIIO::ImageOutput::AppendSubimage))
      return fileError(ErrorCode::ioError, path, "cannot append subimage " + std::to_string(i) + ": " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, images[i].pixels.data()))
      return fileError(ErrorCode::ioError, path, "cannot write: " + out->geterror());
  }
  if (!out->close()) return fileError(ErrorCode::ioError, path, "cannot finish writing: " + out->geterror());
  return {};
}

}  // namespace

// The file appears whole or not at all: it is written beside its destination and renamed.
Status writeSubimages(const std::string& path, std::span<const FloatImage> images,
                      std::span<const std::string> channelNames) {
  if (images.empty()) return fileError(ErrorCode::invalidArgument, path, "no images to write");
  for (const FloatImage& image : images)
    if (Status status = checkImage(path, image); !status) return status;
  const std::filesystem::path target(path);
  std::filesystem::path temporary = target;
  temporary.replace_filename(target.stem().string() + ".glint-partial" + target.extension().string());
  Status status = writeSubimagesTo(path, temporary.string(), images, channelNames);
  std::error_code ec;
  if (status) {
    std::filesystem::rename(temporary, target, ec);
    if (ec) status = fileError(ErrorCode::ioError, path, "cannot rename the finished file into place: " + ec.message());
  }
  if (!status) std::filesystem::remove(temporary, ec);
  return status;
}

}  // namespace glint::io
