#include "sim/campaign/screening.hpp"

#include "analysis/io/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace fl::sim::campaign {

namespace cal = fl::calibration;

namespace {

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

/// The design row (index into c.points) of a record's factor values.
std::size_t row_of(const Campaign& c, const Record& r) {
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const bool match = std::all_of(c.points[k].begin(), c.points[k].end(), [&](const auto& fv) {
      return r.factors.count(fv.first) && same(r.factors.at(fv.first), fv.second);
    });
    if (match && r.factors.size() == c.points[k].size()) return k;
  }
  throw InputError(c.source, 0, "factors", "the record's factor values are none of the design's points", r.run_id);
}

/// Every column of the 8-run matrix: the factors' (named after them) then the unassigned ones.
std::vector<std::pair<std::size_t, cal::Contrast>> contrasts_of(const Campaign& c) {
  std::vector<std::size_t> cols = c.design.columns;
  if (cols.empty())
    for (std::size_t k = 0; k < c.design.factors.size(); ++k) cols.push_back(k);
  const auto m = plackett_burman8();
  const auto column = [&](std::size_t j) {
    std::vector<int> s(m.size());
    std::transform(m.begin(), m.end(), s.begin(), [&](const auto& row) { return row[j]; });
    return s;
  };
  std::vector<std::pair<std::size_t, cal::Contrast>> out;
  for (std::size_t k = 0; k < cols.size(); ++k)
    out.push_back({cols[k], {c.design.factors[k].name, column(cols[k]), true}});
  for (std::size_t j = 0; j < m[0].size(); ++j)
    if (std::find(cols.begin(), cols.end(), j) == cols.end())
      out.push_back({j, {fmt::format("(column {})", j), column(j), false}});
  return out;
}

Screening screen_one(const std::string& case_name, const std::string& kpi, const Campaign& c,
                     const std::vector<Record>& records, double alpha) {
  Screening s{case_name, kpi, {}, std::nullopt, 0, ""};
  std::vector<std::vector<double>> responses(c.points.size());
  for (const auto& r : records)
    if (r.case_name == case_name && r.status == "done" && r.kpis.count(kpi) && std::isfinite(r.kpis.at(kpi)))
      responses[row_of(c, r)].push_back(r.kpis.at(kpi));
  s.runs = static_cast<std::size_t>(
      std::count_if(responses.begin(), responses.end(), [](const auto& v) { return !v.empty(); }));
  std::vector<cal::Contrast> contrasts;
  for (auto& [col, con] : contrasts_of(c)) {
    s.columns.push_back(col);
    contrasts.push_back(std::move(con));
  }
  try {
    s.effects = cal::main_effects(contrasts, responses, alpha);
  } catch (const std::invalid_argument& e) {
    s.note = e.what();
  }
  return s;
}

std::string csv_word(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

const char* method_name(cal::Significance m) { return m == cal::Significance::PooledT ? "t" : "lenth"; }

/// A name as markdown table text: no line break, no column bar.
std::string md_cell(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](char ch) { return ch == '\n' || ch == '\r' || ch == '|'; }, ' ');
  return s;
}

}  // namespace

std::vector<Screening> screen(const Campaign& c, const std::vector<Record>& records, double alpha) {
  if (c.design.kind != DesignKind::PlackettBurman)
    throw InputError(c.source, c.design.line, "design.kind", "main effects need a plackett_burman design",
                     std::string(to_string(c.design.kind)));
  std::vector<std::string> cases;
  std::map<std::string, std::set<std::string>> kpis;
  for (const auto& r : records) {
    if (std::find(cases.begin(), cases.end(), r.case_name) == cases.end()) cases.push_back(r.case_name);
    for (const auto& [k, v] : r.kpis) kpis[r.case_name].insert(k);
  }
  std::vector<Screening> out;
  for (const auto& cs : cases)
    for (const auto& k : kpis[cs])
      out.push_back(screen_one(cs, k, c, records, alpha));  // cppcheck-suppress useStlAlgorithm
  return out;
}

std::string main_effects_csv(const std::vector<Screening>& s) {
  std::string out = "case,kpi,factor,column,assigned,effect,n_plus,n_minus,method,se,dof,t,p,threshold,significant\n";
  for (const auto& x : s) {
    if (!x.effects) continue;
    const auto& m = *x.effects;
    for (std::size_t k = 0; k < m.effects.size(); ++k) {
      const auto& e = m.effects[k];
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_word(x.case_name), csv_word(x.kpi),
                         csv_word(e.name), x.columns[k], e.assigned ? 1 : 0, e.effect, e.n_plus, e.n_minus,
                         method_name(m.method), e.se, m.dof, e.t, e.p, e.threshold, e.significant ? 1 : 0);
    }
  }
  return out;
}

std::string screening_markdown(const std::vector<Screening>& s) {
  std::string out = "## Main effects (Plackett–Burman)\n\n";
  out +=
      "The main effect of a column is the mean of the KPI over the observations (runs and repetitions) at level +1 "
      "minus the mean at level -1. Significance (two-sided, alpha as given): with repetitions, a Student t test of "
      "the effect with the runs' pooled within-run variance s_p^2 (se = s_p sqrt(1/n+ + 1/n-), sum (n_r - 1) "
      "degrees of freedom); without, Lenth's pseudo standard error of all contrasts, assigned or not (Lenth 1989, "
      "Technometrics 31(4)): PSE = 1.5 median{|c| : |c| < 2.5 s0}, s0 = 1.5 median |c|, margin of error "
      "ME = t_{1-alpha/2, m/3} PSE, simultaneous margin SME = t_{gamma, m/3} PSE, gamma = (1 + (1-alpha)^(1/m))/2.\n";
  for (const auto& x : s) {
    out += fmt::format("\n### {} {}\n\n", md_cell(x.case_name), md_cell(x.kpi));
    if (!x.effects) {
      out += fmt::format("No effects: {} ({} runs with an observation).\n", x.note, x.runs);
      continue;
    }
    const auto& m = *x.effects;
    out += m.method == cal::Significance::PooledT
               ? fmt::format("{} observations in {} runs; pooled t test: s_p = {:.4g}, {} degrees of freedom.\n\n",
                             m.observations, x.runs, m.sd, m.dof)
               : fmt::format(
                     "{} observations in {} runs; Lenth: PSE = {:.4g}, d = {:.4g}, ME = {:.4g}, "
                     "SME = {:.4g}.\n\n",
                     m.observations, x.runs, m.sd, m.dof, m.effects.front().threshold, m.sme);
    out += "| factor | column | effect | t | p | significant |\n|---|---|---|---|---|---|\n";
    std::vector<const cal::Effect*> order(m.effects.size());
    std::transform(m.effects.begin(), m.effects.end(), order.begin(), [](const cal::Effect& e) { return &e; });
    std::stable_sort(order.begin(), order.end(),
                     [](const auto* a, const auto* b) { return std::abs(a->effect) > std::abs(b->effect); });
    for (const auto* e : order) {
      const auto col = x.columns[static_cast<std::size_t>(e - m.effects.data())];
      out += fmt::format("| {} | {} | {:.4g} | {:.3g} | {:.3g} | {} |\n", md_cell(e->name), col, e->effect, e->t, e->p,
                         e->significant ? "yes" : "no");
    }
  }
  return out;
}

}  // namespace fl::sim::campaign
