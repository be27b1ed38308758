// flowlayer campaign — the small JSON files of a campaign directory (tasks, records): written
// atomically (FILE.partial, fsync, rename), read with every problem an fl::InputError naming the
// file and the field.
#pragma once

#include "analysis/io/error.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace fl::sim::campaign {

/// Write `text` to PATH.partial, flush it to disk and rename it onto PATH.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

/// Parse a JSON file whose "format" must be `format`.
nlohmann::json read_json(const std::filesystem::path& path, const std::string& format);

template <class T>
T json_get(const nlohmann::json& j, const char* key, const std::string& file) {
  if (!j.contains(key)) throw InputError(file, 0, key, "is missing");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, 0, key, std::string("has the wrong type: ") + e.what(), j.at(key).dump());
  }
}

}  // namespace fl::sim::campaign
