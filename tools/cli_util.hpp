// flowlayer CLI — small helpers shared by the verbs: option-value parsing and atomic writes.
#pragma once

#include <string>

namespace fl::tools {

/// Where command-line errors "are": the file part of an fl::InputError for a bad option.
inline constexpr const char* kCmdLine = "command line";

/// A finite number from an option's text; fl::InputError naming the option and the text.
double parse_number(const std::string& text, const std::string& option);

/// Write `text` to PATH.partial and rename it onto PATH, so PATH is either the old file or the
/// complete new one. fl::InputError naming the option if it cannot be opened.
void write_file_atomic(const std::string& path, const std::string& text, const std::string& option);

}  // namespace fl::tools
