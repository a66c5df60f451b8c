#include <glint/normal_map.h>

namespace glint {

uint32_t bytesPerTexel(NormalEncoding encoding) {
  switch (encoding) {
    case NormalEncoding::rgba8Unorm: return 4;
    case NormalEncoding::rgb8Unorm: return 3;
    case NormalEncoding::rg8Unorm: return 2;
    case NormalEncoding::rg16Unorm: return 4;
    case NormalEncoding::rgba16Unorm: return 8;
    case NormalEncoding::rgba16Float: return 8;
    case NormalEncoding::rgba32Float: return 16;
  }
  return 0;
}

const char* toString(NormalEncoding encoding) {
  switch (encoding) {
    case NormalEncoding::rgba8Unorm: return "rgba8Unorm";
    case NormalEncoding::rgb8Unorm: return "rgb8Unorm";
    case NormalEncoding::rg8Unorm: return "rg8Unorm";
    case NormalEncoding::rg16Unorm: return "rg16Unorm";
    case NormalEncoding::rgba16Unorm: return "rgba16Unorm";
    case NormalEncoding::rgba16Float: return "rgba16Float";
    case NormalEncoding::rgba32Float: return "rgba32Float";
  }
  return "unknown";
}

bool isTwoChannel(NormalEncoding encoding) {
  return encoding == NormalEncoding::rg8Unorm || encoding == NormalEncoding::rg16Unorm;
}

}  // namespace glint
