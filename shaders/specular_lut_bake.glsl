// The body of SpecularLutBaker's compute shaders: one invocation per texel of one layer. Each
// specular_lut_bake_<format>.comp defines GLINT_LUT_FORMAT (a storage image needs its format qualifier)
// and includes this file.
#include "shader_interface.h"
#include "glint/specular_lut.glsl"

layout(local_size_x = kSpecularLutGroupSize, local_size_y = kSpecularLutGroupSize) in;
// kSpecularLutLayoutSeed or kSpecularLutLayoutWarped, fixed when the pipeline is created.
layout(constant_id = 0) const uint kLayout = kSpecularLutLayoutSeed;
layout(binding = 0, GLINT_LUT_FORMAT) uniform writeonly image2DArray table;
layout(push_constant) uniform Block { SpecularLutBakeConstants pushed; };
SpecularLutBakeConstants pc;  // = pushed, read once at the top of main (shader_interface.h says why)

void main() {
  pc = pushed;
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.width || p.y >= pc.height) return;
  // Texel centres on the end points: texel (i, j) stands for (i / (W-1), j / (H-1)).
  vec2 ab = vec2(p) / vec2(pc.width - 1u, pc.height - 1u);
  float value;
  if (kLayout == kSpecularLutLayoutSeed) {
    value = toksvigSpecular(ab.x, sqrt(ab.y), pc.exponent);
  } else {
    vec2 cosineAndLength = toksvigLutWarpedCosineAndLength(ab, pc.exponent);
    value = toksvigSpecularFromCosine(cosineAndLength.x, cosineAndLength.y, pc.exponent);
  }
  imageStore(table, ivec3(p, int(pc.layer)), vec4(value));
}
