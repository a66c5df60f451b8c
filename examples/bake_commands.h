// glint-bake's subcommands, one file each (bake_<name>.cpp); glint_bake.cpp parses the command line
// (glint_bake_options.h) and runs the one given. Each returns the tool's exit code: 0, or non-zero after
// printing one line to stderr, "glint-bake <name>: <what went wrong>".
#pragma once

#include "glint_bake_options.h"

namespace glint::bake {

// glint-bake mips: a normal map's Toksvig mip chain (and derived maps) into EXR files.
int runMips(const tools::BakeMipsOptions& options);

// glint-bake lut: the Toksvig specular lookup table (SpecularLutBaker), one subimage per exponent.
int runLut(const tools::BakeLutOptions& options);

}  // namespace glint::bake
