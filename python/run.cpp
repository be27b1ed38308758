// flowlayer Python module — running a setup through the one driver (sim/driver.hpp): the
// built-in defaults of a kind, a protocol overlay, a setup file and dotted-key overrides (one
// TOML overlay, read by the setup's one binding), then the run with the GIL released; a Python
// progress callback gets the GIL back for each call, and an exception from it ends the run with
// a checkpoint and reaches the caller.
#include "analysis/io/error.hpp"
#include "python/bindings.hpp"
#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"
#include "sim/setup_io.hpp"
#include "sim/setup_runs.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <variant>

namespace fl::python {

namespace fs = std::filesystem;

namespace {

/// A Python value as a TOML value: bool, int, float, str, or a list of them.
std::string toml_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) return fmt::format("{:.17g}", v.cast<double>());
  if (py::isinstance<py::str>(v)) {
    std::string s = "\"";
    for (char c : v.cast<std::string>()) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    return s + "\"";
  }
  if (py::isinstance<py::sequence>(v)) {
    std::string s = "[";
    for (const auto& x : v.cast<py::sequence>()) {
      if (s.size() > 1) s += ", ";
      s += toml_value(x);
    }
    return s + "]";
  }
  throw py::type_error("overrides: a value must be a bool, int, float, str or list; got " +
                       py::str(py::type::of(v)).cast<std::string>());
}

/// Defaults -> protocol -> setup file -> overrides ({"protocol.rpm": 30, ...}, doc/setups.md).
sim::Setup resolve(const std::string& kind, const std::string& protocol, const std::optional<fs::path>& setup_file,
                   const std::optional<py::dict>& overrides) {
  const sim::Setup base =
      sim::resolve_setup(sim::setup_kind_from_string(kind, "arguments", 0, "kind"), protocol, setup_file);
  if (!overrides || overrides->empty()) return base;
  std::string overlay;
  for (const auto& [key, value] : *overrides) overlay += key.cast<std::string>() + " = " + toml_value(value) + "\n";
  return sim::read_setup(overlay, "overrides", base);
}

void set_threads(sim::Setup& s, int threads) {
  std::visit([&](auto& p) { p.threads = threads; }, s.params);
}

const char* end_name(sim::DriverResult::End e) {
  switch (e) {
    case sim::DriverResult::End::Complete:
      return "complete";
    case sim::DriverResult::End::Stopped:
      return "stopped";
    case sim::DriverResult::End::Signal:
      return "signal";
  }
  return "unknown";
}

struct RunArgs {
  std::string kind;
  fs::path out;
  std::string protocol;
  std::optional<fs::path> setup_file;
  std::optional<py::dict> overrides;
  double frame_interval = 0.05;
  std::optional<double> frames_from;
  double skip = 0.0;
  std::optional<double> checkpoint_every, stop_at;
  bool overwrite = false, resume = false, show_progress = false;
  std::optional<int> threads;
};

py::dict run_setup(const RunArgs& a, const py::object& progress) {
  std::optional<sim::Checkpoint> ckpt;
  sim::Setup setup;
  if (a.resume) {
    if (a.setup_file || (a.overrides && !a.overrides->empty()) || a.protocol != "paper")
      throw py::value_error(
          "run_setup: resume takes the setup from the checkpoint: drop protocol, setup_file, "
          "overrides");
    ckpt = sim::load_checkpoint(sim::checkpoint_path(a.out), "checkpoint");
    setup = sim::read_setup(ckpt->setup_toml, sim::checkpoint_path(a.out).string() + ":/setup_toml");
  } else {
    setup = resolve(a.kind, a.protocol, a.setup_file, a.overrides);
  }
  if (a.threads) set_threads(setup, *a.threads);
  if (std::string(sim::to_string(setup.kind())) != a.kind)
    throw InputError(sim::checkpoint_path(a.out).string(), 0, "/setup_kind", "is not a " + a.kind + " checkpoint",
                     std::string(sim::to_string(setup.kind())));
  auto run = sim::make_setup_run(setup);
  sim::DriverOptions d;
  d.out = a.out;
  d.setup_toml = sim::to_toml(setup);
  d.meta = sim::setup_meta(setup, d.setup_toml);
  d.frame_interval = a.frame_interval;
  d.first_frame = a.frames_from.value_or(sim::first_frame_time(setup, a.skip));
  d.checkpoint_every = a.checkpoint_every.value_or(1.0);
  d.stop_at = a.stop_at;
  d.overwrite = a.overwrite;
  d.verb = a.kind;
  d.show_progress = a.show_progress;
  const py::object* callback = progress.is_none() ? nullptr : &progress;
  if (callback != nullptr) {
    d.on_progress = [callback](double t, double end) {
      py::gil_scoped_acquire gil;
      (*callback)(t, end);
    };
  }
  sim::DriverResult r;
  {
    py::gil_scoped_release free;
    if (ckpt) {
      sim::restore_checkpoint(*run, *ckpt, a.out);
      r = sim::run_resumed(*run, *ckpt, d, a.checkpoint_every.has_value());
    } else {
      r = sim::run_fresh(*run, d);
    }
  }
  py::dict out;
  out["end"] = end_name(r.end);
  out["signal"] = r.signal;
  out["frames"] = r.frames;
  out["time"] = run->system().time();
  out["steps"] = run->system().step_count();
  out["particles"] = run->system().particles().size();
  out["wall_s"] = r.wall_s;
  out["particle_steps"] = r.particle_steps;
  out["out"] = a.out.string();
  out["checkpoint"] = sim::checkpoint_path(a.out).string();
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def(
      "setup_toml",
      [](const std::string& kind, const std::string& protocol, const std::optional<fs::path>& setup_file,
         const std::optional<py::dict>& overrides) {
        return sim::to_toml(resolve(kind, protocol, setup_file, overrides));
      },
      py::arg("kind"), py::kw_only(), py::arg("protocol") = "paper", py::arg("setup_file") = py::none(),
      py::arg("overrides") = py::none(),
      "The resolved setup as TOML: the kind's defaults, the protocol overlay, the setup file, the overrides");
  m.def(
      "run_setup",
      [](const std::string& kind, const fs::path& out, const std::string& protocol,
         const std::optional<fs::path>& setup_file, const std::optional<py::dict>& overrides, double frame_interval,
         std::optional<double> frames_from, double skip, std::optional<double> checkpoint_every,
         std::optional<double> stop_at, bool overwrite, bool resume, std::optional<int> threads,
         const py::object& progress, bool show_progress) {
        const RunArgs a{kind,           out,         protocol,      setup_file,       overrides,
                        frame_interval, frames_from, skip,          checkpoint_every, stop_at,
                        overwrite,      resume,      show_progress, threads};
        return run_setup(a, progress);
      },
      py::arg("kind"), py::arg("out"), py::kw_only(), py::arg("protocol") = "paper", py::arg("setup_file") = py::none(),
      py::arg("overrides") = py::none(), py::arg("frame_interval") = 0.05, py::arg("frames_from") = py::none(),
      py::arg("skip") = 0.0, py::arg("checkpoint_every") = py::none(), py::arg("stop_at") = py::none(),
      py::arg("overwrite") = false, py::arg("resume") = false, py::arg("threads") = py::none(),
      py::arg("progress") = py::none(), py::arg("show_progress") = false,
      "Run a setup (drum, ledge, incline) through the driver into the run file `out`; progress(time, end_time) is "
      "called about every 256 steps. Returns end ('complete', 'stopped', 'signal'), frames, time, steps, ...");
}

}  // namespace fl::python
