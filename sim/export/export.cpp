#include "sim/export/export.hpp"

#include "analysis/io/error.hpp"
#include "sim/export/lammps_deck.hpp"
#include "sim/export/liggghts_deck.hpp"
#include "sim/export/notes.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

namespace fl::sim::exporting {

Engine engine_from_string(std::string_view name) {
  if (name == "liggghts") return Engine::Liggghts;
  if (name == "lammps") return Engine::Lammps;
  throw InputError("", 0, "engine", "unknown engine (known: liggghts, lammps)", std::string(name));
}

DeckFiles deck_files(Engine engine, const ExportModel& m, const std::string& setup_name) {
  DeckFiles files = engine == Engine::Liggghts ? liggghts_deck(m, setup_name) : lammps_deck(m, setup_name);
  files.emplace_back("NOTES.md",
                     engine == Engine::Liggghts ? liggghts_notes(m, setup_name) : lammps_notes(m, setup_name));
  return files;
}

void write_deck(const std::filesystem::path& dir, const DeckFiles& files) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  for (const auto& [name, text] : files) {
    const auto path = dir / name;
    const auto partial = dir / (name + ".partial");
    {
      std::ofstream f(partial, std::ios::binary);
      f << text;
      if (!f.good()) throw std::runtime_error("cannot write " + partial.string());
    }
    std::filesystem::rename(partial, path, ec);
    if (ec)
      throw std::runtime_error("cannot rename " + partial.string() + " to " + path.string() + ": " + ec.message());
  }
}

}  // namespace fl::sim::exporting
