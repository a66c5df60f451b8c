#version 460
#extension GL_GOOGLE_include_directive : require
// The disturbance pass without a blend image.
#include "shader_interface.h"
#include "wave_common.glsl"
#include "wave_disturb.glsl"
