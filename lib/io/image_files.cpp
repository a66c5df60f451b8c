#include <glint/io.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

Status checkSpec(const OIIO::ImageSpec& spec, const std::string& path, uint64_t budget) {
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
  const uint64_t values = uint64_t(spec.width) * uint64_t(spec.height) * uint64_t(spec.nchannels);
  if (values > budget)
    return fileError(ErrorCode::invalidFile, path,
                     std::to_string(spec.width) + " x " + std::to_string(spec.height) + " with " +
                         std::to_string(spec.nchannels) + " channels is larger than glint reads (" +
                         std::to_string(kMaxImageValues) + " values in all)");
  return {};
}

}  // namespace detail

namespace {

using detail::fileError;
using detail::lastError;

// How much one band of rows may take while it is decoded: the buffer grows by a band at a time, only
// after the band before it was read.
constexpr size_t kBandBytes = size_t(8) << 20;

// Reads the current subimage. `budget`: how many values it may still hold (kMaxImageValues less what
// earlier subimages of the file took).
Result<FloatImage> readCurrentSubimage(OIIO::ImageInput& in, const std::string& path, uint64_t budget) {
  const OIIO::ImageSpec& spec = in.spec();
  if (Status status = detail::checkSpec(spec, path, budget); !status) return status;
  FloatImage image;
  image.width = uint32_t(spec.width);
  image.height = uint32_t(spec.height);
  image.channels = uint32_t(spec.nchannels);

  // A header alone proves nothing about the pixels after it, so the buffer grows a band of rows (of
  // tiles, for a tiled file) at a time, each read before the next is allocated.
  const size_t rowValues = size_t(image.width) * image.channels;
  const bool tiled = spec.tile_width > 0;
  const int step = tiled ? std::max(1, spec.tile_height) : 1;
  const size_t rowsPerBand = std::max<size_t>(1, kBandBytes / (rowValues * sizeof(float)));
  const int bandRows = int(std::max<size_t>(1, rowsPerBand / size_t(step)) * size_t(step));
  // Each band is read in the file's own format and converted here: asked for floats, OpenImageIO
  // converts through a scratch buffer of 8 MiB per call, whatever the image's size. Files whose
  // channels differ in format are left to OpenImageIO's conversion.
  const bool oneFormat = spec.channelformats.empty();
  const OIIO::TypeDesc readAs = oneFormat ? OIIO::TypeDesc(OIIO::TypeDesc::UNKNOWN) : OIIO::TypeDesc::FLOAT;
  std::vector<unsigned char> native;
  const int subimage = in.current_subimage();
  for (int row = 0; row < spec.height; row += bandRows) {
    const int rows = std::min(bandRows, spec.height - row);
    const size_t bandValues = size_t(rows) * rowValues;
    image.pixels.resize(size_t(row) * rowValues + bandValues);
    float* band = image.pixels.data() + size_t(row) * rowValues;
    void* target = band;
    if (oneFormat) {
      native.resize(bandValues * spec.format.size());
      target = native.data();
    }
    const int ybegin = spec.y + row;
    const bool read = tiled ? in.read_tiles(subimage, 0, spec.x, spec.x + spec.width, ybegin, ybegin + rows, spec.z,
                                            spec.z + 1, 0, spec.nchannels, readAs, target)
                            : in.read_scanlines(subimage, 0, ybegin, ybegin + rows, spec.z, 0, spec.nchannels, readAs,
                                                target);
    if (!read)
      return fileError(ErrorCode::invalidFile, path,
                       "cannot read the pixels (truncated or corrupt?): " + lastError(&in));
    if (oneFormat && !OIIO::convert_pixel_values(spec.format, native.data(), OIIO::TypeDesc::FLOAT, band,
                                                 int(bandValues)))
      return fileError(ErrorCode::invalidFile, path,
                       std::string("cannot convert pixels of type ") + spec.format.c_str() + " to float");
  }
  return image;
}


}  // namespace

namespace {

// The size OpenEXR reads for an attribute type of fixed size, -1 for the others.
int32_t fixedExrSize(const std::string& type) {
  static const std::pair<const char*, int32_t> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"compression", 1}, {"lineOrder", 1}, {"envmap", 1}, {"deepImageState", 1},
      {"float", 4},  {"int", 4},    {"double", 8},      {"v2i", 8},       {"v2f", 8},    {"v2d", 16},
      {"v3i", 12},   {"v3f", 12},   {"v3d", 24},        {"m33f", 36},     {"m44f", 64},  {"m33d", 72},
      {"m44d", 128}, {"chromaticities", 32}, {"tiledesc", 9}, {"timecode", 8}, {"keycode", 28}, {"rational", 8}};
  for (const auto& [name, size] : kSizes)
    if (type == name) return size;
  return -1;
}

// OpenEXR 3.1 allocates each header attribute at the size the file declares before it compares that
// with the file (a string attribute is zero-filled, up to 2 GiB), and sizes its offset tables from the
// data window and tile size in the header. So before OpenImageIO hands a file to OpenEXR, its headers
// are walked here: every attribute must fit in what is left of the file, every data or display window
// must be within kMaxImageDimension, the offsets of a tiled part's tiles must fit in the file, and every
// channel's pixel type must be one OpenEXR defines. Found by the image_files fuzzer: a 1.5 KB file that
// made readSubimages take 2 GiB, and a channel of pixel type 514 on which OpenImageIO 2.4 aborts.
Status checkExrHeaders(const std::string& path, uint64_t fileSize) {
  std::ifstream file(path, std::ios::binary);
  auto readBytes = [&](void* data, size_t size) { return bool(file.read(static_cast<char*>(data), std::streamsize(size))); };
  auto readInt = [&](int32_t& value) {
    unsigned char bytes[4];
    if (!readBytes(bytes, 4)) return false;
    value = int32_t(uint32_t(bytes[0]) | uint32_t(bytes[1]) << 8 | uint32_t(bytes[2]) << 16 | uint32_t(bytes[3]) << 24);
    return true;
  };
  auto readName = [&](std::string& name) {  // null-terminated, at most 255 characters
    name.clear();
    for (char c; file.get(c);) {
      if (c == '\0') return true;
      if (name.size() == 255) return false;
      name.push_back(c);
    }
    return false;
  };
  auto corrupt = [&](const std::string& problem) {
    return fileError(ErrorCode::invalidFile, path, "corrupt OpenEXR header: " + problem);
  };
  int32_t magic = 0, version = 0;
  if (!readInt(magic) || magic != 20000630) return {};  // not an OpenEXR file
  if (!readInt(version)) return corrupt("no version");
  const bool multipart = (version & 0x1000) != 0;
  for (int part = 0;; ++part) {
    int64_t width = 0, height = 0;
    uint32_t tileWidth = 0, tileHeight = 0;
    for (std::string name, type;;) {
      if (!readName(name)) return corrupt("an attribute name runs past 255 characters or the end of the file");
      if (name.empty()) break;
      int32_t size = 0;
      if (!readName(type) || !readInt(size)) return corrupt("attribute '" + name + "' is cut short");
      const uint64_t left = fileSize - std::min<uint64_t>(fileSize, uint64_t(file.tellg()));
      if (size < 0 || uint64_t(size) > left)
        return corrupt("attribute '" + name + "' (" + type + ") claims " + std::to_string(size) + " bytes, but only " +
                       std::to_string(left) + " are left in the file");
      const std::streampos next = file.tellg() + std::streamoff(size);
      // OpenEXR reads a value of a fixed-size type at its own size and the channel list up to its
      // terminator, whatever size the file declares: a different size would make its reading and this
      // walk part ways (the fuzzer found a 30-byte lineOrder that sent OpenEXR into a 2 GB "string").
      if (const int32_t fixed = fixedExrSize(type); fixed >= 0 && size != fixed)
        return corrupt("attribute '" + name + "' (" + type + ") claims " + std::to_string(size) + " bytes, not " +
                       std::to_string(fixed));
      if (type == "chlist") {
        int64_t used = 0;
        for (std::string channel;;) {
          if (!readName(channel)) return corrupt("attribute '" + name + "' has a channel name past 255 characters");
          used += int64_t(channel.size()) + 1;
          if (channel.empty()) break;
          used += 16;  // pixel type, pLinear + 3 reserved, x and y sampling
          if (used > size) break;
          // OpenImageIO 2.4 aborts the process on a pixel type OpenEXR does not define (the fuzzer found it).
          int32_t pixelType = 0;
          if (!readInt(pixelType)) return corrupt("attribute '" + name + "' is cut short");
          if (pixelType < 0 || pixelType > 2)
            return corrupt("channel '" + channel + "' has pixel type " + std::to_string(pixelType) +
                           " (OpenEXR's are 0: uint, 1: half, 2: float)");
          file.seekg(12, std::ios::cur);
        }
        if (used != size)
          return corrupt("attribute '" + name + "' (chlist) claims " + std::to_string(size) +
                         " bytes, but its channels take " + (used > size ? "more" : std::to_string(used)));
      }
      if (type == "box2i" && size == 16 && (name == "dataWindow" || name == "displayWindow")) {
        int32_t box[4];
        for (int32_t& value : box)
          if (!readInt(value)) return corrupt("attribute '" + name + "' is cut short");
        const int64_t boxWidth = int64_t(box[2]) - box[0] + 1, boxHeight = int64_t(box[3]) - box[1] + 1;
        if (boxWidth > int64_t(kMaxImageDimension) || boxHeight > int64_t(kMaxImageDimension))
          return fileError(ErrorCode::invalidFile, path,
                           "absurd size " + std::to_string(boxWidth) + " x " + std::to_string(boxHeight) + " (" +
                               name + "; at most " + std::to_string(kMaxImageDimension) + " per side)");
        if (name == "dataWindow") width = boxWidth, height = boxHeight;
      } else if (type == "tiledesc" && size == 9) {
        int32_t sizes[2];
        if (!readInt(sizes[0]) || !readInt(sizes[1])) return corrupt("attribute '" + name + "' is cut short");
        tileWidth = uint32_t(sizes[0]);
        tileHeight = uint32_t(sizes[1]);
        if (tileWidth == 0 || tileHeight == 0) return corrupt("tiles of size 0");
      }
      file.seekg(next);
    }
    if (tileWidth > 0 && width > 0 && height > 0) {
      const uint64_t tiles = uint64_t((width + tileWidth - 1) / tileWidth) * uint64_t((height + tileHeight - 1) / tileHeight);
      if (tiles > fileSize / 8)
        return corrupt(std::to_string(tiles) + " tiles of " + std::to_string(tileWidth) + " x " +
                       std::to_string(tileHeight) + " need more offsets than the file holds");
    }
    if (!multipart || file.peek() == 0 || !file) break;  // multi-part headers end with an empty one
  }
  return {};
}

}  // namespace

Result<std::unique_ptr<OIIO::ImageInput>> detail::openImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fileError(ErrorCode::ioError, path, "no such file");
  if (std::filesystem::is_directory(path, ec)) return fileError(ErrorCode::ioError, path, "is a directory");
  const uint64_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) return fileError(ErrorCode::ioError, path, "cannot read its size: " + ec.message());
  if (fileSize == 0) return fileError(ErrorCode::invalidFile, path, "empty file");
  // Whatever its extension: OpenImageIO tries every reader on a file the one its name suggests refuses.
  if (Status status = checkExrHeaders(path, fileSize); !status) return status;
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
    image = readCurrentSubimage(*in.value(), path, kMaxImageValues);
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
  uint64_t budget = kMaxImageValues;
  for (int subimage = 0; in.value()->seek_subimage(subimage, 0); ++subimage) {
    Result<FloatImage> image = readCurrentSubimage(*in.value(), path, budget);
    if (!image) return image.status();
    budget -= image->pixels.size();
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
