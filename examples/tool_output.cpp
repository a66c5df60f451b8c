#include "tool_output.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace glint::tools {

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20) continue;
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string writeTextFile(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  std::error_code ec;
  // Something other than a regular file (a terminal, a pipe, /dev/stdout, a symbolic link) is written
  // through, not replaced.
  if (std::filesystem::exists(std::filesystem::symlink_status(target, ec)) &&
      !std::filesystem::is_regular_file(std::filesystem::symlink_status(target, ec))) {
    std::ofstream out(target, std::ios::binary);
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    return out ? "" : "cannot write '" + path + "'";
  }
  // A temporary name of this process's own, so that two runs writing one path do not share it.
  std::filesystem::path temporary = target;
  temporary.replace_filename(target.filename().string() + "." + std::to_string(getpid()) + ".glint-partial");
  std::string problem;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot write '" + path + "': cannot create " + temporary.string();
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) problem = "cannot write '" + path + "': writing " + temporary.string() + " failed";
  }
  if (problem.empty()) {
    std::filesystem::rename(temporary, target, ec);
    if (ec) problem = "cannot write '" + path + "': cannot rename the finished file into place: " + ec.message();
  }
  if (!problem.empty()) std::filesystem::remove(temporary, ec);
  return problem;
}

void appendf(std::string& text, const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int length = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  if (length > 0) {
    const size_t start = text.size();
    text.resize(start + size_t(length) + 1);
    std::vsnprintf(text.data() + start, size_t(length) + 1, format, args);
    text.resize(start + size_t(length));
  }
  va_end(args);
}

}  // namespace glint::tools
