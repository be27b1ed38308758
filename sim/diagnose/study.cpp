#include "sim/diagnose/study.hpp"

#include "analysis/diagnose/drum_observables.hpp"
#include "analysis/io/error.hpp"
#include "analysis/kpi/drum_run.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/record.hpp"
#include "sim/campaign/task.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <variant>

namespace fl::sim::diagnose {

namespace fs = std::filesystem;

namespace {

/// A model the loop runs: the base, one sampled value of a cause, or the extended model.
struct Variant {
  std::string name;
  std::string overlay;  ///< setup keys over the base model
  std::map<std::string, double> factors;
};

Variant cause_variant(const std::string& name, const Cause& c, double value, const Setup& base) {
  return {name, cause_overlay(c, value, base), {{c.parameter, value}}};
}

std::string short_name(const std::string& full) { return full.substr(0, full.find('@')); }

std::vector<std::string> observable_names(SetupKind kind) { return campaign::kpi_names(kind); }

/// In the default fit set: every KPI of the ledge and the incline; the drum's observables marked
/// `fit` (drum_observables.hpp).
bool fits_by_default(SetupKind kind, const std::string& name) {
  if (kind != SetupKind::Drum) return true;
  const auto* info = fl::diagnose::find_observable(name);
  return info != nullptr && info->fit;
}

/// Where a drum run's frames start, after its rotation start: the start-up rule unless given.
double drum_skip(const Setup& s, const StudyOptions& o) {
  if (o.skip) return *o.skip;
  const auto* d = std::get_if<dem::DrumParams>(&s.params);
  if (d == nullptr) return 0.0;
  const std::optional<double> steady = kpi::steady_from(to_toml(s), "diagnose");
  return steady ? std::max(0.0, *steady - d->rotation_start()) : 0.0;
}

std::vector<campaign::Task> tasks_for(const Setup& base, const MeasuredSet& m, const Variant& v, std::size_t reps,
                                      const StudyOptions& o) {
  const auto seed0 = static_cast<std::uint64_t>(setup_value(base, "protocol.seed"));
  std::vector<campaign::Task> out;
  for (const Condition& c : m.conditions) {
    for (std::size_t r = 0; r < reps; ++r) {
      const std::uint64_t seed = seed0 + r;
      const std::string overlay = c.overlay + v.overlay + fmt::format("protocol.seed = {}\n", seed);
      const Setup s = read_setup(overlay, "diagnose model " + v.name + " at " + c.name, base);
      campaign::Task t;
      t.id = fmt::format("{}-{}-s{}", v.name, c.name, seed);
      t.case_name = v.name + "@" + c.name;
      t.setup_toml = to_toml(s);
      t.factors = v.factors;
      t.seed = seed;
      t.kpis = observable_names(base.kind());
      t.frame_interval = o.frame_interval;
      t.skip = drum_skip(s, o);
      out.push_back(std::move(t));
    }
  }
  return out;
}

/// With --no-run: every task must be in the directory (the same task) with its record; nothing written.
void require_records(const StudyOptions& o, const std::vector<campaign::Task>& tasks) {
  const std::vector<std::string> unprepared = campaign::check_prepared(o.dir, tasks);
  std::size_t missing = 0;
  std::string first;
  for (const campaign::Task& t : tasks) {
    const bool in_dir = std::find(unprepared.begin(), unprepared.end(), t.id) == unprepared.end();
    if ((!in_dir || !campaign::read_record(o.dir / "runs" / t.id)) && missing++ == 0) first = t.id;
  }
  if (missing > 0)
    throw std::runtime_error(
        fmt::format("diagnose --no-run: {} of {} runs have no record in {} (the first: {}); run "
                    "without --no-run to make them",
                    missing, tasks.size(), o.dir.string(), first));
}

void run_all(const StudyOptions& o, const std::vector<campaign::Task>& tasks) {
  if (o.no_run) return require_records(o, tasks);
  campaign::prepare(o.dir, tasks);
  const campaign::RunnerResult r = campaign::run_campaign(o.dir, o.runner);
  if (r.interrupted || r.pending > 0)
    throw std::runtime_error(
        fmt::format("diagnose: stopped with {} runs pending; run the same command again to resume", r.pending));
}

/// The base model's runs must all have KPIs: every residual is taken against them.
void require_done(const StudyOptions& o, const std::vector<campaign::Task>& tasks) {
  for (const campaign::Task& t : tasks) {
    const auto rec = campaign::read_record(o.dir / "runs" / t.id);
    if (!rec || rec->status != "done")
      throw std::runtime_error(fmt::format("diagnose: run {} failed: {} (records in {}; --retry-failed runs it again)",
                                           t.id, rec ? rec->error : "no record", o.dir.string()));
  }
}

/// The failed runs of one model: nullopt when every run has its KPIs.
std::optional<FailedModel> failures(const StudyOptions& o, const std::vector<campaign::Task>& tasks,
                                    const std::string& cause, double value) {
  FailedModel f{cause, value, 0, tasks.size(), "", false};
  for (const campaign::Task& t : tasks) {
    const auto rec = campaign::read_record(o.dir / "runs" / t.id);
    if (rec && rec->status == "done") continue;
    if (f.failed++ == 0) f.error = rec ? rec->error : "no record";
  }
  return f.failed > 0 ? std::optional<FailedModel>(f) : std::nullopt;
}

/// The estimates of a variant's runs, observables named "NAME@CONDITION".
Estimates collect(const StudyOptions& o, const std::vector<campaign::Task>& tasks) {
  std::map<std::string, std::vector<std::map<std::string, double>>> by_condition;
  for (const campaign::Task& t : tasks) {
    const auto rec = campaign::read_record(o.dir / "runs" / t.id);
    if (rec && rec->status == "done") by_condition[t.case_name.substr(t.case_name.find('@') + 1)].push_back(rec->kpis);
  }
  Estimates out;
  for (const auto& [condition, reps] : by_condition)
    for (const auto& [name, e] : fl::diagnose::estimates(reps)) out[name + "@" + condition] = e;
  return out;
}

/// Measured observables in report order: per condition, the kind's observables in their order.
std::vector<std::string> report_order(const MeasuredSet& m, SetupKind kind) {
  std::vector<std::string> order;
  for (const Condition& c : m.conditions)
    for (const std::string& n : observable_names(kind))
      if (m.estimates.count(n + "@" + c.name) != 0) order.push_back(n + "@" + c.name);
  return order;
}

Gain gain_over(const std::vector<Residual>& before, const std::vector<Residual>& after,
               const std::vector<std::string>& names) {
  Gain g;
  g.n = names.size();
  g.chi2_before = fl::diagnose::chi2(before, names);
  g.chi2_after = fl::diagnose::chi2(after, names);
  return g;
}

struct Stage1 {
  std::vector<campaign::Task> base;
  std::vector<FailedModel> invalid;  ///< sampled values the setup refuses (a slice narrower than two diameters)
  std::vector<std::pair<Cause, std::vector<std::pair<double, std::vector<campaign::Task>>>>> causes;
  [[nodiscard]] std::vector<campaign::Task> all() const {
    std::vector<campaign::Task> out = base;
    for (const auto& [c, values] : causes)
      for (const auto& [v, ts] : values) out.insert(out.end(), ts.begin(), ts.end());
    return out;
  }
};

Stage1 sensitivity_tasks(const Setup& base, const MeasuredSet& m, const std::vector<Cause>& causes,
                         const StudyOptions& o) {
  Stage1 s;
  s.base = tasks_for(base, m, Variant{"base", "", {}}, o.repetitions, o);
  for (const Cause& c : causes) {
    std::vector<std::pair<double, std::vector<campaign::Task>>> values;
    const std::vector<double> samples = sample_values(c, base, o.levels);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Variant v = cause_variant(fmt::format("{}-{}", c.name, k + 1), c, samples[k], base);
      try {
        values.emplace_back(samples[k], tasks_for(base, m, v, o.repetitions, o));
      } catch (const InputError& e) {  // not a model the setup can run: no runs, listed in the report
        const std::size_t runs = o.repetitions * m.conditions.size();
        s.invalid.push_back({c.name, samples[k], runs, runs, fmt::format("invalid setup: {}", e.what()), false});
      }
    }
    s.causes.emplace_back(c, std::move(values));
  }
  return s;
}

std::vector<fl::diagnose::CauseResponse> responses_of(const Stage1& s1, const Estimates& at_base, const Setup& base,
                                                      const StudyOptions& o, std::vector<FailedModel>& failed) {
  std::vector<fl::diagnose::CauseResponse> out;
  for (const auto& [c, values] : s1.causes) {
    fl::diagnose::CauseResponse r;
    r.cause = c.name;
    r.parameter = c.parameter;
    r.base_value = cause_value(c, base);
    r.discrete = c.discrete();
    r.values.push_back(r.base_value);
    r.at.push_back(at_base);
    for (const auto& [v, ts] : values) {
      const auto f = failures(o, ts, c.name, v);
      if (f) failed.push_back(*f);
      if (f && f->failed == f->runs) continue;  // no KPI at this value: the response spans the others
      r.values.push_back(v);
      r.at.push_back(collect(o, ts));
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// The simulated CIs from the run-to-run scatter pooled over the base model and every sampled
/// value of every cause (their runs scatter alike): steadier than each model's own few runs.
void pool(Diagnosis& d, std::vector<fl::diagnose::CauseResponse>& responses) {
  std::vector<const Estimates*> models;
  for (const auto& r : responses)
    for (const Estimates& e : r.at) models.push_back(&e);
  d.pooled = fl::diagnose::pooled_sd(models);
  for (auto& r : responses)
    for (Estimates& e : r.at) e = fl::diagnose::with_pooled_ci(e, d.pooled);
  d.base = responses.front().at.front();
}

void split_fit(Diagnosis& d, const StudyOptions& o) {
  for (const Residual& r : d.before) {
    const std::string n = short_name(r.name);
    const bool fit =
        o.fit.empty() ? fits_by_default(d.kind, n) : std::find(o.fit.begin(), o.fit.end(), n) != o.fit.end();
    (fit ? d.fit_names : d.held_out_names).push_back(r.name);
  }
}

/// The secondary calibration of the top cause: run the extended model at the fitted value, add
/// those runs to the cause's response, fit again on the fit set, until the value moves less than
/// 1 % of the sampled range or after `fit_iterations` models. The extended model is the one of
/// those runs with the smallest chi² on the fit set.
void extend(Diagnosis& d, const Setup& base, fl::diagnose::CauseResponse response, double value, const StudyOptions& o,
            std::vector<campaign::Task>& all) {
  const Cause& cause =
      *std::find_if(d.causes.begin(), d.causes.end(), [&](const Cause& c) { return c.name == response.cause; });
  const auto [lo, hi] = std::minmax_element(response.values.begin(), response.values.end());
  const double tolerance = 0.01 * (*hi - *lo);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t it = 0; it < std::max<std::size_t>(o.fit_iterations, 1); ++it) {
    const std::string name =
        fmt::format("fit-{}-{:08x}", cause.name, sim::fnv1a64(cause_overlay(cause, value, base)) >> 32);
    const auto tasks = tasks_for(base, d.measured, cause_variant(name, cause, value, base), o.fit_repetitions, o);
    all.insert(all.end(), tasks.begin(), tasks.end());
    run_all(o, all);
    if (const auto f = failures(o, tasks, cause.name, value)) {
      d.failed.push_back(*f);
      d.failed.back().extension = true;
      if (f->failed == f->runs) {  // no KPI at the fitted value: the secondary calibration ends here
        d.fit_path.emplace_back(value, std::numeric_limits<double>::infinity());
        break;
      }
    }
    const Estimates model = fl::diagnose::with_pooled_ci(collect(o, tasks), d.pooled);
    const auto after = fl::diagnose::residuals(d.measured.estimates, model, report_order(d.measured, d.kind));
    const double chi2_fit = fl::diagnose::chi2(after, d.fit_names);
    d.fit_path.emplace_back(value, chi2_fit);
    if (chi2_fit < best) {
      best = chi2_fit;
      d.extended_value = value;
      d.extended = model;
    }
    if (std::find(response.values.begin(), response.values.end(), value) == response.values.end()) {
      response.values.push_back(value);
      response.at.push_back(model);
    }
    const double next = fl::diagnose::attribute(d.before, {response}, d.fit_names).front().fit_estimate;
    if (std::abs(next - value) <= tolerance) break;
    value = next;
  }
}

}  // namespace

bool Gain::beyond_noise() const { return chi2_before - chi2_after > 2.0 * std::sqrt(2.0 * static_cast<double>(n)); }

Diagnosis diagnose(const Setup& base, const std::string& base_file, const MeasuredSet& measured,
                   const StudyOptions& o) {
  if (o.repetitions < 2 || o.fit_repetitions < 2)
    throw InputError("", 0, "--repetitions", "must be at least 2 (a CI needs two runs)");
  Diagnosis d;
  d.base_file = base_file;
  d.kind = base.kind();
  d.measured = measured;
  d.causes = select_causes(base.kind(), o.causes);
  if (o.causes.empty())  // all of the kind: leave out those the base model has no range for (no periodic slice)
    d.causes.erase(
        std::remove_if(d.causes.begin(), d.causes.end(),
                       [&](const Cause& c) { return c.relative && !(setup_value(base, c.parameter) > 0.0); }),
        d.causes.end());
  const Stage1 s1 = sensitivity_tasks(base, measured, d.causes, o);
  d.failed = s1.invalid;
  std::vector<campaign::Task> all = s1.all();
  run_all(o, all);
  require_done(o, s1.base);
  std::vector<fl::diagnose::CauseResponse> responses = responses_of(s1, collect(o, s1.base), base, o, d.failed);
  pool(d, responses);
  const std::vector<std::string> order = report_order(measured, d.kind);
  d.before = fl::diagnose::residuals(measured.estimates, d.base, order, &d.unscaled);
  if (d.before.empty()) throw InputError(base_file, 0, "measured", "no measured observable is also simulated");
  split_fit(d, o);
  d.ranking = fl::diagnose::attribute(d.before, responses, d.fit_names);
  d.runs = all.size();
  if (d.ranking.front().score <= 0.0) return d;
  const auto top = std::find_if(responses.begin(), responses.end(), [&](const fl::diagnose::CauseResponse& r) {
    return r.cause == d.ranking.front().cause;
  });
  extend(d, base, *top, d.ranking.front().fit_estimate, o, all);
  d.runs = all.size();
  if (!d.extended_value) return d;  // every extended model failed: Diagnosis::failed says why
  d.after = fl::diagnose::residuals(measured.estimates, d.extended, order);
  d.fit_gain = gain_over(d.before, d.after, d.fit_names);
  d.held_out_gain = gain_over(d.before, d.after, d.held_out_names);
  return d;
}

}  // namespace fl::sim::diagnose
