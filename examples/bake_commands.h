// glint-bake's subcommands, one file each (bake_<name>.cpp); glint_bake.cpp parses the command line
// (glint_bake_options.h), runs the one given, and reports a failure as one line on stderr,
// "glint-bake <name>: <what went wrong>", and the failure's exit code.
#pragma once

#include <string>

#include "glint_bake_options.h"

namespace glint::bake {

// What a subcommand throws when it cannot go on (besides what OpenImageIO and the standard library
// throw, which glint_bake.cpp reports with exit code 1).
struct Failure {
  std::string message;
  int exitCode = 1;
};

// glint-bake mips: a normal map's Toksvig mip chain (and derived maps) into EXR files.
void runMips(const tools::BakeMipsOptions& options);

// glint-bake lut: the Toksvig specular lookup table (SpecularLutBaker), one subimage per exponent.
void runLut(const tools::BakeLutOptions& options);

}  // namespace glint::bake
