// The demo's uniform block, shared by its C++ and GLSL. Only mat4 and vec4 members, so std140 and the
// C++ layout agree.
#ifndef POND_INTERFACE_H
#define POND_INTERFACE_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace pond::gpu {
using mat4 = glm::mat4;
using vec4 = glm::vec4;
#endif

struct PondUniforms {
  mat4 viewProjection;
  mat4 boatModel;       // boat frame -> world
  vec4 cameraPosition;  // xyz; w = time in seconds
  vec4 sunDirection;    // xyz toward the sun (unit); w = sun intensity
  vec4 water;           // x = half extent of the square, y = water level, z = specular exponent, w = exposure
  vec4 caustics;        // x = caustic strength, y = refraction index of water, z = terrain half extent,
                        // w = 1: the highlight uses the Toksvig-filtered normal mips, 0: the base normal
};

#ifdef __cplusplus
}  // namespace pond::gpu
#endif
#endif
