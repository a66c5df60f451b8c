// Private to glint's wave passes: the disturbance pass, included by wave_disturb*.comp. Defining
// GLINT_WAVE_BLEND_FORMAT (r16f or rgba16f) adds the blend image at binding 5.
//
// Over a rectangle of the grid: adds every queued footprint (drops, moved bodies) and the blend
// image's red channel to h and h_prev alike (a displacement that leaves the velocity as it was),
// clears the blend image, and holds obstacle cells at 0. Each invocation reads and writes only its own
// texel of each image. Mirrors glint::reference::WaveReference::applyDisturbances.
// With pc.bakeFactors (the whole grid, after a new mask and at the first record) it also writes the
// cell factor image the steps read: the sponge factor sigma of WaveReference::spongeFactor, computed
// by the same operations, or kWaveObstacleFactor in an obstacle cell.

layout(binding = 0, r32f) uniform image2D heightA;
layout(binding = 1, r32f) uniform image2D heightB;
layout(binding = 2, r8ui) uniform readonly uimage2D obstacles;
layout(binding = 3, std430) readonly buffer Footprints { WaveFootprintData footprints[]; };
layout(binding = 4, r32f) uniform writeonly image2D cellFactors;
layout(constant_id = kWaveSpecSpongeWidth) const int kSpongeWidth = 1;
#ifdef GLINT_WAVE_BLEND_FORMAT
layout(binding = 5, GLINT_WAVE_BLEND_FORMAT) uniform image2D blend;
#endif
layout(push_constant) uniform Block { WaveDisturbConstants pushed; };
WaveDisturbConstants pc;  // = pushed, read once at the top of main (shader_interface.h says why)

void spongeBand(uint mode, int distance, inout float sigma) {
  if (mode != kWaveBoundarySponge || distance >= kSpongeWidth) return;
  float t = float(kSpongeWidth - distance) * pc.spongeInverseWidth;
  sigma = min(sigma, 1.0 - pc.spongeStrength * (t * t));
}

float spongeFactor(ivec2 p) {
  float sigma = 1.0;
  spongeBand(kEdgeXMin, p.x, sigma);
  spongeBand(kEdgeXMax, kWidth - 1 - p.x, sigma);
  spongeBand(kEdgeYMin, p.y, sigma);
  spongeBand(kEdgeYMax, kHeight - 1 - p.y, sigma);
  return sigma;
}

void main() {
  pc = pushed;
  ivec2 local = ivec2(gl_GlobalInvocationID.xy);
  if (local.x >= int(pc.sizeX) || local.y >= int(pc.sizeY)) return;
  ivec2 p = ivec2(pc.originX, pc.originY) + local;
  if (!insideGrid(p)) return;
  float blended = 0.0;
#ifdef GLINT_WAVE_BLEND_FORMAT
  if (pc.blend != 0u) {
    blended = imageLoad(blend, p).r;
    imageStore(blend, p, vec4(0.0));
  }
#endif
  bool obstacle = pc.obstacles != 0u && imageLoad(obstacles, p).r != 0u;
  if (pc.bakeFactors != 0u) imageStore(cellFactors, p, vec4(obstacle ? kWaveObstacleFactor : spongeFactor(p)));
  if (obstacle) {
    imageStore(heightA, p, vec4(0.0));
    imageStore(heightB, p, vec4(0.0));
    return;
  }
  vec2 centre = vec2(p) + 0.5;
  float delta = 0.0;
  for (uint i = 0u; i < pc.footprintCount; ++i) delta += footprintValue(footprints[pc.firstFootprint + i], centre);
  delta += blended;
  if (delta != 0.0) {
    imageStore(heightA, p, vec4(imageLoad(heightA, p).r + delta));
    imageStore(heightB, p, vec4(imageLoad(heightB, p).r + delta));
  }
}
