// flowlayer export — the LAMMPS deck (Debian's `lmp`, 20220106): atom style sphere, SI units,
// the domain, `pair_style granular` with per-pair hertz/material + damping tsuji + tangential
// mindlin coefficients that reproduce flowlayer's normal and tangential law and a rolling sds
// spring at a representative contact (sim/export/law_map.hpp), the walls as regions (cylinder
// with open ends, planes, and each bounded rectangle a `block` of zero thickness) under one
// `fix wall/gran/region` each, turning or moving with the setup's schedules (`region ... rotate
// v_theta`, `move`: the incline's tilt, the hatches' lift), the bed (`read_data`) or the fill
// (`fix pour` over the setup's PSD in number fractions; `atom_modify map hash`, since fix pour
// crashes LAMMPS 20220106 with `map array`), and a dump flowlayer reads.
// A rectangle whose normal or axes are not along x, y or z: an fl::InputError names it.
#pragma once

#include "sim/export/deck_common.hpp"

namespace fl::sim::exporting {

/// in.flowlayer and, with a bed, bed.data. Particles are atom type 1 (the particle material).
[[nodiscard]] DeckFiles lammps_deck(const ExportModel& m, const std::string& setup_name);

/// The representative contact's rolling spring of the particle material against material b.
[[nodiscard]] std::string lammps_pair_args(const ExportModel& m, int material_b);

}  // namespace fl::sim::exporting
