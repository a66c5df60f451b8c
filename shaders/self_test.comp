#version 460
#extension GL_GOOGLE_include_directive : require
#include "shader_interface.h"

// Writes value(x, y) = scale * (x + 1000 y) + offset into an R32F storage image: a pattern the host
// can check exactly, proving that an embedded shader built, dispatched and wrote where it should.
layout(local_size_x = kSelfTestGroupSize, local_size_y = kSelfTestGroupSize) in;
layout(binding = 0, r32f) uniform writeonly image2D target;
layout(push_constant) uniform Block { SelfTestConstants pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= int(pc.width) || p.y >= int(pc.height)) return;
  imageStore(target, p, vec4(pc.scale * float(p.x + 1000 * p.y) + pc.offset));
}
