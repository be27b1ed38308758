// flowlayer export liggghts|lammps SETUP.toml --out DIR [--bed BED.h5]: the setup as an input
// deck of another engine (sim/export/, doc/export.md).
#include "analysis/io/error.hpp"
#include "sim/checkpoint.hpp"
#include "sim/export/export.hpp"
#include "sim/setup_io.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <memory>

namespace fl::tools {

namespace {

struct ExportOptions {
  std::string setup_file, out, bed;
  double frame_interval = 0.01;
};

int run_export(sim::exporting::Engine engine, const ExportOptions& o) {
  namespace ex = sim::exporting;
  const sim::Setup setup = sim::read_setup(sim::read_text_file(o.setup_file), o.setup_file);
  std::optional<sim::Checkpoint> bed;
  if (!o.bed.empty()) bed = sim::load_checkpoint(o.bed, "bed");
  if (!(o.frame_interval > 0.0))
    throw InputError("", 0, "--frame-interval", "must be > 0 s", std::to_string(o.frame_interval));
  ex::ExportModel m = ex::make_export_model(setup, bed, o.bed);
  m.frame_interval = o.frame_interval;
  const ex::DeckFiles files = ex::deck_files(engine, m, o.setup_file);
  ex::write_deck(o.out, files);
  fmt::print("flowlayer export: {} files in {} ({} steps of {:.6g} s; what differs: {}/NOTES.md)\n", files.size(),
             o.out, ex::run_steps(m), m.dt, o.out);
  return 0;
}

void add_engine(CLI::App& parent, const char* name, sim::exporting::Engine engine, const char* what) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* c = parent.add_subcommand(name, what);
  c->add_option("setup", o->setup_file, "setup file (TOML naming its [setup] kind)")->required();
  c->add_option("--out", o->out, "output directory (created)")->required();
  c->add_option("--bed", o->bed, "start from this bed (simulate --save-bed) instead of the fill");
  c->add_option("--frame-interval", o->frame_interval, "seconds between dumps (default 0.01)");
  c->callback([o, engine] {
    const int rc = run_export(engine, *o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace

void register_export(CLI::App& app) {
  CLI::App* e = app.add_subcommand("export", "write a setup as an input deck of LIGGGHTS or LAMMPS");
  e->require_subcommand(1);
  add_engine(*e, "liggghts", sim::exporting::Engine::Liggghts, "LIGGGHTS 3.8 deck (liggghts -in in.flowlayer)");
  add_engine(*e, "lammps", sim::exporting::Engine::Lammps, "LAMMPS deck (lmp -in in.flowlayer)");
}

}  // namespace fl::tools
