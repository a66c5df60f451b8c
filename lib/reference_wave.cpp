#include <glint/reference/wave.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace glint {

const char* toString(WaveBoundary boundary) {
  switch (boundary) {
    case WaveBoundary::reflective: return "reflective";
    case WaveBoundary::fixed: return "fixed";
    case WaveBoundary::periodic: return "periodic";
    case WaveBoundary::absorbing: return "absorbing";
    case WaveBoundary::sponge: return "sponge";
  }
  return "unknown";
}

}  // namespace glint

namespace glint::reference {

namespace {

bool finite(float value) { return std::isfinite(value); }

bool samePose(const WaveBody& a, const WaveBody& b) {
  return a.x == b.x && a.y == b.y && a.heading == b.heading && a.halfLength == b.halfLength &&
         a.halfWidth == b.halfWidth && a.depth == b.depth;
}

WaveFootprint ellipse(float x, float y, float heading, float radiusX, float radiusY, float scale) {
  WaveFootprint f;
  f.x = x;
  f.y = y;
  f.cosHeading = std::cos(heading);
  f.sinHeading = std::sin(heading);
  f.inverseRadiusX = 1.0f / radiusX;
  f.inverseRadiusY = 1.0f / radiusY;
  f.scale = scale;
  const float cx = radiusX * f.cosHeading, sx = radiusX * f.sinHeading;
  const float cy = radiusY * f.cosHeading, sy = radiusY * f.sinHeading;
  f.extentX = std::sqrt(cx * cx + sy * sy);
  f.extentY = std::sqrt(sx * sx + cy * cy);
  return f;
}

}  // namespace

float murCoefficient(float courantSquared) {
  const double c = std::sqrt(double(courantSquared));
  return float((c - 1.0) / (c + 1.0));
}

float murDiagonalCoefficient(float courantSquared) {
  const double c = std::sqrt(double(courantSquared) / 2.0);
  return float((c - 1.0) / (c + 1.0));
}

CellRect footprintCells(const WaveFootprint& f, uint32_t width, uint32_t height) {
  // Cell centres within the box: x + 0.5 in [f.x - extent, f.x + extent]; one cell of slack each side.
  CellRect r;
  r.x0 = int32_t(std::max(0.0f, std::floor(f.x - f.extentX - 0.5f)));
  r.y0 = int32_t(std::max(0.0f, std::floor(f.y - f.extentY - 0.5f)));
  r.x1 = int32_t(std::min(float(width), std::ceil(f.x + f.extentX + 0.5f)));
  r.y1 = int32_t(std::min(float(height), std::ceil(f.y + f.extentY + 0.5f)));
  return r;
}

FootprintCopies periodicCopies(const WaveFootprint& f, uint32_t width, uint32_t height, const WaveEdges& edges) {
  FootprintCopies copies;
  copies.footprints[copies.count++] = f;
  const bool periodicX = edges.xMin == WaveBoundary::periodic, periodicY = edges.yMin == WaveBoundary::periodic;
  const float shifts[] = {0.0f, -1.0f, 1.0f};
  for (float sy : shifts) {
    if (sy != 0.0f && !periodicY) continue;
    for (float sx : shifts) {
      if ((sx != 0.0f && !periodicX) || (sx == 0.0f && sy == 0.0f)) continue;
      WaveFootprint copy = f;
      copy.x = f.x + sx * float(width);
      copy.y = f.y + sy * float(height);
      if (!footprintCells(copy, width, height).empty()) copies.footprints[copies.count++] = copy;
    }
  }
  return copies;
}

uint32_t maxPeriodicCopies(const WaveEdges& edges) {
  return (edges.xMin == WaveBoundary::periodic ? 3u : 1u) * (edges.yMin == WaveBoundary::periodic ? 3u : 1u);
}

WaveFootprint dropFootprint(const WaveDrop& drop) {
  return ellipse(drop.x, drop.y, 0.0f, drop.radius, drop.radius, drop.amplitude);
}

WaveFootprint bodyFootprint(const WaveBody& body, float sign, uint32_t width, uint32_t height, const WaveEdges& edges) {
  WaveFootprint f = ellipse(body.x, body.y, body.heading, body.halfLength, body.halfWidth, 1.0f);
  // The sum over the grid's cells of the unit profile, as the GPU will evaluate it, copies included.
  double sum = 0;
  const FootprintCopies copies = periodicCopies(f, width, height, edges);
  for (uint32_t i = 0; i < copies.count; ++i) {
    const WaveFootprint& copy = copies.footprints[i];
    const CellRect cells = footprintCells(copy, width, height);
    for (int32_t y = cells.y0; y < cells.y1; ++y)
      for (int32_t x = cells.x0; x < cells.x1; ++x) sum += footprintValue(copy, float(x) + 0.5f, float(y) + 0.5f);
  }
  const double volume = double(body.depth) * std::numbers::pi * double(body.halfLength) * double(body.halfWidth) / 3.0;
  f.scale = sum > 0 ? float(sign * volume / sum) : 0.0f;
  return f;
}

WaveReference::WaveReference(const WaveParameters& parameters) : parameters_(parameters) {
  const size_t cells = size_t(parameters.width) * parameters.height;
  current_.assign(cells, 0.0f);
  previous_.assign(cells, 0.0f);
  next_.assign(cells, 0.0f);
  obstacles_.assign(cells, 0);
  displacement_.assign(cells, 0.0f);
  mur_ = murCoefficient(parameters.courantSquared);
  murDiagonal_ = murDiagonalCoefficient(parameters.courantSquared);
}

void WaveReference::setState(std::span<const float> height, std::span<const float> previousHeight) {
  if (height.size() != current_.size()) return;
  std::copy(height.begin(), height.end(), current_.begin());
  if (previousHeight.size() == previous_.size())
    std::copy(previousHeight.begin(), previousHeight.end(), previous_.begin());
  else
    previous_ = current_;
}

void WaveReference::setObstacles(std::span<const uint8_t> mask) {
  if (mask.size() != obstacles_.size()) return;
  anyObstacle_ = false;
  for (size_t i = 0; i < mask.size(); ++i) {
    obstacles_[i] = mask[i] != 0 ? 1 : 0;
    anyObstacle_ = anyObstacle_ || mask[i] != 0;
  }
}

void WaveReference::clearObstacles() {
  std::fill(obstacles_.begin(), obstacles_.end(), 0);
  anyObstacle_ = false;
}

void WaveReference::addDrop(const WaveDrop& drop) { drops_.push_back(drop); }

void WaveReference::setBody(uint32_t index, const WaveBody& body) {
  if (index >= bodies_.size()) bodies_.resize(index + 1);
  bodies_[index].pending = body;
}

void WaveReference::removeBody(uint32_t index) {
  if (index >= bodies_.size()) return;
  Body& body = bodies_[index];
  if (body.applied) body.lifted = body.applied;
  body.applied.reset();
  body.pending.reset();
}

void WaveReference::addDisplacement(std::span<const float> delta) {
  if (delta.size() != displacement_.size()) return;
  for (size_t i = 0; i < delta.size(); ++i) displacement_[i] += delta[i];
  displacementPending_ = true;
}

std::vector<WaveFootprint> WaveReference::pendingFootprints() const {
  std::vector<WaveFootprint> footprints;
  const uint32_t w = parameters_.width, h = parameters_.height;
  const WaveEdges& edges = parameters_.edges;
  auto add = [&](const WaveFootprint& f) {
    const FootprintCopies copies = periodicCopies(f, w, h, edges);
    footprints.insert(footprints.end(), copies.footprints.begin(), copies.footprints.begin() + copies.count);
  };
  for (const WaveDrop& drop : drops_) add(dropFootprint(drop));
  for (const Body& body : bodies_) {
    if (body.lifted) add(bodyFootprint(*body.lifted, +1.0f, w, h, edges));
    if (!body.pending) continue;
    if (!body.applied) {
      add(bodyFootprint(*body.pending, -1.0f, w, h, edges));
    } else if (!samePose(*body.applied, *body.pending)) {
      add(bodyFootprint(*body.applied, +1.0f, w, h, edges));
      add(bodyFootprint(*body.pending, -1.0f, w, h, edges));
    }
  }
  return footprints;
}

void WaveReference::applyDisturbances() {
  const std::vector<WaveFootprint> footprints = pendingFootprints();
  const uint32_t w = parameters_.width, h = parameters_.height;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = index(x, y);
      if (anyObstacle_ && obstacles_[i] != 0) {
        current_[i] = 0.0f;
        previous_[i] = 0.0f;
        continue;
      }
      float delta = 0.0f;
      for (const WaveFootprint& f : footprints) delta += footprintValue(f, float(x) + 0.5f, float(y) + 0.5f);
      if (displacementPending_) delta += displacement_[i];
      if (delta != 0.0f) {
        current_[i] += delta;
        previous_[i] += delta;
      }
    }
  }
  drops_.clear();
  for (Body& body : bodies_) {
    body.lifted.reset();
    if (body.pending) body.applied = body.pending;
    body.pending.reset();
  }
  std::fill(displacement_.begin(), displacement_.end(), 0.0f);
  displacementPending_ = false;
}

float WaveReference::neighbour(int32_t x, int32_t y) const {
  const int32_t w = int32_t(parameters_.width), h = int32_t(parameters_.height);
  const WaveEdges& e = parameters_.edges;
  if (x < 0) {
    if (e.xMin == WaveBoundary::fixed) return 0.0f;
    x = e.xMin == WaveBoundary::periodic ? w - 1 : 0;
  } else if (x >= w) {
    if (e.xMax == WaveBoundary::fixed) return 0.0f;
    x = e.xMax == WaveBoundary::periodic ? 0 : w - 1;
  }
  if (y < 0) {
    if (e.yMin == WaveBoundary::fixed) return 0.0f;
    y = e.yMin == WaveBoundary::periodic ? h - 1 : 0;
  } else if (y >= h) {
    if (e.yMax == WaveBoundary::fixed) return 0.0f;
    y = e.yMax == WaveBoundary::periodic ? 0 : h - 1;
  }
  return current_[index(uint32_t(x), uint32_t(y))];
}

float WaveReference::spongeFactor(int32_t x, int32_t y) const {
  const int32_t band = int32_t(parameters_.spongeWidth);
  const float inverseBand = 1.0f / float(band);
  const float strength = parameters_.spongeStrength;
  const WaveEdges& e = parameters_.edges;
  float sigma = 1.0f;
  auto apply = [&](WaveBoundary mode, int32_t distance) {
    if (mode != WaveBoundary::sponge || distance >= band) return;
    const float t = float(band - distance) * inverseBand;
    sigma = std::min(sigma, 1.0f - strength * (t * t));
  };
  apply(e.xMin, x);
  apply(e.xMax, int32_t(parameters_.width) - 1 - x);
  apply(e.yMin, y);
  apply(e.yMax, int32_t(parameters_.height) - 1 - y);
  return sigma;
}

float WaveReference::updateCell(int32_t x, int32_t y) {
  const size_t i = index(uint32_t(x), uint32_t(y));
  const float hc = current_[i];
  if (!finite(hc)) ++nonFiniteCells_;
  if (anyObstacle_ && obstacles_[i] != 0) return 0.0f;
  const float hp = previous_[i];
  const float sum = ((neighbour(x - 1, y) + neighbour(x + 1, y)) + neighbour(x, y - 1)) + neighbour(x, y + 1);
  const float laplacian = sum - 4.0f * hc;
  float v = (hc - hp) + parameters_.courantSquared * laplacian;
  v *= parameters_.dampingPerStep;
  v *= spongeFactor(x, y);
  const float hn = hc + v;
  return finite(hn) ? hn : 0.0f;
}

void WaveReference::writeMurCell(int32_t edgeX, int32_t edgeY, int32_t inX, int32_t inY, float inNew,
                                 float coefficient) {
  const size_t e = index(uint32_t(edgeX), uint32_t(edgeY));
  const float hEdge = current_[e];
  if (!finite(hEdge)) ++nonFiniteCells_;
  float value = 0.0f;
  if (!(anyObstacle_ && obstacles_[e] != 0)) {
    const float hIn = current_[index(uint32_t(inX), uint32_t(inY))];
    value = hIn + coefficient * (inNew - hEdge);
    if (!finite(value)) value = 0.0f;
  }
  next_[e] = value;
}

void WaveReference::step(uint32_t count) {
  const int32_t w = int32_t(parameters_.width), h = int32_t(parameters_.height);
  const WaveEdges& e = parameters_.edges;
  const bool absXMin = e.xMin == WaveBoundary::absorbing, absXMax = e.xMax == WaveBoundary::absorbing;
  const bool absYMin = e.yMin == WaveBoundary::absorbing, absYMax = e.yMax == WaveBoundary::absorbing;
  for (uint32_t n = 0; n < count; ++n) {
    for (int32_t y = 0; y < h; ++y) {
      for (int32_t x = 0; x < w; ++x) {
        const bool murCell = (absXMin && x == 0) || (absXMax && x == w - 1) || (absYMin && y == 0) ||
                             (absYMax && y == h - 1);
        if (murCell) continue;  // written by its inward neighbour below
        const float hn = updateCell(x, y);
        next_[index(uint32_t(x), uint32_t(y))] = hn;
        if (absXMin && x == 1) writeMurCell(0, y, x, y, hn, mur_);
        if (absXMax && x == w - 2) writeMurCell(w - 1, y, x, y, hn, mur_);
        if (absYMin && y == 1) writeMurCell(x, 0, x, y, hn, mur_);
        if (absYMax && y == h - 2) writeMurCell(x, h - 1, x, y, hn, mur_);
        if (absXMin && absYMin && x == 1 && y == 1) writeMurCell(0, 0, x, y, hn, murDiagonal_);
        if (absXMax && absYMin && x == w - 2 && y == 1) writeMurCell(w - 1, 0, x, y, hn, murDiagonal_);
        if (absXMin && absYMax && x == 1 && y == h - 2) writeMurCell(0, h - 1, x, y, hn, murDiagonal_);
        if (absXMax && absYMax && x == w - 2 && y == h - 2) writeMurCell(w - 1, h - 1, x, y, hn, murDiagonal_);
      }
    }
    // h_new takes h_prev's place, as on the GPU.
    std::swap(previous_, current_);
    std::swap(current_, next_);
    ++steps_;
  }
}

PublishedTexel WaveReference::published(uint32_t x, uint32_t y) const {
  auto clean = [](float v) { return finite(v) ? v : 0.0f; };
  const int32_t ix = int32_t(x), iy = int32_t(y);
  PublishedTexel t;
  const float hc = clean(current_[index(x, y)]);
  t.height = hc;
  t.slopeX = (clean(neighbour(ix + 1, iy)) - clean(neighbour(ix - 1, iy))) * 0.5f;
  t.slopeY = (clean(neighbour(ix, iy + 1)) - clean(neighbour(ix, iy - 1))) * 0.5f;
  t.velocity = hc - clean(previous_[index(x, y)]);
  return t;
}

}  // namespace glint::reference
