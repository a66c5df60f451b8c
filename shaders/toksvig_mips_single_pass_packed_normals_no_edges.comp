#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_memory_scope_semantics : require
#extension GL_EXT_control_flow_attributes : require
#define GLINT_TOKSVIG_PACKED_SOURCE
#define GLINT_TOKSVIG_NORMALS_ONLY
#define GLINT_TOKSVIG_NO_TILE_EDGES
#include "toksvig_mips_single_pass.glsl"
