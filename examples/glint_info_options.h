// glint-info's command line, apart from its main() so that the argument fuzzer parses it exactly as the
// tool does. The parser is glint_info_options.cpp (tool_cli.h).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

struct InfoOptions {
  std::string device;  // index or part of a name; empty: GLINT_DEVICE, else lavapipe
  bool validation = false;
};

ParseOutcome parseInfoArguments(const std::vector<std::string>& arguments, InfoOptions& options,
                                std::ostream& out, std::ostream& err);

}  // namespace glint::tools
