#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
// The water's normals as a tangent-space normal map (x along the grid's x, y along its rows, z up out
// of the water), one texel per simulation cell: the base level of the chain ToksvigMipGenerator
// averages each frame for the sun's highlight.
layout(location = 0) out vec4 normal;
void main() {
  vec2 uv = gl_FragCoord.xy / vec2(textureSize(surfaceTexture, 0));  // texel centres
  vec3 n = surfaceAt(uv).yzw;
  normal = vec4(n.x, n.z, n.y, 0.0);
}
