#include "tools/cli_util.hpp"

#include "analysis/io/error.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

namespace fl::tools {

double parse_number(const std::string& text, const std::string& option) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != last || !std::isfinite(v)) {
    throw InputError(kCmdLine, 0, option, "is not a finite number", text);
  }
  return v;
}

std::vector<analysis::Interval> parse_interval_list(const std::string& text, const std::string& option) {
  try {
    return analysis::parse_intervals(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(kCmdLine, 0, option, e.what(), text);
  }
}

void write_file_atomic(const std::string& path, const std::string& text, const std::string& option) {
  namespace fs = std::filesystem;
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(partial, 0, option, "cannot open for writing");
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(partial, ec);
      throw std::runtime_error("cannot write " + partial);
    }
  }
  fs::rename(partial, path);
}

namespace {
std::string& stored_command_line() {
  static std::string line;
  return line;
}
bool shell_safe(const std::string& a) {
  if (a.empty()) return false;
  for (const char c : a) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!plain && std::string_view("_./=:,+-@%").find(c) == std::string_view::npos) return false;
  }
  return true;
}
}  // namespace

std::string shell_command(int argc, const char* const* argv) {
  std::string line;
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (k > 0) line += ' ';
    if (shell_safe(a)) {
      line += a;
      continue;
    }
    line += '\'';
    for (const char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

void set_command_line(std::string line) { stored_command_line() = std::move(line); }
const std::string& command_line() { return stored_command_line(); }

}  // namespace fl::tools
