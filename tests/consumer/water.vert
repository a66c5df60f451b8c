#version 460
#extension GL_GOOGLE_include_directive : require
// The README's vertex shader: the engine's own shader, displaced by glint's published water surface
// through ${glint_GLSL_INCLUDE_DIR}.
#include "glint/water_surface.glsl"
layout(set = 0, binding = 0) uniform sampler2D waterSurface;
layout(push_constant) uniform Transform { mat4 viewProjModel; } transform;
layout(location = 0) in vec2 uv;  // (i + 0.5) / N
layout(location = 0) out vec3 normal;
void main() {
  GlintWaterVertex w = glintWaterSurface(waterSurface, uv, vec2(20.0), 1.0);
  gl_Position = transform.viewProjModel * vec4(w.position, 1.0);
  normal = w.normal;
}
