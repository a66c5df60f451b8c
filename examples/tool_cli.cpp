#include "tool_cli_app.h"

#include <utility>

namespace glint::tools {

std::string oneLine(const std::string& text) {
  std::string line;
  for (unsigned char c : text) {
    if (c == '\n') {
      line += "\\n";
    } else if (c == '\r') {
      line += "\\r";
    } else if (c == '\t') {
      line += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      const char* digits = "0123456789abcdef";
      line += "\\x";
      line += digits[c >> 4];
      line += digits[c & 15];
    } else {
      line += char(c);
    }
  }
  return line;
}

ParseOutcome parseCommandLine(CLI::App& app, const std::vector<std::string>& arguments, std::ostream& out,
                              std::ostream& err) {
  std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());  // CLI11 takes the last one first
  try {
    app.parse(std::move(reversed));
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) {  // --help
      app.exit(error, out, err);
      return {false, 0};
    }
    err << app.get_name() << ": " << oneLine(error.what()) << " (see --help)\n";
    return {false, error.get_exit_code()};
  }
  return {true, 0};
}

void addDeviceOption(CLI::App& app, std::string& device) {
  app.add_option("--device", device, "device index or part of its name (default: GLINT_DEVICE, else lavapipe)");
}

ParseOutcome badArgument(const std::string& who, const std::string& problem, std::ostream& err, int exitCode) {
  err << who << ": " << oneLine(problem) << "\n";
  return {false, exitCode};
}

}  // namespace glint::tools
