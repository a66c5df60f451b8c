// Fuzz target: the command lines of glint's tools, parsed exactly as each tool parses them (its
// parse<Tool>Arguments, examples/glint_<tool>_options.h, from the library glint_tool_options). Whatever the arguments, parsing must not crash or
// throw, and must end in one of three ways: run (nothing printed), --help (the help on stdout, exit 0),
// or bad input (exactly one line on stderr that starts with the tool's name and ": ", or with the tool's
// name, one of its subcommands and ": " as in "glint-bake lut: ...", and a non-zero exit).
// Input: one byte that picks the tool, then its arguments separated by '\0'.
//
// A new tool plugs in with one line in kTools: {"glint-wave", &parse<glint::tools::WaveOptions,
// glint::tools::parseWaveArguments>}, and its options header included below. The first byte picks a tool
// modulo the number of tools, so a new tool goes at the end: the seeds' and regressions' first bytes are
// below the count and keep their tool.
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "glint_bake_options.h"
#include "glint_bench_options.h"
#include "glint_info_options.h"
#include "glint_toksvig_compare_options.h"
#include "glint_water_options.h"
#include "glint_water_viewer_options.h"
#include "glint_wave_options.h"

namespace {

using glint::tools::ParseOutcome;

using ParseFunction = ParseOutcome (*)(const std::vector<std::string>&, std::ostream&, std::ostream&);

template <class Options, ParseOutcome (*parseArguments)(const std::vector<std::string>&, Options&, std::ostream&,
                                                        std::ostream&)>
ParseOutcome parse(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err) {
  Options options;
  return parseArguments(arguments, options, out, err);
}

struct Tool {
  const char* name;
  ParseFunction parse;
  std::vector<std::string> subcommands = {};  // that may follow the name in an error line
};

const Tool kTools[] = {
    {"glint-info", &parse<glint::tools::InfoOptions, glint::tools::parseInfoArguments>},
    {"glint-wave", &parse<glint::tools::WaveOptions, glint::tools::parseWaveArguments>},
    {"glint-water", &parse<glint::tools::WaterOptions, glint::tools::parseWaterArguments>},
    {"glint-bench", &parse<glint::tools::BenchOptions, glint::tools::parseBenchArguments>},
    {"glint-toksvig-compare", &parse<glint::tools::ToksvigCompareOptions, glint::tools::parseToksvigCompareArguments>},
    {"glint-bake", &parse<glint::tools::BakeOptions, glint::tools::parseBakeArguments>, {"mips", "lut"}},
    {"glint-water-viewer", &parse<glint::tools::WaterViewerOptions, glint::tools::parseWaterViewerArguments>},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  glint::fuzz::FuzzInput input(data, size);
  const Tool& tool = input.pick(kTools);
  std::vector<std::string> arguments;
  const std::span<const uint8_t> rest = input.takeRest();
  std::string current;
  for (uint8_t byte : rest) {
    if (byte == 0) {
      arguments.push_back(current);
      current.clear();
    } else {
      current.push_back(char(byte));
    }
  }
  if (!current.empty() || !rest.empty()) arguments.push_back(current);

  std::ostringstream out, err;
  const ParseOutcome outcome = tool.parse(arguments, out, err);
  const std::string error = err.str();
  if (outcome.run) {
    GLINT_FUZZ_CHECK(outcome.exitCode == 0 && error.empty(), "%s: runs, yet printed '%s'", tool.name, error.c_str());
  } else if (outcome.exitCode == 0) {
    GLINT_FUZZ_CHECK(!out.str().empty() && error.empty(), "%s: exit 0 without running, but no help", tool.name);
  } else {
    GLINT_FUZZ_CHECK(out.str().empty(), "%s: bad input also printed to stdout", tool.name);
    GLINT_FUZZ_CHECK(error.size() > 1 && error.back() == '\n' && error.find('\n') == error.size() - 1,
                     "%s: bad input must print exactly one line, printed '%s'", tool.name, error.c_str());
    bool named = error.rfind(std::string(tool.name) + ": ", 0) == 0;
    for (const std::string& subcommand : tool.subcommands)
      named = named || error.rfind(std::string(tool.name) + " " + subcommand + ": ", 0) == 0;
    GLINT_FUZZ_CHECK(named, "%s: the line does not start with the tool (and a subcommand): '%s'", tool.name,
                     error.c_str());
  }
  return 0;
}
