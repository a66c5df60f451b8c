// For the tools' X_options.cpp files only (tool_cli.h): the CLI11 side of the shared parser.
#pragma once

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

// Parses `arguments` (the command line after the program name) with `app`, whose name is the tool's.
// --help prints the help to `out` (a subcommand's, after that subcommand's name); bad input prints one
// line to `err`, "<tool>: <what is wrong> (see --help)". Throws nothing for bad input (only a tool's own
// bug, a CLI::ConstructionError, escapes).
ParseOutcome parseCommandLine(CLI::App& app, const std::vector<std::string>& arguments, std::ostream& out,
                              std::ostream& err);

// --device, as every tool that opens a device takes it (glint::HeadlessDesc::device).
void addDeviceOption(CLI::App& app, std::string& device);

// A check of the parsed values that CLI11 cannot express: one line, "<who>: <problem>", as a parse
// error prints it; `who` is the tool's name (or the tool and its subcommand).
ParseOutcome badArgument(const std::string& who, const std::string& problem, std::ostream& err, int exitCode = 1);

}  // namespace glint::tools
