// flowlayer CLI — small helpers shared by the verbs: option-value parsing (numbers, interval
// lists), atomic writes and the process's command line (for the provenance of run files).
#pragma once

#include "analysis/layer.hpp"

#include <string>
#include <vector>

namespace fl::tools {

/// Where command-line errors "are": the file part of an fl::InputError for a bad option.
inline constexpr const char* kCmdLine = "command line";

/// A finite number from an option's text; fl::InputError naming the option and the text.
double parse_number(const std::string& text, const std::string& option);

/// Normalised-speed intervals from an option's text: "all" or "0.1-1.0,0.3-0.7"
/// (analysis::parse_intervals, 0 <= a < b <= 1); fl::InputError naming the option and the text.
/// Every verb that takes intervals (layer, sweep, regime, quiver, plot layer) parses them here.
std::vector<analysis::Interval> parse_interval_list(const std::string& text, const std::string& option);

/// Write `text` to PATH.partial and rename it onto PATH, so PATH is either the old file or the
/// complete new one. fl::InputError naming the option if it cannot be opened.
void write_file_atomic(const std::string& path, const std::string& text, const std::string& option);

/// The arguments as one line a POSIX shell reads back as them: an argument with characters other
/// than letters, digits and _ . / = : , + - @ % is single-quoted ('it'\''s'), an empty one is ''.
std::string shell_command(int argc, const char* const* argv);

/// The command line of this process (set once by main(), empty until then): what run files,
/// beds and checkpoints store as their provenance's command.
void set_command_line(std::string line);
[[nodiscard]] const std::string& command_line();

}  // namespace fl::tools
