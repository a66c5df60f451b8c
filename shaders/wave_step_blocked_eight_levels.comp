#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#define GLINT_WAVE_BLOCK_LEVELS 8
#include "wave_step_blocked.glsl"
