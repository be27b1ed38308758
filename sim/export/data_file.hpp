// flowlayer export — a bed as a LAMMPS/LIGGGHTS `read_data` file (atom_style granular /
// sphere): box, per-atom type, diameter, density and position, and the Velocities section
// (velocity and angular velocity), every number with 17 significant digits.
#pragma once

#include "sim/export/model.hpp"

#include <string>

namespace fl::sim::exporting {

/// The read_data text of the model's bed: atom id = flowlayer id + 1, type = material + 1,
/// density = mass / (4/3 pi r^3), `types` atom types. Throws std::logic_error when the model
/// has no bed.
[[nodiscard]] std::string data_file_text(const ExportModel& m, int types);

}  // namespace fl::sim::exporting
