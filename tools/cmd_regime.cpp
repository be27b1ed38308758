// flowlayer CLI — `regime`: rotating-drum Froude numbers, the critical speed and the rolling/
// transitional/cascading state and Mellmann's regime per rotating speed (eqs. 15-18).
#include "analysis/regimes.hpp"
#include "tools/analysis_options.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

namespace fl::tools {
namespace {

namespace fa = fl::analysis;

struct RegimeArgs {
  double diameter = 0.0;
  std::string rpm;
  double dv = 0.0;
  double sphericity = 1.0;
  std::string band = "0.5,2";
  double gravity = 9.81;
  bool fill_below = false;
  std::string out;
};

void run_regime(const RegimeArgs& a) {
  fa::DrumInput in;
  in.diameter = a.diameter;
  in.d_v = a.dv;
  in.sphericity = a.sphericity;
  in.gravity = a.gravity;
  in.fill_below_0_1 = a.fill_below;
  const auto band = parse_list(a.band, "--band");
  if (band.size() != 2) throw InputError(kCmdLine, 0, "--band", "expected LO,HI (multiples of omega_c)", a.band);
  in.band_lo = band[0];
  in.band_hi = band[1];
  try {
    in.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(kCmdLine, 0, "regime", e.what());
  }
  const auto rpms = parse_list(a.rpm, "--rpm");
  for (double r : rpms) {
    if (!(r > 0.0)) throw InputError(kCmdLine, 0, "--rpm", "rotating speeds must be > 0", fmt::format("{}", r));
  }
  Output out(a.out);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "rpm,omega_rad_s,Fr,Fr_mellmann,Fr_c,Fr_c_mellmann,omega_c_rad_s,rpm_c,band_lo_rpm,band_hi_rpm,"
                 "regime,mellmann,mellmann_ranges\n");
  for (double r : rpms) {
    const auto c = fa::classify_drum(fa::rpm_to_rad_s(r), in);
    for (double v : {r, c.omega, c.froude, c.froude_mellmann, c.froude_c, c.froude_c_mellmann, c.omega_c, c.rpm_c,
                     fa::rad_s_to_rpm(c.band_lo), fa::rad_s_to_rpm(c.band_hi)}) {
      put(b, v);
      sep(b);
    }
    std::string ranges;
    for (auto m : c.mellmann_candidates) ranges += (ranges.empty() ? "" : "|") + std::string(fa::to_string(m));
    fmt::format_to(std::back_inserter(b), "{},{},{}\n", fa::to_string(c.transition), fa::to_string(c.mellmann), ranges);
  }
  out.write(b);
  out.commit();
}

}  // namespace

void register_regime(CLI::App& app) {
  auto a = std::make_shared<RegimeArgs>();
  auto* c = app.add_subcommand(
      "regime",
      "Rotating drum: Fr (eq. 15) and Mellmann's Fr^2, critical Fr_c and omega_c (eqs. 17-18), the rolling/"
      "transitional/cascading state and Mellmann's regime per rotating speed");
  c->add_option("--drum-diameter", a->diameter, "[m] drum inner diameter D")->required();
  c->add_option("--rpm", a->rpm, "Rotating speeds [rpm], e.g. 1,10,60")->required();
  c->add_option("--dv", a->dv, "[m] volume-equivalent particle diameter d_v")->required();
  c->add_option("--sphericity", a->sphericity, "Particle sphericity phi in (0, 1] (default 1)");
  c->add_option("--band", a->band, "Transitional band around omega_c as LO,HI multiples (default 0.5,2)");
  c->add_option("--gravity", a->gravity, "[m/s^2] (default 9.81)");
  c->add_flag("--fill-below-0.1", a->fill_below, "Fill degree below 0.1: allows Mellmann's slipping regime");
  c->add_option("--out", a->out, "Output CSV (default: stdout)");
  c->footer(
      "CSV columns (units): rpm [rpm], omega_rad_s [rad/s], Fr, Fr_mellmann, Fr_c, Fr_c_mellmann [1], omega_c_rad_s "
      "[rad/s], rpm_c, band_lo_rpm, band_hi_rpm [rpm], regime, mellmann [name], mellmann_ranges [text: Fr_M "
      "ranges]. doc/analysis.md\n");
  c->callback([a] { run_regime(*a); });
}

}  // namespace fl::tools
