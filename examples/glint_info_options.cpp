#include "glint_info_options.h"

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseInfoArguments(const std::vector<std::string>& arguments, InfoOptions& options,
                                std::ostream& out, std::ostream& err) {
  CLI::App app{"Shows the device glint's headless tools use and what glint needs of a device.", "glint-info"};
  addDeviceOption(app, options.device);
  app.add_flag("--validate", options.validation, "enable the Khronos validation layer");
  return parseCommandLine(app, arguments, out, err);
}

}  // namespace glint::tools
