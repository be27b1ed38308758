// flowlayer export — what an input deck for another engine is written from: the setup's own
// System as its builder makes it (materials, interactions, walls with their motion, domain,
// gravity, contact law, time step), the fill (the setup's factory) or a stored bed, and the
// simulated time span. Every deck writer (LIGGGHTS, LAMMPS) and NOTES.md read only this.
#pragma once

#include "dem/factory.hpp"
#include "dem/system.hpp"
#include "sim/checkpoint.hpp"
#include "sim/setup.hpp"

#include <optional>
#include <vector>

namespace fl::sim::exporting {

struct ExportModel {
  SetupKind kind = SetupKind::Drum;
  dem::SystemConfig config;              ///< domain, gravity, contact law
  std::vector<dem::Material> materials;  ///< atom type k + 1 = material k
  dem::InteractionTable interactions;    ///< by material index
  std::vector<dem::Wall> walls;          ///< at their reference pose (t = 0)
  double dt = 0.0;                       ///< the setup's step (its Rayleigh fraction)
  double timestep_fraction = 0.0;        ///< of the Rayleigh time of the smallest particle
  double skin = 0.0;                     ///< neighbour skin [m] (the setup's skin fraction of d_min)
  int particle_material = 0;
  dem::FactoryConfig fill;            ///< the setup's fill (used when there is no bed)
  std::optional<dem::Particles> bed;  ///< the bed's particles (then no fill)
  double start_time = 0.0;            ///< [s] the deck's time 0 is this setup time
  double end_time = 0.0;              ///< [s] setup time the deck runs to
  double frame_interval = 0.01;       ///< [s] between dumps
  [[nodiscard]] double particle_density() const {
    return materials[static_cast<std::size_t>(particle_material)].density;
  }
  [[nodiscard]] int types() const { return static_cast<int>(materials.size()); }
};

/// The model of `setup`, started from `bed` when given (its kind must be the setup's; a drum
/// bed fixes its PSD, fill, seed and particle density and the rotation start at the bed's time,
/// as `simulate drum --bed` does).
/// fl::InputError naming `bed_file` when the bed does not fit.
[[nodiscard]] ExportModel make_export_model(const Setup& setup, const std::optional<Checkpoint>& bed = std::nullopt,
                                            const std::string& bed_file = "");

}  // namespace fl::sim::exporting
