// flowlayer export — NOTES.md of a deck: what the engine's run differs in from flowlayer's run
// of the same setup (rolling model, damping, tangential history, walls, fill, stop rules, time
// step), written from the model's own values, and how to read the engine's dump back.
#pragma once

#include "sim/export/model.hpp"

#include <string>

namespace fl::sim::exporting {

[[nodiscard]] std::string liggghts_notes(const ExportModel& m, const std::string& setup_name);
[[nodiscard]] std::string lammps_notes(const ExportModel& m, const std::string& setup_name);

}  // namespace fl::sim::exporting
