// flowlayer export — the LIGGGHTS 3.8 deck (Debian's `liggghts`): atom style granular, SI
// units, the domain, the materials per atom type, `pair_style gran model hertz tangential
// history` with the closest rolling model (sim/export/law_map.hpp) and SJKR cohesion where set,
// the walls as STL meshes (`fix mesh/surface`, `fix wall/gran`) moved by `fix move/mesh
// rotate/variable | linear/variable` on the setup's schedules, the bed (`read_data`) or the
// fill (`fix insert/rate/region` over the setup's PSD and region), and a dump flowlayer reads.
#pragma once

#include "sim/export/deck_common.hpp"

namespace fl::sim::exporting {

/// in.flowlayer, the wall meshes (wall<k>.stl) and, with a bed, bed.data.
[[nodiscard]] DeckFiles liggghts_deck(const ExportModel& m, const std::string& setup_name);

}  // namespace fl::sim::exporting
