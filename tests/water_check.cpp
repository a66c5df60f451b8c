// water-check: checks the pond demo's output images for what a broken renderer would get wrong.
//
//   water-check frames A.png B.png               two frames of one run: a real picture (not one colour),
//                                                with water, and the water moved between them
//   water-check wake BOAT.png NOBOAT.png N W H    frame N (60 per second), W x H, with and without the
//                                                boat: the difference lies along the boat's recent path
//   water-check window SHOT.xwd W H [OUT.png]    a screenshot (X window dump) of the viewer, cropped to
//                                                W x H, shows water; OUT.png: also written as a PNG
// Prints what it measured; exits non-zero with the reason when a check fails. Like the other checkers
// the tests run (check_lut_file, check_mips_files), it takes its arguments by position.
#include <glint/io.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "water/pond_renderer.h"
#include "water/pond_scene.h"

namespace {

struct Rgb {
  uint32_t width = 0, height = 0;
  std::vector<float> pixels;  // 3 per pixel, in [0, 1]
  glm::vec3 at(uint32_t x, uint32_t y) const {
    const float* p = &pixels[(size_t(y) * width + x) * 3];
    return {p[0], p[1], p[2]};
  }
};

Rgb load(const std::string& path) {
  glint::Result<glint::io::FloatImage> image = glint::io::readImage(path);
  if (!image) throw std::runtime_error(image.message());
  if (image->channels < 3) throw std::runtime_error(path + ": not an RGB image");
  Rgb out{image->width, image->height, {}};
  for (size_t i = 0; i < size_t(out.width) * out.height; ++i)
    for (uint32_t c = 0; c < 3; ++c) out.pixels.push_back(image->pixels[i * image->channels + c]);
  return out;
}

// Water here is blue-green: more green and blue than red, and not the grass (which is green, not blue).
bool looksLikeWater(glm::vec3 c) { return c.b > c.r + 0.04f && c.g > c.r + 0.02f && c.b > 0.2f; }

int fail(const std::string& why) {
  std::fprintf(stderr, "water-check: FAILED: %s\n", why.c_str());
  return 1;
}

struct Picture {
  double lumaStddev = 0, mean = 0, waterShare = 0;
};

Picture describe(const Rgb& image) {
  double sum = 0, sum2 = 0;
  size_t water = 0;
  for (uint32_t y = 0; y < image.height; ++y)
    for (uint32_t x = 0; x < image.width; ++x) {
      const glm::vec3 c = image.at(x, y);
      const double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
      sum += luma;
      sum2 += luma * luma;
      water += looksLikeWater(c) ? 1 : 0;
    }
  const double n = double(image.width) * image.height;
  Picture p;
  p.mean = sum / n;
  p.lumaStddev = std::sqrt(std::max(sum2 / n - p.mean * p.mean, 0.0));
  p.waterShare = double(water) / n;
  return p;
}

int checkPicture(const Rgb& image, const std::string& name) {
  const Picture p = describe(image);
  std::printf("%s: mean %.3f, luma stddev %.3f, water-coloured pixels %.1f%%\n", name.c_str(), p.mean, p.lumaStddev,
              100 * p.waterShare);
  if (p.mean < 0.08) return fail(name + " is (nearly) black");
  if (p.lumaStddev < 0.03) return fail(name + " is (nearly) one colour");
  if (p.waterShare < 0.05) return fail(name + " shows (almost) no water-coloured pixels");
  return 0;
}

// XWD (X window dump): a big-endian header of 25 32-bit fields, the window name, the colormap, pixels.
Rgb readXwd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  if (bytes.size() < 100) throw std::runtime_error(path + ": not an XWD file (too short)");
  auto field = [&](int i) {
    const uint8_t* p = &bytes[size_t(i) * 4];
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
  };
  const uint32_t headerSize = field(0), width = field(4), height = field(5), byteOrder = field(7);
  const uint32_t bitsPerPixel = field(11), bytesPerLine = field(12), redMask = field(14), greenMask = field(15),
                 blueMask = field(16), colours = field(19);
  if (bitsPerPixel != 32 && bitsPerPixel != 24) throw std::runtime_error(path + ": unsupported XWD depth");
  const size_t offset = size_t(headerSize) + size_t(colours) * 12;
  if (bytes.size() < offset + size_t(bytesPerLine) * height) throw std::runtime_error(path + ": truncated XWD");
  auto channel = [](uint32_t pixel, uint32_t mask) {
    int shift = 0;
    while (mask != 0 && !(mask & 1)) {
      mask >>= 1;
      ++shift;
    }
    return float((pixel >> shift) & mask) / float(mask);
  };
  Rgb out{width, height, {}};
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const uint8_t* p = &bytes[offset + size_t(y) * bytesPerLine + size_t(x) * (bitsPerPixel / 8)];
      uint32_t pixel = 0;
      for (uint32_t b = 0; b < bitsPerPixel / 8; ++b)
        pixel |= uint32_t(p[b]) << (byteOrder == 0 ? 8 * b : 8 * (bitsPerPixel / 8 - 1 - b));
      out.pixels.insert(out.pixels.end(), {channel(pixel, redMask), channel(pixel, greenMask), channel(pixel, blueMask)});
    }
  return out;
}

Rgb crop(const Rgb& image, uint32_t width, uint32_t height) {
  Rgb out{std::min(width, image.width), std::min(height, image.height), {}};
  for (uint32_t y = 0; y < out.height; ++y)
    for (uint32_t x = 0; x < out.width; ++x) {
      const glm::vec3 c = image.at(x, y);
      out.pixels.insert(out.pixels.end(), {c.r, c.g, c.b});
    }
  return out;
}

glm::vec2 project(glm::vec2 xz, uint32_t width, uint32_t height) {
  const pond::PondFrame defaults;
  const glm::vec4 clip = pond::viewProjection(defaults.cameraPosition, defaults.cameraTarget, {width, height},
                                              defaults.verticalFovDegrees) *
                         glm::vec4(xz.x, pond::kWaterLevel, xz.y, 1.0f);
  const glm::vec2 ndc = glm::vec2(clip) / clip.w;
  return {(ndc.x * 0.5f + 0.5f) * float(width), (ndc.y * 0.5f + 0.5f) * float(height)};
}

// A whole number in 1..100000 (a frame number or a size), or an exception naming the argument.
uint32_t count(const char* text, const char* what) {
  char* end = nullptr;
  const unsigned long value = std::strtoul(text, &end, 10);
  if (end == text || *end != '\0' || text[0] == '-' || value < 1 || value > 100000)
    throw std::runtime_error(std::string(what) + " '" + text + "': not a whole number in 1..100000");
  return uint32_t(value);
}

int usage() {
  std::fprintf(stderr,
               "usage: water-check frames A.png B.png\n"
               "       water-check wake BOAT.png NOBOAT.png FRAME WIDTH HEIGHT\n"
               "       water-check window SHOT.xwd WIDTH HEIGHT [OUT.png]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  const bool isFrames = command == "frames" && argc == 4;
  const bool isWake = command == "wake" && argc == 7;
  const bool isWindow = command == "window" && (argc == 5 || argc == 6);
  if (!isFrames && !isWake && !isWindow) return usage();
  const std::string a = argv[2], b = isWindow ? "" : argv[3], png = argc == 6 && isWindow ? argv[5] : "";
  try {
    if (isFrames) {
      const Rgb first = load(a), second = load(b);
      if (int r = checkPicture(first, a) + checkPicture(second, b); r != 0) return 1;
      if (first.width != second.width || first.height != second.height) return fail("the frames differ in size");
      double waterDiff = 0;
      size_t water = 0;
      for (uint32_t y = 0; y < first.height; ++y)
        for (uint32_t x = 0; x < first.width; ++x) {
          if (!looksLikeWater(first.at(x, y))) continue;
          waterDiff += glm::length(first.at(x, y) - second.at(x, y));
          ++water;
        }
      waterDiff /= std::max<size_t>(water, 1);
      std::printf("mean change of the water between the frames: %.4f\n", waterDiff);
      if (waterDiff < 0.004) return fail("the water did not change between the frames");
      return 0;
    }
    if (isWake) {
      const uint32_t frame = count(argv[4], "FRAME"), width = count(argv[5], "WIDTH"), height = count(argv[6], "HEIGHT");
      const Rgb withBoat = load(a), without = load(b);
      for (const Rgb* image : {&withBoat, &without})
        if (image->width != width || image->height != height)
          return fail("the images are not WIDTH x HEIGHT (" + std::to_string(width) + " x " + std::to_string(height) + ")");
      // Points along the path the boat took during the last 2.5 s, excluding where it is now.
      const float now = float(frame) / 60.0f;
      std::vector<glm::vec2> path;
      for (float t = now - 2.5f; t < now - 0.5f; t += 0.05f) path.push_back(project(pond::boatPose(t).position, width, height));
      const glm::vec2 boat = project(pond::boatPose(now).position, width, height);
      const float near = 0.03f * float(width), far = 0.12f * float(width);
      double nearDiff = 0, farDiff = 0;
      size_t nearCount = 0, farCount = 0;
      for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
          const glm::vec2 p(x + 0.5f, y + 0.5f);
          if (glm::length(p - boat) < 2 * near || !looksLikeWater(without.at(x, y))) continue;
          float distance = 1e9f;
          for (const glm::vec2& q : path) distance = std::min(distance, glm::length(p - q));
          const double d = glm::length(withBoat.at(x, y) - without.at(x, y));
          if (distance < near) {
            nearDiff += d;
            ++nearCount;
          } else if (distance > far) {
            farDiff += d;
            ++farCount;
          }
        }
      nearDiff /= std::max<size_t>(nearCount, 1);
      farDiff /= std::max<size_t>(farCount, 1);
      std::printf("boat minus no boat: %.4f along the recent path (%zu px), %.4f far from it (%zu px)\n", nearDiff,
                  nearCount, farDiff, farCount);
      if (nearCount < 50) return fail("the boat's path is not over visible water");
      if (nearDiff < 0.01) return fail("no wake along the boat's path");
      if (nearDiff < 3 * farDiff) return fail("the difference is not concentrated along the boat's path");
      return 0;
    }
    const Rgb shot = crop(readXwd(a), count(argv[3], "WIDTH"), count(argv[4], "HEIGHT"));
    if (!png.empty()) {
      glint::io::FloatImage image{shot.width, shot.height, 3, shot.pixels};
      if (glint::Status s = glint::io::writeImage(png, image); !s) return fail(s.message());
    }
    return checkPicture(shot, a);
  } catch (const std::exception& error) {
    return fail(error.what());
  }
}
