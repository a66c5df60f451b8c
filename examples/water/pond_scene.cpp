#include "pond_scene.h"

#include <algorithm>
#include <cmath>

namespace pond {

namespace {

float smoothstep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

struct Rock {
  glm::vec2 centre;
  float radius;
  float height;  // peak above the water
};

constexpr Rock kRocks[] = {
    {{-0.50f, -0.32f}, 0.12f, 0.06f},
    {{-0.33f, -0.47f}, 0.07f, 0.035f},
    {{0.32f, -0.58f}, 0.10f, 0.045f},
    {{-0.02f, 0.66f}, 0.08f, 0.04f},
};

}  // namespace

TerrainPoint terrainAt(glm::vec2 p) {
  // A bowl: deepest in the middle, rising to banks above the water near the edges of the square, and
  // level land beyond them.
  const float edge = std::min(kHalfExtent - std::abs(p.x), kHalfExtent - std::abs(p.y));
  const float bowl = -0.42f + 0.08f * glm::dot(p, p);
  float height = glm::mix(0.10f, bowl, smoothstep(-0.05f, 0.42f, edge));
  height += 0.02f * smoothstep(0.0f, -0.4f, edge) * std::sin(p.x * 5.0f + 2.0f * std::cos(p.y * 4.0f));
  // A sand beach on the +x side: a long gentle slope out of the water.
  const float beach = smoothstep(0.35f, 0.95f, p.x) * (1.0f - smoothstep(0.55f, 0.95f, std::abs(p.y)));
  height = glm::mix(height, -0.30f + 0.42f * smoothstep(0.35f, 1.0f, p.x), beach);
  // Ripples in the sand, so that refraction has something to bend.
  height += 0.012f * std::sin(p.x * 23.0f + 1.3f * std::sin(p.y * 9.0f)) * smoothstep(0.0f, 0.3f, edge);
  // Rounded boulders: a dome over a skirt that meets the floor smoothly.
  float rockAmount = 0.0f;
  for (const Rock& rock : kRocks) {
    const float d = glm::length(p - rock.centre) / rock.radius;
    const float base = glm::length(p - rock.centre) / (3.5f * rock.radius);
    height = std::max(height, height + (rock.height - 0.01f - height) * std::exp(-base * base * 3.0f));
    if (d < 1.0f) height = std::max(height, rock.height * std::sqrt(1.0f - d * d));
    rockAmount = std::max(rockAmount, 1.0f - smoothstep(1.2f, 2.6f, d));
  }
  return {height, rockAmount};
}

std::vector<float> sampleTerrain(uint32_t size) {
  std::vector<float> texels;
  texels.reserve(size_t(size) * size * 2);
  for (uint32_t j = 0; j < size; ++j)
    for (uint32_t i = 0; i < size; ++i) {
      const glm::vec2 uv((float(i) + 0.5f) / float(size), (float(j) + 0.5f) / float(size));
      const TerrainPoint point = terrainAt((uv * 2.0f - 1.0f) * kTerrainHalfExtent);
      texels.insert(texels.end(), {point.height, point.rock});
    }
  return texels;
}

std::vector<uint8_t> obstacleMask(uint32_t width, uint32_t height) {
  std::vector<uint8_t> mask(size_t(width) * height);
  for (uint32_t j = 0; j < height; ++j)
    for (uint32_t i = 0; i < width; ++i) {
      const glm::vec2 uv((float(i) + 0.5f) / float(width), (float(j) + 0.5f) / float(height));
      mask[size_t(j) * width + i] = terrainHeight((uv * 2.0f - 1.0f) * kHalfExtent) > kWaterLevel - 0.005f ? 1 : 0;
    }
  return mask;
}

BoatPose boatPose(float seconds) {
  // An ellipse through the open water, once every 8 seconds: about 0.29 units per second, faster than
  // the ripples run (PondSimulationDesc::waveSpeed), so the boat leaves a V-shaped wake behind it.
  const float speed = 2.0f * 3.14159265f / 8.0f;
  const float a = seconds * speed;
  const glm::vec2 radii(0.42f, 0.30f);
  const glm::vec2 centre(-0.08f, 0.05f);
  const glm::vec2 local(radii.x * std::cos(a), radii.y * std::sin(a));
  const glm::vec2 velocity(-radii.x * std::sin(a), radii.y * std::cos(a));
  return {centre + local, glm::normalize(velocity)};
}

std::vector<float> boatHullVertices() {
  // Deck outline (x forward, z to port), then a keel line below it; the hull is the band between them.
  const float L = kBoatLength * 0.5f, B = kBoatBeam * 0.5f;
  const glm::vec3 deck[] = {{L, 0.025f, 0}, {0.45f * L, 0.025f, B}, {-L, 0.025f, 0.8f * B}, {-L, 0.025f, -0.8f * B},
                            {0.45f * L, 0.025f, -B}};
  const glm::vec3 keel[] = {{0.8f * L, -0.03f, 0}, {0.4f * L, -0.035f, 0.3f * B}, {-0.9f * L, -0.03f, 0.3f * B},
                            {-0.9f * L, -0.03f, -0.3f * B}, {0.4f * L, -0.035f, -0.3f * B}};
  std::vector<float> out;
  auto triangle = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (const glm::vec3& p : {a, b, c}) out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
  };
  // Deck (faces up) as a fan from the bow.
  for (int i = 1; i + 1 < 5; ++i) triangle(deck[0], deck[i + 1], deck[i]);
  // Sides: quads between deck edge i..i+1 and keel edge i..i+1.
  for (int i = 0; i < 5; ++i) {
    const int k = (i + 1) % 5;
    triangle(deck[i], deck[k], keel[k]);
    triangle(deck[i], keel[k], keel[i]);
  }
  // A little cabin so the boat reads as a boat from afar.
  const float h0 = 0.025f, h1 = 0.05f, x0 = -0.45f * L, x1 = 0.1f * L, z = 0.45f * B;
  const glm::vec3 c[8] = {{x0, h0, -z}, {x1, h0, -z}, {x1, h0, z}, {x0, h0, z},
                          {x0, h1, -z}, {x1, h1, -z}, {x1, h1, z}, {x0, h1, z}};
  const int faces[5][4] = {{4, 7, 6, 5}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& f : faces) {
    triangle(c[f[0]], c[f[1]], c[f[2]]);
    triangle(c[f[0]], c[f[2]], c[f[3]]);
  }
  return out;
}

float hash(uint32_t seed) {
  seed ^= seed >> 16;
  seed *= 0x7feb352du;
  seed ^= seed >> 15;
  seed *= 0x846ca68bu;
  seed ^= seed >> 16;
  return float(seed >> 8) * (1.0f / 16777216.0f);
}

}  // namespace pond
