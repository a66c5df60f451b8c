// glint/water_surface.glsl: displace a water plane by WaveSim's published surface in an engine's own
// vertex shader (GLSL 4.50+; include it with GL_GOOGLE_include_directive or paste it).
//
// The published texture (WaveSim::surface(), RGBA16F, bilinear sampler) holds per grid cell (x, y):
//   r = height h, in the simulation's height unit
//   g = dh/dx, b = dh/dy: central-difference slopes in height units per CELL (so they hold for any
//       world scale; this function turns them into a normal for yours)
//   a = h - h_prev: the height change of the last step (a hint for foam and spray)
//
// Conventions:
// - The plane lies in its local XZ plane with +Y up. Grid x runs along +X, grid y (the image's rows)
//   along +Z. uv (0, 0) is the grid's outer corner at the local origin and uv (1, 1) the opposite
//   corner at (worldSize.x, 0, worldSize.y); a vertex at uv = ((i + 0.5) / width, (j + 0.5) / height)
//   sits over the centre of cell (i, j) and reads that texel exactly (the seed's 128 x 128 vertex
//   grid for a 128 x 128 simulation). Other uvs are filtered bilinearly, slopes included.
// - heightScale converts height units to local units (1 when both are metres).
// - The normal is the surface's up-facing unit normal (-dY/dX, 1, -dY/dZ), normalized, in local space.
#ifndef GLINT_WATER_SURFACE_GLSL
#define GLINT_WATER_SURFACE_GLSL

struct GlintWaterVertex {
  vec3 position;   // local space, displaced
  vec3 normal;     // local space, unit length
  float velocity;  // h - h_prev, in height units per step
};

GlintWaterVertex glintWaterSurface(sampler2D surface, vec2 uv, vec2 worldSize, float heightScale) {
  vec4 texel = textureLod(surface, uv, 0.0);
  vec2 cellSize = worldSize / vec2(textureSize(surface, 0));
  vec2 slope = heightScale * texel.gb / cellSize;
  GlintWaterVertex v;
  v.position = vec3(uv.x * worldSize.x, heightScale * texel.r, uv.y * worldSize.y);
  v.normal = normalize(vec3(-slope.x, 1.0, -slope.y));
  v.velocity = texel.a;
  return v;
}

#endif
