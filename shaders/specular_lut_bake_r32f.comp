#version 460
#extension GL_GOOGLE_include_directive : require
// SpecularLutBaker's bake into an R32F table (the body: specular_lut_bake.glsl).
#define GLINT_LUT_FORMAT r32f
#include "specular_lut_bake.glsl"
