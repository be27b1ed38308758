// flowlayer — measured-data loader (see measured.hpp).
#include "analysis/kpi/measured.hpp"

#include "analysis/io/error.hpp"
#include "analysis/kpi/csv_table.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fl::kpi {

namespace {

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

std::string text_field(const toml::table& t, const std::string& key, const std::string& file, long line,
                       bool required) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) throw InputError(file, line, key, "missing in [[kpi]] entry");
    return {};
  }
  if (!n->is_string()) throw InputError(file, line_of(*n), key, "must be a string");
  return n->as_string()->get();
}

double number(const toml::node& n, const std::string& file, const std::string& key) {
  if (n.is_floating_point()) return n.as_floating_point()->get();
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  throw InputError(file, line_of(n), key, "must be a number");
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

MeasuredData load_measured(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open measured-data file");
  std::stringstream ss;
  ss << in.rdbuf();
  toml::table root;
  try {
    root = toml::parse(ss.str(), file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<long>(e.source().begin.line), "",
                     std::string("TOML syntax: ") + std::string(e.description()));
  }
  MeasuredData d;
  d.path = path;
  if (const toml::table* src = root["source"].as_table()) {
    for (const auto& [k, v] : *src) {
      if (v.is_string()) {
        d.source[std::string(k.str())] = v.as_string()->get();
      } else if (v.is_number()) {
        d.source[std::string(k.str())] = fmt::format("{}", number(v, file, std::string(k.str())));
      }
    }
  }
  const toml::node* kn = root.get("kpi");
  if (kn == nullptr) throw InputError(file, 0, "kpi", "no [[kpi]] entries");
  const toml::array* arr = kn->as_array();
  if (arr == nullptr) throw InputError(file, line_of(*kn), "kpi", "must be an array of tables ([[kpi]])");
  for (const toml::node& e : *arr) {
    const toml::table* t = e.as_table();
    if (t == nullptr) throw InputError(file, line_of(e), "kpi", "entry is not a table");
    MeasuredKpi k;
    k.line = line_of(e);
    k.setup = text_field(*t, "setup", file, k.line, true);
    k.name = text_field(*t, "name", file, k.line, true);
    k.condition = text_field(*t, "condition", file, k.line, false);
    k.unit = text_field(*t, "unit", file, k.line, true);
    const toml::node* mn = t->get("mean");
    if (mn == nullptr) throw InputError(file, k.line, "mean", "missing in [[kpi]] entry '" + k.name + "'");
    k.mean = number(*mn, file, "mean");
    if (!std::isfinite(k.mean)) throw InputError(file, line_of(*mn), "mean", "is not finite");
    if (const toml::node* cn = t->get("ci95")) {
      const double h = number(*cn, file, "ci95");
      if (!(h >= 0.0) || !std::isfinite(h)) {
        throw InputError(file, line_of(*cn), "ci95", "must be a finite half-width >= 0", fmt::format("{}", h));
      }
      k.ci95 = h;
    }
    for (const auto& [key, v] : *t) {
      const std::string name(key.str());
      if (name == "setup" || name == "name" || name == "condition" || name == "unit" || name == "mean" ||
          name == "ci95") {
        continue;
      }
      if (name == "uncertain") {
        if (!v.is_boolean()) throw InputError(file, line_of(v), name, "must be true or false");
        k.uncertain = v.as_boolean()->get();
      } else if (v.is_number()) {
        k.conditions[name] = number(v, file, name);
      } else if (v.is_string()) {
        k.attributes[name] = v.as_string()->get();
      } else {
        throw InputError(file, line_of(v), name, "must be a number or a string");
      }
    }
    d.kpis.push_back(std::move(k));
  }
  return d;
}

std::vector<const MeasuredKpi*> MeasuredData::find(const std::string& name,
                                                   const std::map<std::string, double>& where) const {
  std::vector<const MeasuredKpi*> out;
  for (const auto& k : kpis) {
    if (k.name != name) continue;
    bool ok = true;
    for (const auto& [key, value] : where) {
      const auto it = k.conditions.find(key);
      if (it == k.conditions.end() || !same(it->second, value)) {
        ok = false;
        break;
      }
    }
    if (ok) out.push_back(&k);
  }
  return out;
}

const MeasuredKpi& MeasuredData::get(const std::string& name, const std::map<std::string, double>& where) const {
  const auto m = find(name, where);
  std::string w;
  for (const auto& [k, v] : where) w += fmt::format("{}{} = {}", w.empty() ? "" : ", ", k, v);
  if (m.empty()) throw InputError(path.string(), 0, name, "no entry for this KPI" + (w.empty() ? "" : " with " + w));
  if (m.size() > 1) {
    throw InputError(path.string(), m[1]->line, name,
                     fmt::format("{} entries match{}; give more conditions", m.size(), w.empty() ? "" : " " + w));
  }
  return *m.front();
}

std::string MeasuredData::provenance() const {
  std::string s;
  for (const char* key : {"paper", "origin"}) {
    const auto it = source.find(key);
    if (it != source.end()) s += (s.empty() ? "" : "; ") + it->second;
  }
  return s;
}

Psd load_psd(const std::filesystem::path& path) {
  const CsvTable t = read_csv_table(path);
  Psd p;
  for (const auto& c : t.comments) {
    const auto pos = c.find("base_diameter_m");
    if (pos == std::string::npos) continue;
    const auto eq = c.find('=', pos);
    if (eq == std::string::npos) continue;
    p.base_diameter = parse_csv_number(c.substr(eq + 1), t.path, 0, "base_diameter_m");
  }
  const std::size_t cs = t.column("scale_factor");
  const std::size_t cm = t.column("mass_fraction_percent");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    p.scale.push_back(t.number(r, cs));
    p.mass_fraction.push_back(t.number(r, cm) / 100.0);
  }
  if (p.scale.empty()) throw InputError(t.path, 0, "", "no PSD rows");
  return p;
}

}  // namespace fl::kpi
