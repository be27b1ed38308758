// flowlayer Python module — Algorithm 1 as the verbs layer, sweep and quiver compute it, on
// files or Frames: the CLI's CSV columns as numpy arrays (an undefined value is NaN).
#include "analysis/layer.hpp"
#include "analysis/frame_stats.hpp"
#include "python/bindings.hpp"
#include "python/frames.hpp"
#include "python/numpy_util.hpp"
#include "python/options.hpp"
#include "python/source_loop.hpp"
#include "tools/cli_util.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <map>
#include <string>
#include <vector>

namespace fl::python {

namespace fa = fl::analysis;

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr OptionGroups kLayerOptions{.reader = true, .setup = true, .layer = true, .intervals = true};

/// Columns of doubles by name, moved into numpy arrays at the end.
class Columns {
 public:
  void add(const std::string& name, double v) { cols_[name].push_back(v); }
  void put_into(py::dict& d) {
    for (auto& [name, v] : cols_) d[py::str(name)] = move_to_numpy(std::move(v));
  }

 private:
  std::map<std::string, std::vector<double>> cols_;
};

struct LayerRows {
  Columns c, profile;
  std::vector<std::string> regime, reason;
};

void add_row(LayerRows& t, const fa::Frame& f, const fa::LayerResult& r) {
  t.c.add("time", f.time);
  t.c.add("vmin", r.interval.vmin);
  t.c.add("vmax", r.interval.vmax);
  t.c.add("n_flowing", static_cast<double>(r.n_flowing));
  t.c.add("d_mean", or_nan(r.d_mean));
  t.c.add("v_mean", or_nan(r.v_mean));
  t.c.add("theta_deg", r.theta ? *r.theta * kDeg : or_nan(r.theta));
  t.c.add("h", or_nan(r.h));
  t.c.add("I", or_nan(r.inertial));
  t.regime.emplace_back(fa::to_string(r.regime));
  t.reason.emplace_back(r.defined() ? "" : fa::describe(r.reason));
  for (const auto& bin : r.profile) {
    t.profile.add("time", f.time);
    t.profile.add("vmin", r.interval.vmin);
    t.profile.add("vmax", r.interval.vmax);
    t.profile.add("bin_width", r.profile_width);
    t.profile.add("x_center", bin.x_center);
    t.profile.add("n", bin.count);
    t.profile.add("thickness", bin.thickness);
  }
}

py::dict layer(const py::handle& source, bool profile, const py::kwargs& kw) {
  const Source src = source_of(source, "layer");
  const tools::Common o = common_options(kw, "layer", kLayerOptions);
  fa::LayerOptions lo = tools::layer_options(o);
  lo.keep_profiles = profile;
  const auto ivs = tools::parse_interval_list(o.intervals, "--intervals");
  fa::LayerAnalysis an(lo);
  LayerRows t;
  for_each_source_frame(o, src, "layer", [&](const fa::Frame& f, const std::string&) {
    for (const auto& r : an.compute(f, ivs)) add_row(t, f, r);
  });
  py::dict d;
  t.c.put_into(d);
  d["regime"] = string_array(t.regime);
  d["reason"] = string_array(t.reason);
  if (profile) {
    py::dict p;
    t.profile.put_into(p);
    d["profile"] = p;
  }
  return d;
}

py::dict sweep(const py::handle& source, const py::kwargs& kw) {
  const Source src = source_of(source, "sweep");
  const tools::Common o = common_options(kw, "sweep", kLayerOptions);
  const auto ivs = tools::parse_interval_list(o.intervals, "--intervals");
  fa::LayerAnalysis an(tools::layer_options(o));
  fa::SweepAccumulator acc(ivs);
  for_each_source_frame(o, src, "sweep", [&](const fa::Frame& f, const std::string&) { acc.add(an.compute(f, ivs)); });
  Columns c;
  for (const auto& r : acc.rows()) {
    c.add("vmin", r.interval.vmin);
    c.add("vmax", r.interval.vmax);
    c.add("frames", static_cast<double>(r.frames));
    c.add("defined", static_cast<double>(r.defined));
    c.add("h_mean", or_nan(r.h_mean));
    c.add("h_min", or_nan(r.h_min));
    c.add("h_max", or_nan(r.h_max));
    c.add("I_mean", or_nan(r.i_mean));
    c.add("I_min", or_nan(r.i_min));
    c.add("I_max", or_nan(r.i_max));
    c.add("quasi_static", r.frac_quasi_static);
    c.add("dense", r.frac_dense);
    c.add("gaseous", r.frac_gaseous);
    c.add("undefined", r.frac_undefined);
    c.add("n_flowing_mean", r.n_flowing_mean);
    c.add("v_mean", or_nan(r.v_mean));
    c.add("theta_deg_mean", r.theta_mean ? *r.theta_mean * kDeg : or_nan(r.theta_mean));
    c.add("dh_dx_mean", or_nan(r.slope_mean));
    c.add("dh_dx_min", or_nan(r.slope_min));
    c.add("dh_dx_max", or_nan(r.slope_max));
  }
  py::dict d;
  c.put_into(d);
  return d;
}

/// The quiver rows of one frame: id, x|y, z, vx|vy, vz, v_norm, flowing, and the frame's time.
py::dict quiver_columns(const fa::Frame& f, const fa::FlowingView& v) {
  const std::string ax = v.axis1 == 0 ? "x" : "y";
  std::vector<std::int64_t> id;
  std::vector<double> s, z, vs, vz, vn;
  std::vector<std::uint8_t> flowing;
  for (const fa::QuiverRow& r : fa::quiver_rows(f, v)) {
    id.push_back(r.id);
    s.push_back(r.s);
    z.push_back(r.z);
    vs.push_back(r.vs);
    vz.push_back(r.vz);
    vn.push_back(r.v_norm);
    flowing.push_back(r.flowing ? 1 : 0);
  }
  py::dict d;
  d["time"] = f.time;
  d["id"] = move_to_numpy(std::move(id));
  d[py::str(ax)] = move_to_numpy(std::move(s));
  d["z"] = move_to_numpy(std::move(z));
  d[py::str("v" + ax)] = move_to_numpy(std::move(vs));
  d["vz"] = move_to_numpy(std::move(vz));
  d["v_norm"] = move_to_numpy(std::move(vn));
  d["flowing"] = move_to_numpy(std::move(flowing)).attr("view")("bool");
  return d;
}

py::dict quiver(const py::handle& source, const std::string& interval, std::optional<long> index,
                std::optional<double> time, const py::kwargs& kw) {
  const Source src = source_of(source, "quiver");
  if (src.files.size() + src.frames.size() != 1) throw py::value_error("quiver: give one file or one Frame");
  if (index && time) throw py::value_error("quiver: give frame or time, not both");
  const tools::Common o = common_options(kw, "quiver", {.reader = true, .setup = true, .layer = true});
  const fa::LayerOptions lo = tools::layer_options(o);
  const auto ivs = tools::parse_interval_list(interval, "--interval");
  if (ivs.size() != 1) throw InputError(tools::kCmdLine, 0, "--interval", "expected one interval a-b", interval);
  if (index && *index < 0) throw InputError(tools::kCmdLine, 0, "--frame", "must be >= 0", std::to_string(*index));
  fa::Frame picked;
  fa::Frame* f = nullptr;
  std::string where = "frame";
  bool stored = true;  // a frame made in Python carries its setup
  if (src.from_files()) {
    where = src.files.front();
    py::gil_scoped_release free;
    auto reader = io::open_frames(where, tools::read_options(o));
    stored = io::detect_format(where) == io::Format::RunFile;
    picked = pick_frame(*reader, where, index, time);
    f = &picked;
  } else {
    f = src.frames.front();
  }
  const fa::SetupMeta saved = f->setup;
  fa::FlowingView v;
  try {
    tools::apply_setup(o, f->setup, where, stored);
    tools::with_file_context(where, [&] { v = fa::flowing_view(*f, ivs.front(), lo); });
  } catch (...) {
    f->setup = saved;
    throw;
  }
  py::dict d = quiver_columns(*f, v);
  f->setup = saved;
  return d;
}

}  // namespace

void bind_layer(py::module_& m) {
  m.def("layer", &layer, py::arg("source"), py::kw_only(), py::arg("profile") = false,
        "Algorithm 1 per frame and interval (the CLI's `layer`): dict of arrays time, vmin, vmax, n_flowing, d_mean, "
        "v_mean, theta_deg, h, I, regime, reason (+ profile: the thickness profile's columns)");
  m.def("sweep", &sweep, py::arg("source"),
        "Per interval over all frames (the CLI's `sweep`): dict of arrays, one entry per interval");
  m.def("quiver", &quiver, py::arg("source"), py::kw_only(), py::arg("interval") = "0.1-1.0",
        py::arg("frame") = py::none(), py::arg("time") = py::none(),
        "Per particle of one frame (the CLI's `quiver`): id, x|y, z, vx|vy, vz, v_norm, flowing, time");
}

}  // namespace fl::python
