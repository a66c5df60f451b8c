// glint/reference.h: every CPU reference of glint's GPU algorithms (plain C++, no Vulkan), for tools that
// bake without a GPU and for tests that hold the GPU to them.
#pragma once

#include <glint/reference/specular_lut.h>
#include <glint/reference/toksvig_mips.h>
#include <glint/reference/wave.h>
