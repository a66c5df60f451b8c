// glint/normal_map.h: how the texels of a tangent-space normal map (and of a roughness map) are stored,
// and how glint turns them into normals. Plain C++: shared by the GPU mip generator
// (glint/toksvig_mip_generator.h), its CPU reference (glint/reference/toksvig_mips.h) and glint::io.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace glint {

// How a texel's bytes become a normal (x, y, z):
// - UNORM channels decode as 2c / (2^bits - 1) - 1. For 8 bits there is no exact zero (the codes nearest
//   it decode to -1/255 and +1/255), and with each component up to 1/255 off, decoded lengths range
//   0.9933..1.0067 even for a perfect map (every code a unit normal rounds to).
// - Two-channel encodings (BC5-style) hold x and y; z = sqrt(max(0, 1 - x^2 - y^2)) (z >= 0).
// - Float encodings hold x, y, z as they are (signed, not 2c - 1).
// A fourth channel is ignored. Multi-byte channels are in the host's byte order.
enum class NormalEncoding : uint32_t {
  rgba8Unorm,   // 4 bytes a texel; engine images VK_FORMAT_R8G8B8A8_UNORM or VK_FORMAT_B8G8R8A8_UNORM
  rgb8Unorm,    // 3 bytes; engine images VK_FORMAT_R8G8B8_UNORM (many devices cannot sample it, lavapipe
                // among them: give such maps as host texels, which glint widens to RGBA8 on upload)
  rg8Unorm,     // 2 bytes; VK_FORMAT_R8G8_UNORM
  rg16Unorm,    // 4 bytes (two uint16); VK_FORMAT_R16G16_UNORM
  rgba16Unorm,  // 8 bytes (four uint16); VK_FORMAT_R16G16B16A16_UNORM: 16-bit PNG and TIFF normal maps
  rgba16Float,  // 8 bytes (four IEEE half); VK_FORMAT_R16G16B16A16_SFLOAT
  rgba32Float,  // 16 bytes (four float); VK_FORMAT_R32G32B32A32_SFLOAT
};

// Which way the green channel points. glint's decoded normals follow the OpenGL convention (glTF,
// Blender, Unity: +y points up the image as it is displayed); a DirectX-convention map (Unreal, 3ds Max:
// +y points down) has its y negated on decode. Blue (z) points out of the surface in both.
enum class GreenConvention : uint32_t { openGL, directX };

struct NormalDecoding {
  NormalEncoding encoding = NormalEncoding::rgba8Unorm;
  GreenConvention green = GreenConvention::openGL;
  // Scale each decoded base normal to unit length before anything is averaged. On by default: an
  // 8-bit map is up to 0.6% off unit length by quantization alone and real maps are often 5% off
  // (examples/data/normals/README.md); without it that error reads as variance the surface does not
  // have (and short base normals darken the highlight, as the seed's notes say).
  bool renormalize = true;
};
// Either way, a texel that decodes to the zero vector or to a non-finite value (a float map with NaN or
// infinity in it) counts as the zero vector: it adds no direction to an average, only shortens it.

// Host texels of a normal map: `width` x `height` texels, rows top to bottom, tightly packed, each texel
// laid out as the NormalDecoding::encoding it goes with says. Not owned.
struct NormalMapPixels {
  uint32_t width = 0;
  uint32_t height = 0;
  std::span<const std::byte> bytes;
};

// What a roughness map holds. GGX alpha (the parameter of D, glint/toksvig.h) is perceptual roughness
// squared; engines and glTF usually store perceptual roughness.
enum class RoughnessUnit : uint32_t { perceptual, alpha };

// Bytes a texel of `encoding` takes on the host; 0 for a value that is not a NormalEncoding.
uint32_t bytesPerTexel(NormalEncoding encoding);
// "rgba8Unorm", ...; "unknown" for a value that is not a NormalEncoding.
const char* toString(NormalEncoding encoding);
bool isTwoChannel(NormalEncoding encoding);

}  // namespace glint
