// flowlayer CLI — each verb registers itself on the top-level app.
#pragma once

#include "sim/setup_io.hpp"
#include "tools/option_checks.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace fl::tools {

void register_simulate(CLI::App& app);  // cmd_simulate.cpp
// The analysis verbs, one file each (shared options: analysis_options.hpp); registered in this
// order, the order of `flowlayer --help`.
void register_layer(CLI::App& app);          // cmd_layer.cpp
void register_sweep(CLI::App& app);          // cmd_sweep.cpp
void register_quiver(CLI::App& app);         // cmd_quiver.cpp
void register_inspect(CLI::App& app);        // cmd_inspect.cpp
void register_regime(CLI::App& app);         // cmd_regime.cpp
void register_kpi_commands(CLI::App& app);   // cmd_kpi.cpp: kpi drum
void register_plot_commands(CLI::App& app);  // cmd_plot.cpp: plot layer|quiver|surface|heap
// Call after register_simulate and register_kpi_commands (they add to `simulate` and `kpi`):
void register_simulate_ledge(CLI::App& app);     // cmd_ledge.cpp
void register_simulate_incline(CLI::App& app);   // cmd_incline.cpp
void register_kpi_heap(CLI::App& app);           // cmd_kpi_heap.cpp: kpi ledge, kpi incline
void register_campaign_commands(CLI::App& app);  // cmd_campaign.cpp: campaign run|exec|status|slurm|report
void register_diagnose(CLI::App& app);           // cmd_diagnose.cpp
void register_export(CLI::App& app);             // cmd_export.cpp: export liggghts|lammps

/// The parameters a run starts from: the protocol's setup (the built-in defaults for "paper",
/// else the overlay datasets/setups/KIND.PROTOCOL.toml), then the --setup-file if given.
template <class Params>
Params protocol_params(sim::SetupKind kind, const std::string& protocol, const std::string& setup_file) {
  std::optional<std::filesystem::path> file;
  if (!setup_file.empty()) file = setup_file;
  return sim::resolve_setup(kind, protocol, file).get<Params>();
}

/// The particle/contact options every `simulate` setup takes (--shear-modulus,
/// --timestep-fraction, --mu-s, --mu-r): one registration and one way to apply them.
struct ContactOptions {
  std::optional<double> shear_modulus, timestep_fraction, mu_s, mu_r;
  void add_to(CLI::App* cmd) {
    cmd->add_option("--shear-modulus", shear_modulus, "Particle shear modulus G [Pa]")
        ->check(positive_up_to(1e12, "a shear modulus in Pa"));
    cmd->add_option("--timestep-fraction", timestep_fraction, "Time step as a fraction of the Rayleigh time")
        ->check(positive_up_to(1, "a fraction of the Rayleigh time"));
    cmd->add_option("--mu-s", mu_s, "Particle-particle static friction")
        ->check(in_range(0, 10, "a friction coefficient"));
    cmd->add_option("--mu-r", mu_r, "Particle-particle rolling friction")
        ->check(in_range(0, 10, "a friction coefficient"));
  }
  /// Override the given values in a setup's parameters (DrumParams, LedgeParams, InclineParams).
  template <class Params>
  void apply(Params& p) const {
    if (shear_modulus) p.particle.shear_modulus = *shear_modulus;
    if (timestep_fraction) p.timestep_fraction = *timestep_fraction;
    if (mu_s) p.particle_particle.mu_s = *mu_s;
    if (mu_r) p.particle_particle.mu_r = *mu_r;
  }
};

/// The frame schedule and thread count of the heap setups (`simulate ledge`, `simulate incline`),
/// whose frames start at the hatch by default: one registration for both.
struct HeapRunOptions {
  double frame_interval = 0.1;        ///< [s]
  std::optional<double> frames_from;  ///< [s] unset: the hatch time
  int threads = 0;                    ///< 0: all cores
  void add_to(CLI::App* cmd) {
    cmd->add_option("--frame-interval", frame_interval, "Time between frames [s]")
        ->capture_default_str()
        ->check(positive_up_to(1e6, "a time in s"));
    cmd->add_option("--frames-from", frames_from, "Write frames from this time on [s] (default: hatch time)")
        ->check(in_range(0, 1e6, "a time in s"));
    cmd->add_option("--threads", threads, "OpenMP threads (0 = all cores)")
        ->capture_default_str()
        ->check(in_range(0, 4096, "a thread count, 0 = all cores"));
  }
};

}  // namespace fl::tools
