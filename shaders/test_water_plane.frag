#version 460
// For glint's tests: shows the normal the vertex stage computed.
layout(location = 0) in vec3 normalIn;
layout(location = 0) out vec4 color;
void main() { color = vec4(normalIn * 0.5 + 0.5, 1.0); }
