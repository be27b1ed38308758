#include "sim/diagnose/report.hpp"

#include "analysis/kpi/plot.hpp"
#include "sim/campaign/json_file.hpp"
#include "sim/campaign/plot_files.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cctype>
#include <cmath>
#include <fstream>

namespace fl::sim::diagnose {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json ci_json(const kpi::MeanCI& e) {
  return {{"mean", finite(e.mean)}, {"ci95", e.half_width ? finite(*e.half_width) : json(nullptr)}, {"n", e.n}};
}

json residuals_json(const std::vector<Residual>& rs) {
  json a = json::array();
  for (const Residual& r : rs)
    a.push_back({{"name", r.name},
                 {"measured", ci_json(r.measured)},
                 {"simulated", ci_json(r.simulated)},
                 {"residual", finite(r.residual)},
                 {"combined_ci", finite(r.combined_ci)},
                 {"z", finite(r.z)},
                 {"flagged", r.flagged()}});
  return a;
}

json gain_json(const Gain& g) {
  return {{"observables", g.n},
          {"chi2_before", g.chi2_before},
          {"chi2_after", g.chi2_after},
          {"gain", finite(g.gain())},
          {"beyond_noise", g.beyond_noise()}};
}

std::string ci_text(const kpi::MeanCI& e) {
  return e.half_width ? fmt::format("{:.4g} ± {:.2g}", e.mean, *e.half_width) : fmt::format("{:.4g}", e.mean);
}

std::string residual_table(const std::vector<Residual>& rs) {
  std::string s =
      "| observable | measured | simulated | residual | combined CI | z | |\n|---|---|---|---|---|---|---|\n";
  for (const Residual& r : rs)
    s += fmt::format("| {} | {} | {} | {:+.3g} | {:.3g} | {:+.2f} | {} |\n", r.name, ci_text(r.measured),
                     ci_text(r.simulated), r.residual, r.combined_ci, r.z, r.flagged() ? "**outside**" : "inside");
  return s;
}

std::string list_or_none(const std::vector<std::string>& v) {
  return v.empty() ? "none" : fmt::format("{}", fmt::join(v, ", "));
}

/// A parameter value as the report shows it: a number, or a discrete cause's choice.
std::string value_text(const Diagnosis& d, const std::string& cause, double v) {
  for (const Cause& c : d.causes)
    if (c.name == cause && c.discrete()) return c.choices.at(static_cast<std::size_t>(v));
  return fmt::format("{:.4g}", v);
}

std::string ranking_table(const Diagnosis& d) {
  std::string s =
      "| rank | cause | parameter | base | estimate | fit estimate | score | explains | leaves | breaks |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  int rank = 1;
  for (const Attribution& a : d.ranking)
    s += fmt::format("| {} | `{}` | {} | {} | {} | {} | {:.3f} | {} | {} | {} |\n", rank++, a.cause, a.parameter,
                     value_text(d, a.cause, a.base_value), value_text(d, a.cause, a.estimate),
                     value_text(d, a.cause, a.fit_estimate), a.score, list_or_none(a.explains), list_or_none(a.leaves),
                     list_or_none(a.breaks));
  return s;
}

json failed_json(const Diagnosis& d) {
  json out = json::array();
  for (const FailedModel& f : d.failed)
    out.push_back({{"cause", f.cause},
                   {"value", f.value},
                   {"failed", f.failed},
                   {"runs", f.runs},
                   {"error", f.error},
                   {"extension", f.extension}});
  return out;
}

/// The models whose runs failed: what the cause does there is itself a finding (no heap forms).
std::string failed_table(const Diagnosis& d) {
  if (d.failed.empty()) return "";
  std::string s =
      "\n## Models without KPIs\n\nRuns that ended without their KPIs; a value none of whose runs "
      "gave KPIs is left out of its cause's response.\n\n| cause | value | model | failed runs | error |\n"
      "| --- | --- | --- | --- | --- |\n";
  for (const FailedModel& f : d.failed)
    s += fmt::format("| {} | {} | {} | {} of {} | {} |\n", f.cause, value_text(d, f.cause, f.value),
                     f.extension ? "extended" : "sensitivity", f.failed, f.runs, f.error);
  return s;
}

std::string gain_line(const char* what, const Gain& g) {
  if (g.n == 0) return fmt::format("- {}: no observable in this set.\n", what);
  return fmt::format("- {} ({} observables): chi² {:.3g} → {:.3g}, gain {:.1f} % — {}.\n", what, g.n, g.chi2_before,
                     g.chi2_after, 100.0 * g.gain(),
                     g.beyond_noise() ? "beyond the noise" : "within the noise (less than 2·sqrt(2n) of chi²)");
}

/// An observable name as a datablock word: anything but letters, digits and _@.+- becomes '_'
/// (names from a measured file reach the script only this way).
std::string plot_label(std::string name) {
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '@' || c == '.' || c == '+' || c == '-'))
      c = '_';
  return name;
}

}  // namespace

json report_json(const Diagnosis& d) {
  json causes = json::array();
  int rank = 1;
  for (const Attribution& a : d.ranking)
    causes.push_back({{"rank", rank++},
                      {"name", a.cause},
                      {"parameter", a.parameter},
                      {"base_value", a.base_value},
                      {"estimate", a.estimate},
                      {"fit_estimate", a.fit_estimate},
                      {"score", a.score},
                      {"chi2_predicted", a.chi2_predicted},
                      {"explains", a.explains},
                      {"leaves", a.leaves},
                      {"breaks", a.breaks}});
  json conditions = json::array();
  for (const Condition& c : d.measured.conditions) conditions.push_back(c.name);
  json j = {{"base_model", d.base_file},
            {"setup", std::string(to_string(d.kind))},
            {"measured", d.measured.sources},
            {"conditions", conditions},
            {"runs", d.runs},
            {"residuals_before", residuals_json(d.before)},
            {"not_compared", d.unscaled},
            {"fit_observables", d.fit_names},
            {"held_out_observables", d.held_out_names},
            {"causes", causes},
            {"failed_models", failed_json(d)},
            {"indistinguishable", fl::diagnose::indistinguishable(d.ranking)}};
  if (d.extended_value) {
    const Attribution& top = d.ranking.front();
    json path = json::array();
    for (const auto& [value, chi2] : d.fit_path) path.push_back({{"value", value}, {"chi2_fit", chi2}});
    j["extension"] = {
        {"cause", top.cause}, {"parameter", top.parameter}, {"value", *d.extended_value}, {"models", path}};
    j["residuals_after"] = residuals_json(d.after);
    j["gain"] = {{"fit", gain_json(d.fit_gain)}, {"held_out", gain_json(d.held_out_gain)}};
  } else {
    j["extension"] = nullptr;
  }
  return j;
}

std::string report_markdown(const Diagnosis& d) {
  std::string s = "# flowlayer diagnose\n\n";
  s += fmt::format("Base model `{}` ({}), measured data: {}. Conditions: ", d.base_file, to_string(d.kind),
                   fmt::join(d.measured.sources, ", "));
  for (const Condition& c : d.measured.conditions) s += c.name + " ";
  s += fmt::format("\n\n{} runs (base model, sensitivity runs of {} causes, extended model).\n\n", d.runs,
                   d.causes.size());
  s += "## What the simulation gets wrong\n\nResiduals (measured − simulated) in units of the combined 95 % CI, "
       "z = residual / sqrt(ci_measured² + ci_simulated²); |z| > 1 is outside.\n\n";
  s += residual_table(d.before);
  if (!d.unscaled.empty())
    s += fmt::format("\nNot compared (no CI on either side): {}.\n", fmt::join(d.unscaled, ", "));
  s += "\n## Causes, ranked\n\nScore: the fraction of the residuals' chi² that the cause removes at its best "
       "parameter value (predicted from its sensitivity runs).\n\n";
  s += ranking_table(d);
  if (const auto tied = fl::diagnose::indistinguishable(d.ranking); tied.size() > 1)
    s += fmt::format(
        "\n**The observables do not tell these causes apart**: {} (each leaves a chi² within 1 of the "
        "top cause's). The extension below takes the first; naming one needs more observables "
        "(conditions, fields).\n",
        fmt::join(tied, ", "));
  s += failed_table(d);
  if (!d.extended_value && !d.fit_path.empty())
    return s + "\nThe extended model gave no KPIs (above): no gain can be stated.\n";
  if (!d.extended_value) return s + "\nNo cause explains any part of the residuals: no extension was run.\n";
  const Attribution& top = d.ranking.front();
  s += fmt::format("\n## Extended model\n\n`{}`: {} = {} (base {}), fitted on {}; held out: {}.\n\n", top.cause,
                   top.parameter, value_text(d, top.cause, *d.extended_value), value_text(d, top.cause, top.base_value),
                   list_or_none(d.fit_names), list_or_none(d.held_out_names));
  s += "Secondary calibration, each extended model run (value → chi² of the fit set):";
  for (const auto& [value, chi2] : d.fit_path) s += fmt::format(" {} → {:.3g};", value_text(d, top.cause, value), chi2);
  s += "\n\n" + residual_table(d.after);
  s += "\n## Gain\n\n" + gain_line("fit set", d.fit_gain) + gain_line("held out", d.held_out_gain);
  return s;
}

std::string residual_plot_body(const Diagnosis& d) {
  std::string s = "set title 'flowlayer diagnose: residuals in units of the combined 95 % CI' noenhanced\n";
  s += "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.7 border -1\n";
  s += "set ylabel 'z = (measured - simulated) / combined CI' noenhanced\nset xtics rotate by -45 noenhanced\n";
  s += "set grid ytics\nset key top right noenhanced\n";
  s += "$z << EOD\n";
  for (const Residual& r : d.before) {
    double after = std::nan("");
    for (const Residual& a : d.after)
      if (a.name == r.name) after = a.z;
    s += fmt::format("{} {:.6g} {}\n", plot_label(r.name), r.z,
                     std::isfinite(after) ? fmt::format("{:.6g}", after) : "NaN");
  }
  s += "EOD\n";
  s += "plot $z using 2:xtic(1) title 'base model', '' using 3 title 'extended model', 1 with lines dt 2 lc 'black' "
       "title '|z| = 1', -1 with lines dt 2 lc 'black' notitle\n";
  return s;
}

std::vector<fs::path> write_report(const Diagnosis& d, const fs::path& out) {
  fs::create_directories(out);
  std::vector<fs::path> files = {out / "report.json", out / "report.md"};
  std::string md = report_markdown(d);
  std::vector<fs::path> plots;
  if (kpi::find_gnuplot()) {
    for (const fs::path& image :
         campaign::render_images(residual_plot_body(d), out, "residuals", campaign::kReportFormats, 1200, 700))
      plots.insert(plots.end(), {image, fs::path(image.string() + ".gp")});
    md += "\n![residuals before and after](residuals.png)\n";
  } else {
    md += "\n(gnuplot not installed: no residual plot; Debian package gnuplot-nox.)\n";
  }
  campaign::write_text_atomic(files[0], report_json(d).dump(2) + "\n");
  campaign::write_text_atomic(files[1], md);
  files.insert(files.end(), plots.begin(), plots.end());
  return files;
}

}  // namespace fl::sim::diagnose
