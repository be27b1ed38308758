// flowlayer Python module — the KPIs of the verbs `kpi drum|ledge|incline`: the drum's cohesive
// index and dynamic angle of repose per repetition (run files or Frames), the ledge's sAoR and
// the incline's Psi_1, Psi_3, Psi_2, Psi_max per run file, and the mean +- 95 % CI over
// repetitions (doc/kpi.md, doc/heap.md).
#include "analysis/io/error.hpp"
#include "analysis/kpi/drum.hpp"
#include "analysis/kpi/drum_run.hpp"
#include "analysis/kpi/heap.hpp"
#include "analysis/kpi/heap_run.hpp"
#include "analysis/kpi/stats.hpp"
#include "python/bindings.hpp"
#include "python/frames.hpp"
#include "python/numpy_util.hpp"
#include "python/options.hpp"
#include "sim/setup_io.hpp"
#include "tools/cli_util.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace fl::python {

namespace fa = fl::analysis;

namespace {

py::dict drum_dict(const std::string& run, const kpi::DrumKpiResult& r, std::optional<double> rpm) {
  py::dict d;
  d["run"] = run;
  d["rpm"] = rpm ? py::cast(*rpm) : py::none();
  d["coi"] = r.coi;
  d["daor_deg"] = r.daor_deg;
  d["line_angle_deg"] = r.line_angle_deg;
  d["mean_angle_deg"] = r.mean_angle_deg;
  d["frames_used"] = r.frames_used;
  d["frames_seen"] = r.frames_seen;
  d["image_px"] = r.image_px;
  d["crop"] = r.crop;
  d["drum_radius"] = r.geometry.radius;
  d["frame_times"] = move_to_numpy(std::vector<double>(r.frame_times));
  d["x"] = move_to_numpy(std::vector<double>(r.x));
  d["z"] = move_to_numpy(std::vector<double>(r.z));
  d["sigma"] = move_to_numpy(std::vector<double>(r.sigma));
  d["n_frames"] = move_to_numpy(std::vector<int>(r.n_frames));
  d["cubic"] = move_to_numpy(std::vector<double>(r.cubic));
  return d;
}

/// The CLI's `kpi drum` options: the image, the frames, the reader and a drum for files without one.
kpi::DrumRunKpiOptions drum_options(int image_px, double crop, long frames, int segments, std::optional<double> from,
                                    std::optional<double> to, int windows, std::optional<bool> skip_start_up,
                                    const py::kwargs& kw) {
  const tools::Common c = common_options(kw, "kpi_drum", {.reader = true});
  kpi::DrumRunKpiOptions o;
  o.read = tools::read_options(c);
  o.kpi.image_px = image_px;
  o.kpi.crop = crop;
  o.kpi.frames = frames;
  o.kpi.piecewise_segments = segments;
  try {
    o.kpi.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("arguments", 0, "image_px/crop/frames/segments", e.what());
  }
  if (windows < 1) throw InputError("arguments", 0, "windows", "must be >= 1", std::to_string(windows));
  if (windows > 1 && !(from && to && *to > *from))
    throw InputError("arguments", 0, "windows", "needs time_from and time_to (to > from): the range it splits");
  o.from = from;
  o.to = to;
  o.windows = windows;
  o.skip_start_up = skip_start_up.value_or(!from.has_value());  // as `kpi drum`: unless a window starts it
  return o;
}

std::optional<fa::SetupMeta> drum_override(std::optional<double> radius, std::optional<std::pair<double, double>> c) {
  if (!radius) return std::nullopt;
  fa::SetupMeta m;
  m.kind = "drum";
  m.drum_radius = *radius;
  if (c) {
    m.drum_center_x = c->first;
    m.drum_center_z = c->second;
  }
  return m;
}

py::list kpi_drum(const py::handle& source, int image_px, double crop, long frames, int segments,
                  std::optional<double> from, std::optional<double> to, int windows, std::optional<double> drum_radius,
                  std::optional<std::pair<double, double>> drum_center, std::optional<bool> skip_start_up,
                  const py::kwargs& kw) {
  const Source src = source_of(source, "kpi_drum");
  kpi::DrumRunKpiOptions o = drum_options(image_px, crop, frames, segments, from, to, windows, skip_start_up, kw);
  const auto drum = drum_override(drum_radius, drum_center);
  py::list out;
  if (src.from_files()) {
    if (drum) o.read.setup = drum;
    std::vector<kpi::DrumRunKpi> runs;
    {
      py::gil_scoped_release free;
      for (const auto& file : src.files)
        for (auto& r : kpi::drum_run_kpis(file, o)) runs.push_back(std::move(r));
    }
    for (const auto& r : runs) out.append(drum_dict(r.run, r.kpi, r.rpm));
    return out;
  }
  if (from || to || windows > 1) throw py::value_error("kpi_drum: time_from, time_to and windows are for files");
  kpi::DrumKpiAnalysis a(o.kpi);
  for (fa::Frame* f : src.frames) {
    if (!drum) {
      a.add(*f, "frame");
      continue;
    }
    fa::Frame copy = *f;
    copy.setup = *drum;
    a.add(copy, "frame");
  }
  out.append(drum_dict("frames", a.finish("frames"), std::nullopt));
  return out;
}

py::dict heap_fit(const fa::HeapAngle& h) {
  py::dict d;
  d["angle_deg"] = h.angle_deg;
  d["slope"] = h.line.slope;
  d["intercept"] = h.line.intercept;
  d["rmse"] = h.line.rmse;
  d["s"] = move_to_numpy(std::vector<double>(h.profile.s));
  d["top"] = move_to_numpy(std::vector<double>(h.profile.z));
  return d;
}

/// One run's files as the CLI's heap verbs read them: a path or a sequence of paths (one series),
/// the reader options, and the setup file for other codes' files.
kpi::HeapRun heap_run(const py::handle& source, std::optional<std::string> setup_file, const py::kwargs& kw,
                      const char* function) {
  const Source src = source_of(source, function);
  if (!src.from_files()) throw py::type_error(std::string(function) + ": give the run's file path(s), not Frames");
  kpi::HeapRun r;
  r.series = src.files;
  r.read = tools::read_options(common_options(kw, function, {.reader = true}));
  if (setup_file) {
    r.setup_toml = sim::read_text_file(*setup_file);
    r.setup_source = *setup_file;
  }
  return r;
}

py::dict kpi_ledge(const py::handle& source, double lo, double hi, std::optional<double> bin_width, double max_speed,
                   std::optional<std::string> setup_file, const py::kwargs& kw) {
  if (!(lo >= 0.0 && lo < hi && hi <= 1.0))
    throw InputError("arguments", 0, "window_lo/window_hi", "need 0 <= lo < hi <= 1",
                     std::to_string(lo) + ", " + std::to_string(hi));
  kpi::LedgeKpiOptions o;
  o.window_lo = lo;
  o.window_hi = hi;
  o.bin_width = bin_width;
  o.max_speed = max_speed;
  const kpi::HeapRun run = heap_run(source, setup_file, kw, "kpi_ledge");
  kpi::LedgeKpi k;
  {
    py::gil_scoped_release free;
    k = kpi::ledge_kpi(run, o);
  }
  py::dict d;
  d["run"] = k.run;
  d["saor_deg"] = k.saor_deg();
  d["time"] = k.time;
  d["particles"] = k.particles;
  d["d50"] = k.d50;
  d["window"] = py::make_tuple(k.window.lo, k.window.hi);
  d["bin_width"] = k.window.bin_width;
  d["fit"] = heap_fit(k.fit);
  return d;
}

py::dict kpi_incline(const py::handle& source, double psi3_fraction, std::optional<double> bin_width,
                     double initiation_fraction, double collapse_rate_fraction, std::optional<std::string> setup_file,
                     const py::kwargs& kw) {
  kpi::InclineKpiOptions o;
  o.psi3_fraction = psi3_fraction;
  o.bin_width = bin_width;
  o.initiation_fraction = initiation_fraction;
  o.collapse_rate_fraction = collapse_rate_fraction;
  const kpi::HeapRun run = heap_run(source, setup_file, kw, "kpi_incline");
  kpi::InclineKpi k;
  {
    py::gil_scoped_release free;
    k = kpi::incline_kpi(run, o);
  }
  py::dict d;
  d["run"] = k.run;
  d["rate"] = k.rate;
  d["d50"] = k.d50;
  d["psi1"] = k.psi1;
  d["psi3"] = k.psi3;
  d["psi2"] = k.discharge.psi2_deg ? py::cast(*k.discharge.psi2_deg) : py::none();
  d["psi_max"] = k.discharge.psi_max_deg ? py::cast(*k.discharge.psi_max_deg) : py::none();
  d["psi1_time"] = k.psi1_time;
  d["psi3_time"] = k.psi3_time;
  d["psi1_fit"] = heap_fit(k.psi1_fit);
  d["psi3_fit"] = heap_fit(k.psi3_fit);
  d["gate"] = k.gate;
  d["heap_mass"] = k.heap_mass;
  d["history_time"] = move_to_numpy(std::vector<double>(k.history_time));
  d["history_mass"] = move_to_numpy(std::vector<double>(k.history_mass));
  return d;
}

}  // namespace

void bind_kpi(py::module_& m) {
  m.def("kpi_drum", &kpi_drum, py::arg("source"), py::kw_only(), py::arg("image_px") = 800, py::arg("crop") = 0.10,
        py::arg("frames") = 0, py::arg("segments") = 4, py::arg("time_from") = py::none(),
        py::arg("time_to") = py::none(), py::arg("windows") = 1, py::arg("drum_radius") = py::none(),
        py::arg("drum_center") = py::none(), py::arg("skip_start_up") = py::none(),
        "Drum CoI, dAoR and free surface (the CLI's `kpi drum`): a list of dicts, one per repetition (file or "
        "window; Frames: one); reader options format, density, dt, length_scale");
  m.def("kpi_ledge", &kpi_ledge, py::arg("source"), py::kw_only(), py::arg("window_lo") = 0.1,
        py::arg("window_hi") = 0.9, py::arg("bin_width") = py::none(),
        py::arg("max_speed") = std::numeric_limits<double>::infinity(), py::arg("setup_file") = py::none(),
        "The static angle of repose of one ledge run (the CLI's `kpi ledge`): a run file, or another code's files "
        "(a path or paths, one series) with setup_file; reader options format, density, dt, length_scale");
  m.def("kpi_incline", &kpi_incline, py::arg("source"), py::kw_only(), py::arg("psi3_fraction") = 0.6,
        py::arg("bin_width") = py::none(), py::arg("initiation_fraction") = 0.005,
        py::arg("collapse_rate_fraction") = 0.5, py::arg("setup_file") = py::none(),
        "Psi_1, Psi_3, Psi_2, Psi_max of one incline run (the CLI's `kpi incline`): a run file, or another code's "
        "files (one series) with setup_file and dt; reader options format, density, dt, length_scale");
  m.def(
      "mean_ci",
      [](const std::vector<double>& values, double level) {
        const kpi::MeanCI c = kpi::mean_ci(values, level);
        py::dict d;
        d["mean"] = c.mean;
        d["half_width"] = c.half_width ? py::cast(*c.half_width) : py::none();
        d["sd"] = c.sd;
        d["n"] = c.n;
        return d;
      },
      py::arg("values"), py::arg("level") = 0.95, "Mean and Student-t confidence interval over repetitions");
}

}  // namespace fl::python
