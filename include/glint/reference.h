// glint/reference.h: every CPU reference glint has (plain C++, no Vulkan), for tools that bake without a
// GPU and for tests that hold the GPU to them.
#pragma once

#include <glint/reference/toksvig_mips.h>
