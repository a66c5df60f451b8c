// What glint's tools share for the figures they print and the text files they write (tool_output.cpp,
// in glint_tool_options with the parsers; free of CLI11 like tool_cli.h).
#pragma once

#include <string>
#include <vector>

namespace glint::tools {

// The median: the middle value, or the mean of the two middle ones; 0 for no values.
double median(std::vector<double> values);

// `text` as a JSON string, quotes included: " and \ escaped, control characters left out.
std::string jsonString(const std::string& text);

// Writes `text` to `path` whole or not at all, as glint::io writes images: into a file beside it, renamed
// into place once complete. A path that exists and is not a regular file (a pipe, /dev/stdout, a
// symbolic link) is written through instead. Returns "" or what went wrong, naming the path.
std::string writeTextFile(const std::string& path, const std::string& text);

// printf into the end of `text`.
[[gnu::format(printf, 2, 3)]] void appendf(std::string& text, const char* format, ...);

}  // namespace glint::tools
