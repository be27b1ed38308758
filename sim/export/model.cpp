#include "sim/export/model.hpp"

#include "analysis/io/error.hpp"
#include "sim/setup_io.hpp"

#include <string>
#include <type_traits>

namespace fl::sim::exporting {

namespace {

/// The parts every setup's builder returns (DrumSim, LedgeSim, InclineSim).
template <class Sim>
ExportModel from_sim(SetupKind kind, const Sim& sim, double timestep_fraction, double end_time) {
  const dem::System& s = *sim.system;
  ExportModel m;
  m.kind = kind;
  m.config = s.config();
  m.materials = s.materials();
  m.interactions = s.interactions();
  m.walls = s.walls();
  m.dt = s.dt();
  m.timestep_fraction = timestep_fraction;
  m.fill = sim.factory->config();
  m.particle_material = m.fill.material;
  m.skin = m.config.skin_fraction * m.fill.psd.min_diameter();
  m.end_time = end_time;
  return m;
}

ExportModel model_of(const dem::DrumParams& p) {
  return from_sim(SetupKind::Drum, dem::build_drum(p), p.timestep_fraction, p.end_time());
}
ExportModel model_of(const dem::LedgeParams& p) {
  return from_sim(SetupKind::Ledge, dem::build_ledge(p), p.timestep_fraction, p.max_time);
}
ExportModel model_of(const dem::InclineParams& p) {
  return from_sim(SetupKind::Incline, dem::build_incline(p), p.timestep_fraction, p.end_time());
}

/// A drum bed fixes how it was made (PSD, fill, seed, particle density; as `simulate drum --bed`)
/// and the rotation start: the shell turns from the bed's time on.
Setup adopt_bed(Setup setup, const Checkpoint& bed, const std::string& bed_file) {
  if (setup.kind() != SetupKind::Drum) return setup;
  auto& p = setup.get<dem::DrumParams>();
  if (!bed.setup_toml.empty()) {
    const dem::DrumParams b = drum_from_toml(bed.setup_toml, bed_file + ":/setup_toml");
    p.psd = b.psd;
    p.fill_mass = b.fill_mass;
    p.fill_rate = b.fill_rate;
    p.fill_time = b.fill_time;
    p.seed = b.seed;
    p.particle.density = b.particle.density;
  }
  const double bed_time = bed.system.time;
  if (bed_time < p.fill_time)
    throw InputError(bed_file, 0, "/system/time",
                     "the bed is older than the setup's fill time (" + std::to_string(p.fill_time) + " s)",
                     std::to_string(bed_time));
  p.settle_time = bed_time - p.fill_time;
  return setup;
}

}  // namespace

ExportModel make_export_model(const Setup& setup, const std::optional<Checkpoint>& bed, const std::string& bed_file) {
  Setup s = setup;
  if (bed) {
    if (bed->setup_kind != setup.kind())
      throw InputError(bed_file, 0, "/setup_kind",
                       "the bed was made by another setup than '" + std::string(to_string(setup.kind())) + "'",
                       std::string(to_string(bed->setup_kind)));
    if (bed->system.size() == 0) throw InputError(bed_file, 0, "particles", "the bed holds no particle", "0");
    s = adopt_bed(s, *bed, bed_file);
  }
  ExportModel m = std::visit([](const auto& p) { return model_of(p); }, s.params);
  if (bed) {
    m.bed = bed->system.particles;
    m.start_time = bed->system.time;
  }
  if (!(m.end_time > m.start_time))
    throw InputError(bed_file, 0, "end time",
                     "the setup ends (" + std::to_string(m.end_time) + " s) before the deck would start",
                     std::to_string(m.start_time));
  return m;
}

}  // namespace fl::sim::exporting
