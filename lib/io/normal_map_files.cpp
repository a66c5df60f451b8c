#include <glint/io.h>

#include <cstring>
#include <algorithm>
#include <new>

#include "image_input.h"

namespace glint::io {

namespace {

using detail::fileError;

enum class FileType { uint8, uint16, half, floating };

const char* describe(FileType type) {
  switch (type) {
    case FileType::uint8: return "8-bit";
    case FileType::uint16: return "16-bit";
    case FileType::half: return "half";
    case FileType::floating: return "float";
  }
  return "?";
}

OIIO::TypeDesc readType(FileType type) {
  switch (type) {
    case FileType::uint8: return OIIO::TypeDesc::UINT8;
    case FileType::uint16: return OIIO::TypeDesc::UINT16;
    case FileType::half: return OIIO::TypeDesc::HALF;
    case FileType::floating: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::FLOAT;
}

// The encoding for a file of `channels` channels of `type`, as asked (or picked when not asked), or an
// error that says why the file does not suit it.
Result<NormalEncoding> chooseEncoding(const std::string& path, FileType type, uint32_t channels,
                                      std::optional<NormalEncoding> asked) {
  const std::string file = std::to_string(channels) + "-channel " + describe(type) + " file";
  auto unsuitable = [&](NormalEncoding encoding, const char* needs) {
    return fileError(ErrorCode::invalidFile, path,
                     std::string("a ") + file + " cannot be read as " + toString(encoding) + " (it needs " + needs + ")");
  };
  if (!asked) {
    switch (type) {
      case FileType::uint8:
        return channels == 2 ? NormalEncoding::rg8Unorm
                             : (channels == 3 ? NormalEncoding::rgb8Unorm : NormalEncoding::rgba8Unorm);
      case FileType::uint16: return channels == 2 ? NormalEncoding::rg16Unorm : NormalEncoding::rgba16Unorm;
      case FileType::half:
      case FileType::floating:
        if (channels == 2)
          return fileError(ErrorCode::invalidFile, path,
                           "a " + file + ": glint reconstructs z only for 8- and 16-bit (BC5-style) maps");
        return type == FileType::half ? NormalEncoding::rgba16Float : NormalEncoding::rgba32Float;
    }
  }
  const bool integer = type == FileType::uint8 || type == FileType::uint16;
  switch (*asked) {
    case NormalEncoding::rgba8Unorm:
    case NormalEncoding::rgb8Unorm:
      if (type != FileType::uint8 || channels < 3) return unsuitable(*asked, "an 8-bit file with 3 or 4 channels");
      return channels == 3 ? NormalEncoding::rgb8Unorm : NormalEncoding::rgba8Unorm;
    case NormalEncoding::rg8Unorm:
      if (type != FileType::uint8) return unsuitable(*asked, "an 8-bit file");
      return NormalEncoding(*asked);
    case NormalEncoding::rg16Unorm:
      if (type != FileType::uint16) return unsuitable(*asked, "a 16-bit file");
      return NormalEncoding(*asked);
    case NormalEncoding::rgba16Unorm:
      if (type != FileType::uint16 || channels < 3) return unsuitable(*asked, "a 16-bit file with 3 or 4 channels");
      return NormalEncoding(*asked);
    case NormalEncoding::rgba16Float:
    case NormalEncoding::rgba32Float:
      if (integer || channels < 3)
        return unsuitable(*asked, "a half or float file with 3 or 4 channels, holding signed x, y, z");
      return NormalEncoding(*asked);
  }
  return fileError(ErrorCode::invalidArgument, path,
                   "encoding " + std::to_string(uint32_t(*asked)) + " is not a NormalEncoding");
}

// Copies `count` channels of `channels` from each file texel into each texel of the encoding, filling
// the encoding's remaining channels (if any) with `fill`.
template <class T>
void pack(const std::vector<T>& file, uint32_t channels, size_t texels, uint32_t count, uint32_t outChannels, T fill,
          std::vector<std::byte>& out) {
  out.resize(texels * outChannels * sizeof(T));
  T* to = reinterpret_cast<T*>(out.data());
  for (size_t i = 0; i < texels; ++i) {
    for (uint32_t c = 0; c < outChannels; ++c) to[i * outChannels + c] = c < count ? file[i * channels + c] : fill;
  }
}

// Like readImage, a band of rows (of tiles) at a time, the buffer growing only after each band is read:
// a small file whose header claims a large map costs no more memory than the pixels it really holds.
template <class T>
Status readPixels(OIIO::ImageInput& in, const std::string& path, FileType type, std::vector<T>& pixels) {
  constexpr size_t kBandBytes = size_t(8) << 20;
  const OIIO::ImageSpec& spec = in.spec();
  const size_t rowValues = size_t(spec.width) * size_t(spec.nchannels);
  const bool tiled = spec.tile_width > 0;
  const int step = tiled ? std::max(1, spec.tile_height) : 1;
  const size_t rowsPerBand = std::max<size_t>(1, kBandBytes / (rowValues * sizeof(T)));
  const int bandRows = int(std::max<size_t>(1, rowsPerBand / size_t(step)) * size_t(step));
  const int subimage = in.current_subimage();
  for (int row = 0; row < spec.height; row += bandRows) {
    const int rows = std::min(bandRows, spec.height - row);
    pixels.resize((size_t(row) + size_t(rows)) * rowValues);
    T* band = pixels.data() + size_t(row) * rowValues;
    const int ybegin = spec.y + row;
    const bool read = tiled ? in.read_tiles(subimage, 0, spec.x, spec.x + spec.width, ybegin, ybegin + rows, spec.z,
                                            spec.z + 1, 0, spec.nchannels, readType(type), band)
                            : in.read_scanlines(subimage, 0, ybegin, ybegin + rows, spec.z, 0, spec.nchannels,
                                                readType(type), band);
    if (!read)
      return fileError(ErrorCode::invalidFile, path,
                       "cannot read the pixels (truncated or corrupt?): " + detail::lastError(&in));
  }
  return {};
}

Result<NormalMapFile> read(const std::string& path, std::optional<NormalEncoding> asked) {
  auto opened = detail::openImage(path);
  if (!opened) return opened.status();
  OIIO::ImageInput& in = *opened.value();
  const OIIO::ImageSpec& spec = in.spec();
  if (Status status = detail::checkSpec(spec, path); !status) return status;
  const uint32_t channels = uint32_t(spec.nchannels);
  if (channels == 1)
    return fileError(ErrorCode::invalidFile, path,
                     "1 channel (a height or roughness map?): a normal map has 2 (x, y), 3 or 4 channels");
  if (channels > 4)
    return fileError(ErrorCode::invalidFile, path,
                     std::to_string(channels) + " channels: a normal map has 2 (x, y), 3 or 4 channels");

  FileType type;
  switch (spec.format.basetype) {
    case OIIO::TypeDesc::UINT8: type = FileType::uint8; break;
    case OIIO::TypeDesc::UINT16: type = FileType::uint16; break;
    case OIIO::TypeDesc::HALF: type = FileType::half; break;
    case OIIO::TypeDesc::FLOAT:
    case OIIO::TypeDesc::DOUBLE: type = FileType::floating; break;
    default:
      return fileError(ErrorCode::invalidFile, path,
                       std::string("pixel type ") + spec.format.c_str() +
                           ": glint reads 8- and 16-bit unsigned, half and float normal maps");
  }
  Result<NormalEncoding> encoding = chooseEncoding(path, type, channels, asked);
  if (!encoding) return encoding.status();
  // An explicit float encoding reads a half file as float, exactly.
  if (*encoding == NormalEncoding::rgba32Float) type = FileType::floating;

  NormalMapFile out;
  out.width = uint32_t(spec.width);
  out.height = uint32_t(spec.height);
  out.encoding = *encoding;
  out.fileChannels = channels;
  out.fileType = describe(type);
  const size_t texels = size_t(out.width) * out.height;
  const bool twoChannel = isTwoChannel(*encoding);
  const uint32_t outChannels = twoChannel ? 2 : (*encoding == NormalEncoding::rgb8Unorm ? 3 : 4);
  const uint32_t copied = twoChannel ? 2 : std::min(channels, 4u);
  Status status;
  if (type == FileType::uint8) {
    std::vector<uint8_t> pixels;
    if (status = readPixels(in, path, type, pixels); status) pack<uint8_t>(pixels, channels, texels, copied, outChannels, 255, out.bytes);
  } else if (type == FileType::uint16) {
    std::vector<uint16_t> pixels;
    if (status = readPixels(in, path, type, pixels); status)
      pack<uint16_t>(pixels, channels, texels, copied, outChannels, 65535, out.bytes);
  } else if (type == FileType::half) {
    std::vector<uint16_t> pixels;  // IEEE half bits
    if (status = readPixels(in, path, type, pixels); status)
      pack<uint16_t>(pixels, channels, texels, copied, outChannels, 0x3c00, out.bytes);  // 1.0
  } else {
    std::vector<float> pixels;
    if (status = readPixels(in, path, type, pixels); status) pack<float>(pixels, channels, texels, copied, outChannels, 1.0f, out.bytes);
  }
  in.close();
  if (!status) return status;
  return out;
}

}  // namespace

Result<NormalMapFile> readNormalMap(const std::string& path, std::optional<NormalEncoding> encoding) {
  // A header may claim a size within the limits that memory still cannot hold.
  try {
    return read(path, encoding);
  } catch (const std::bad_alloc&) {
    return fileError(ErrorCode::outOfMemory, path, "too large to read into memory");
  }
}

}  // namespace glint::io
