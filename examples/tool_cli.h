// Command-line parsing shared by glint's tools, so that the conventions live in one place (--help
// answers, bad input is one line on stderr and a non-zero exit) and so that a fuzz target can parse a
// tool's arguments exactly as the tool does (tests/fuzz/fuzz_tool_arguments.cpp).
//
// A tool puts its options in a header beside it (glint_info_options.h is the pattern):
//   struct XOptions {...};
//   ParseOutcome parseXArguments(const std::vector<std::string>& arguments, XOptions& options,
//                                std::ostream& out, std::ostream& err);
// builds its CLI::App there, calls parseCommandLine, and main() only runs what the options say.
#pragma once

#include <CLI/CLI.hpp>

#include <iostream>
#include <ostream>
#include <string>
#include <vector>

namespace glint::tools {

// `text` on one line, whatever it quotes: control characters (a newline in an argument, say) as \n,
// \r, \t or \xNN, so that an error stays one line and cannot move a terminal's cursor.
inline std::string oneLine(const std::string& text) {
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

struct ParseOutcome {
  bool run = false;  // the arguments are good: run the tool
  int exitCode = 0;  // when !run, exit with this: 0 after --help, non-zero after bad input
};

// Parses `arguments` (the command line after the program name) with `app`, whose name is the tool's.
// --help prints the help to `out`; bad input prints one line to `err`, "<tool>: <what is wrong> (see
// --help)". Throws nothing for bad input (only a tool's own bug, a CLI::ConstructionError, escapes).
inline ParseOutcome parseCommandLine(CLI::App& app, const std::vector<std::string>& arguments, std::ostream& out,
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

// A check of the parsed values that CLI11 cannot express: the same one line as a parse error.
inline ParseOutcome badArgument(const CLI::App& app, const std::string& problem, std::ostream& err, int exitCode = 1) {
  err << app.get_name() << ": " << oneLine(problem) << "\n";
  return {false, exitCode};
}

}  // namespace glint::tools
