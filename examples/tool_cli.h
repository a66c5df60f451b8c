// Command-line parsing shared by glint's tools, so that the conventions live in one place (--help
// answers, bad input is one line on stderr and a non-zero exit) and so that a fuzz target can parse a
// tool's arguments exactly as the tool does (tests/fuzz/fuzz_tool_arguments.cpp).
//
// A tool's options live beside it in two files (glint_info_options.h/.cpp are the pattern):
//   X_options.h:   struct XOptions {...};
//                  ParseOutcome parseXArguments(const std::vector<std::string>& arguments, XOptions& options,
//                                               std::ostream& out, std::ostream& err);
//   X_options.cpp: builds its CLI::App (tool_cli_app.h), calls parseCommandLine, checks what CLI11 cannot.
// main() only runs what the options say. The X_options.cpp files make one library, glint_tool_options,
// compiled as one translation unit: CLI11 is header-only, and compiling it once instead of once per tool
// is most of what the tools cost to build. So this header, and what a tool's main() includes, stays free
// of CLI11.
#pragma once

#include <string>

namespace glint::tools {

// `text` on one line, whatever it quotes: control characters (a newline in an argument, say) as \n,
// \r, \t or \xNN, so that an error stays one line and cannot move a terminal's cursor.
std::string oneLine(const std::string& text);

struct ParseOutcome {
  bool run = false;  // the arguments are good: run the tool
  int exitCode = 0;  // when !run, exit with this: 0 after --help, non-zero after bad input
};

}  // namespace glint::tools
