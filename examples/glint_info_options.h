// glint-info's command line, apart from its main() so that the argument fuzzer parses it exactly as
// the tool does.
#pragma once

#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

struct InfoOptions {
  std::string device;  // index or part of a name; empty: GLINT_DEVICE, else lavapipe
  bool validation = false;
};

inline ParseOutcome parseInfoArguments(const std::vector<std::string>& arguments, InfoOptions& options,
                                       std::ostream& out, std::ostream& err) {
  CLI::App app{"Shows the device glint's headless tools use and what glint needs of a device.", "glint-info"};
  app.add_option("--device", options.device, "device index or part of its name (default: GLINT_DEVICE, else lavapipe)");
  app.add_flag("--validate", options.validation, "enable the Khronos validation layer");
  return parseCommandLine(app, arguments, out, err);
}

}  // namespace glint::tools
