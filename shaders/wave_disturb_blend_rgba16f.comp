#version 460
#extension GL_GOOGLE_include_directive : require
// The disturbance pass with an engine-drawn blend image in RGBA16F.
#define GLINT_WAVE_BLEND_FORMAT rgba16f
#include "shader_interface.h"
#include "wave_common.glsl"
#include "wave_disturb.glsl"
