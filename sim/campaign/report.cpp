#include "sim/campaign/report.hpp"

#include "analysis/kpi/stats.hpp"
#include "sim/campaign/runner.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace fl::sim::campaign {

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

template <class Get>
std::set<std::string> keys(const std::vector<Record>& records, Get get) {
  std::set<std::string> out;
  for (const auto& r : records)
    for (const auto& [k, v] : get(r)) out.insert(k);
  return out;
}

std::string csv_word(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::vector<Record> load_records(const std::filesystem::path& dir, std::size_t* missing) {
  std::vector<Record> out;
  std::size_t none = 0;
  for (const auto& id : run_ids(dir)) {
    if (auto r = read_record(dir / "runs" / id)) {
      out.push_back(std::move(*r));
    } else {
      ++none;
    }
  }
  if (missing != nullptr) *missing = none;
  return out;
}

std::string runs_csv(const std::vector<Record>& records) {
  const auto factors = keys(records, [](const Record& r) { return r.factors; });
  const auto kpis = keys(records, [](const Record& r) { return r.kpis; });
  std::string s = "run_id,case,status";
  for (const auto& f : factors) s += "," + csv_word(f);
  s += ",seed";
  for (const auto& k : kpis) s += "," + csv_word(k);
  s += "\n";
  for (const auto& r : records) {
    s += csv_word(r.run_id) + "," + csv_word(r.case_name) + "," + r.status;
    for (const auto& f : factors) s += "," + (r.factors.count(f) ? num(r.factors.at(f)) : std::string());
    s += fmt::format(",{}", r.seed);
    for (const auto& k : kpis) s += "," + (r.kpis.count(k) ? num(r.kpis.at(k)) : std::string());
    s += "\n";
  }
  return s;
}

std::string summary_csv(const std::vector<Record>& records) {
  const auto factors = keys(records, [](const Record& r) { return r.factors; });
  const auto kpis = keys(records, [](const Record& r) { return r.kpis; });
  using Key = std::pair<std::string, std::vector<double>>;
  std::map<Key, std::map<std::string, std::vector<double>>> groups;
  std::map<Key, int> done;
  for (const auto& r : records) {
    if (r.status != "done") continue;
    Key key{r.case_name, {}};
    for (const auto& f : factors) key.second.push_back(r.factors.count(f) ? r.factors.at(f) : NAN);
    ++done[key];
    for (const auto& [k, v] : r.kpis)
      if (std::isfinite(v)) groups[key][k].push_back(v);  // an undefined KPI (NaN) is not averaged
  }
  std::string s = "case";
  for (const auto& f : factors) s += "," + csv_word(f);
  s += ",n";
  for (const auto& k : kpis) s += "," + csv_word(k) + "_mean," + csv_word(k) + "_ci95";
  s += "\n";
  for (const auto& [key, n] : done) {
    s += csv_word(key.first);
    for (const double v : key.second) s += "," + num(v);
    s += fmt::format(",{}", n);
    for (const auto& k : kpis) {
      const auto& v = groups[key][k];
      if (v.empty()) {
        s += ",,";
        continue;
      }
      const kpi::MeanCI m = kpi::mean_ci(v);
      s += "," + num(m.mean) + "," + (m.half_width ? num(*m.half_width) : std::string());
    }
    s += "\n";
  }
  return s;
}

}  // namespace fl::sim::campaign
