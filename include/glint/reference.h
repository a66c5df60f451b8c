// glint/reference.h: every CPU reference glint holds its GPU algorithms to (plain C++, no Vulkan).
#pragma once

#include <glint/reference/wave.h>
