#version 460
// For glint's tests: a quad (two triangles, six vertices) over part of the blend image, as an engine
// would draw a splash into it.
layout(push_constant) uniform Block { vec4 rect; vec4 amount; } pc;  // rect: x0, y0, x1, y1 in NDC
void main() {
  const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 0), vec2(1, 1), vec2(0, 1));
  vec2 c = corners[gl_VertexIndex];
  gl_Position = vec4(mix(pc.rect.xy, pc.rect.zw, c), 0.0, 1.0);
}
