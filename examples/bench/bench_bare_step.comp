#version 460

// glint-bench's yardstick: the bare 5-point Verlet step, one step per dispatch, 16 x 16 workgroups, R32F
// storage images, edges clamped (reflective), no damping, obstacles, sponge or guard. It is what a user
// would write by hand, and WaveSim's full step is compared against it.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0, r32f) uniform readonly image2D heightNow;
layout(binding = 1, r32f) uniform image2D heightPrev;  // read, then overwritten with h_new
layout(push_constant) uniform Block { int width; int height; float courantSquared; } pc;

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.width || p.y >= pc.height) return;
  float hc = imageLoad(heightNow, p).r;
  float hp = imageLoad(heightPrev, p).r;
  float left = imageLoad(heightNow, ivec2(max(p.x - 1, 0), p.y)).r;
  float right = imageLoad(heightNow, ivec2(min(p.x + 1, pc.width - 1), p.y)).r;
  float down = imageLoad(heightNow, ivec2(p.x, max(p.y - 1, 0))).r;
  float up = imageLoad(heightNow, ivec2(p.x, min(p.y + 1, pc.height - 1))).r;
  float laplacian = (((left + right) + down) + up) - 4.0 * hc;
  imageStore(heightPrev, p, vec4(hc + (hc - hp) + pc.courantSquared * laplacian));
}
