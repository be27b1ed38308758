// flowlayer export — `flowlayer export liggghts|lammps`: a setup (and optionally a bed) as the
// input deck of another engine, written into a directory: in.flowlayer, the walls' meshes
// (LIGGGHTS), bed.data (with a bed) and NOTES.md (what differs from flowlayer). doc/export.md.
#pragma once

#include "sim/export/deck_common.hpp"

#include <filesystem>
#include <string_view>

namespace fl::sim::exporting {

enum class Engine { Liggghts, Lammps };

/// "liggghts" or "lammps"; anything else is an fl::InputError naming the value.
[[nodiscard]] Engine engine_from_string(std::string_view name);

/// Every file of the deck, NOTES.md last.
[[nodiscard]] DeckFiles deck_files(Engine engine, const ExportModel& m, const std::string& setup_name);

/// Write the files into `dir` (created; existing files of the same names are replaced, each
/// written to NAME.partial and renamed). std::runtime_error naming the file on failure.
void write_deck(const std::filesystem::path& dir, const DeckFiles& files);

}  // namespace fl::sim::exporting
