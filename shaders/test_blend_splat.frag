#version 460
// For glint's tests: the height added by a splash (blended additively by the pipeline).
layout(push_constant) uniform Block { vec4 rect; vec4 amount; } pc;
layout(location = 0) out vec4 color;
void main() { color = pc.amount; }
