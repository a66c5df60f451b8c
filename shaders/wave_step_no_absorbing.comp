#version 460
#extension GL_GOOGLE_include_directive : require
#define GLINT_WAVE_NO_ABSORBING
#include "wave_step.glsl"
