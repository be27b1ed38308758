// flowlayer Python module — drum regimes as the verb `regime` computes them (Froude numbers,
// critical speed, rolling/transitional/cascading state, Mellmann's regime per rotating speed;
// eqs. 15-18) and the inertial number of eq. 14 with its regime.
#include "analysis/io/error.hpp"
#include "analysis/regimes.hpp"
#include "python/bindings.hpp"
#include "python/numpy_util.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fl::python {

namespace fa = fl::analysis;

namespace {

std::vector<double> rpm_list(const py::handle& rpm) {
  if (py::isinstance<py::sequence>(rpm) || py::hasattr(rpm, "__array__"))
    return py::module_::import("numpy")
        .attr("atleast_1d")(rpm)
        .attr("astype")("float64")
        .attr("tolist")()
        .cast<std::vector<double>>();
  return {rpm.cast<double>()};
}

py::dict regime(double diameter, const py::handle& rpm, double dv, double sphericity, std::pair<double, double> band,
                double gravity, bool fill_below) {
  fa::DrumInput in;
  in.diameter = diameter;
  in.d_v = dv;
  in.sphericity = sphericity;
  in.gravity = gravity;
  in.fill_below_0_1 = fill_below;
  in.band_lo = band.first;
  in.band_hi = band.second;
  try {
    in.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("arguments", 0, "regime", e.what());
  }
  const auto rpms = rpm_list(rpm);
  std::vector<double> cols[10];
  std::vector<std::string> transition, mellmann, ranges;
  for (double r : rpms) {
    if (!(r > 0.0)) throw InputError("arguments", 0, "rpm", "rotating speeds must be > 0", fmt::format("{}", r));
    const auto c = fa::classify_drum(fa::rpm_to_rad_s(r), in);
    const double v[10] = {r,
                          c.omega,
                          c.froude,
                          c.froude_mellmann,
                          c.froude_c,
                          c.froude_c_mellmann,
                          c.omega_c,
                          c.rpm_c,
                          fa::rad_s_to_rpm(c.band_lo),
                          fa::rad_s_to_rpm(c.band_hi)};
    for (int k = 0; k < 10; ++k) cols[k].push_back(v[k]);
    transition.emplace_back(fa::to_string(c.transition));
    mellmann.emplace_back(fa::to_string(c.mellmann));
    std::string rs;
    for (auto m : c.mellmann_candidates) {
      if (!rs.empty()) rs += '|';
      rs += fa::to_string(m);
    }
    ranges.push_back(rs);
  }
  static const char* names[10] = {"rpm",           "omega_rad_s",   "Fr",    "Fr_mellmann", "Fr_c",
                                  "Fr_c_mellmann", "omega_c_rad_s", "rpm_c", "band_lo_rpm", "band_hi_rpm"};
  py::dict d;
  for (int k = 0; k < 10; ++k) d[names[k]] = move_to_numpy(std::move(cols[k]));
  d["regime"] = string_array(transition);
  d["mellmann"] = string_array(mellmann);
  d["mellmann_ranges"] = string_array(ranges);
  return d;
}

}  // namespace

void bind_regime(py::module_& m) {
  m.def("regime", &regime, py::arg("drum_diameter"), py::arg("rpm"), py::arg("dv"), py::kw_only(),
        py::arg("sphericity") = 1.0, py::arg("band") = std::pair<double, double>{0.5, 2.0}, py::arg("gravity") = 9.81,
        py::arg("fill_below_0_1") = false,
        "Rotating drum (the CLI's `regime`): per rotating speed [rpm] the columns rpm, omega_rad_s, Fr, Fr_mellmann, "
        "Fr_c, Fr_c_mellmann, omega_c_rad_s, rpm_c, band_lo_rpm, band_hi_rpm, regime, mellmann, mellmann_ranges");
  m.def("inertial_number", &fa::inertial_number, py::arg("v_mean"), py::arg("d_mean"), py::arg("h"), py::arg("theta"),
        py::arg("gravity") = 9.81, "Eq. 14: I = 5/2 V d / (h sqrt(g h |cos theta|)); NaN when undefined");
  m.def(
      "inertial_regime",
      [](double inertial, double qs_below, double gas_above) {
        fa::InertialBounds b{qs_below, gas_above};
        b.validate();
        return std::string(fa::to_string(fa::classify_inertial(inertial, b)));
      },
      py::arg("inertial"), py::kw_only(), py::arg("quasi_static_below") = 1e-3, py::arg("gaseous_above") = 0.3,
      "quasi-static, dense, gaseous or undefined");
}

}  // namespace fl::python
