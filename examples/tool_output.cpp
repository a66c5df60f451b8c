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

namespace {

// "" or what failed in writing all of `text` to `file` (created or truncated).
std::string writeWhole(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return "cannot create " + file.string();
  out.write(text.data(), std::streamsize(text.size()));
  out.close();
  return out ? "" : "writing " + file.string() + " failed";
}

}  // namespace

std::string writeTextFile(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  std::error_code ec;
  // Something other than a regular file (a terminal, a pipe, /dev/stdout, a symbolic link) is written
  // through, not replaced.
  const std::filesystem::file_status status = std::filesystem::symlink_status(target, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    const std::string problem = writeWhole(target, text);
    return problem.empty() ? "" : "cannot write '" + path + "': " + problem;
  }
  // A temporary name of this process's own, so that two runs writing one path do not share it.
  std::filesystem::path temporary = target;
  temporary.replace_filename(target.filename().string() + "." + std::to_string(getpid()) + ".glint-partial");
  std::string problem = writeWhole(temporary, text);
  if (problem.empty()) {
    std::filesystem::rename(temporary, target, ec);
    if (ec) problem = "cannot rename the finished file into place: " + ec.message();
  }
  if (problem.empty()) return "";
  std::filesystem::remove(temporary, ec);
  return "cannot write '" + path + "': " + problem;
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
