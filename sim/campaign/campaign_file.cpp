#include "sim/campaign/campaign_file.hpp"

#include "analysis/io/error.hpp"
#include "sim/campaign/task.hpp"
#include "sim/datasets_dir.hpp"
#include "sim/setup_io.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace fl::sim {

namespace {

namespace fs = std::filesystem;

constexpr std::array<std::pair<DesignKind, std::string_view>, 5> kDesignNames = {{
    {DesignKind::FullFactorial, "full_factorial"},
    {DesignKind::PlackettBurman, "plackett_burman"},
    {DesignKind::LatinHypercube, "latin_hypercube"},
    {DesignKind::Explicit, "explicit"},
    {DesignKind::Adaptive, "adaptive"},
}};

/// The [design] keys of an adaptive design alone.
constexpr std::array<std::string_view, 8> kAdaptiveKeys = {"initial",  "budget", "batch",      "candidates",
                                                           "measured", "kpis",   "stable_iou", "stable_steps"};
/// The KPIs with measured CIs (sim/campaign/calibrate.cpp's names).
constexpr std::array<std::string_view, 5> kMeasuredKpis = {"coi", "daor", "saor", "psi1", "psi3"};

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

std::string text_of(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& x) { os << x; });
  return os.str();
}

/// A factor value as a TOML value: an integer where the value is integral (so that it also
/// sets the integer keys, protocol.seed), else the shortest round-trip float.
std::string value_text(double x) {
  if (x == std::floor(x) && std::abs(x) < 0x1.0p53) return fmt::format("{}", static_cast<long long>(x));
  return toml_float(x);
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::vector<std::string> split(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

bool is_bare_key(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::uint64_t seed_of(const Setup& s) {
  return std::visit([](const auto& p) { return p.seed; }, s.params);
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  Campaign read(const std::string& text) {
    toml::table root;
    try {
      root = toml::parse(text, source_);
    } catch (const toml::parse_error& e) {
      throw InputError(source_, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
    }
    Campaign c;
    c.source = source_;
    bool have_campaign = false, have_design = false;
    for (const auto& [k, node] : root) {
      const std::string key(k.str());
      if (key == "campaign") {
        read_campaign_table(table(node, key), c);
        have_campaign = true;
      } else if (key == "design") {
        c.design = read_design(table(node, key));
        have_design = true;
      } else if (key == "case") {
        const toml::array* a = node.as_array();
        if (!a || !a->is_array_of_tables()) fail(node, key, "must be an array of tables ([[case]])");
        for (const toml::node& e : *a) c.cases.push_back(read_case(*e.as_table()));
      } else {
        unknown(node, key);
      }
    }
    if (!have_campaign) throw InputError(source_, 1, "campaign", "is missing: a campaign file needs [campaign] name");
    if (!have_design) throw InputError(source_, 1, "design", "is missing: a campaign file needs a [design]");
    if (c.cases.empty()) throw InputError(source_, 1, "case", "is missing: a campaign needs at least one [[case]]");
    std::set<std::string> names;
    for (const CampaignCase& cs : c.cases)
      if (!names.insert(cs.name).second) throw InputError(source_, cs.line, "case.name", "is used twice", cs.name);
    check_paths(c);
    if (c.design.kind == DesignKind::Adaptive) check_adaptive_kpis(c);
    try {
      c.points = design_points(c.design);
    } catch (const InputError& e) {
      long line = c.design.line;
      for (const CampaignFactor& f : c.design.factors)
        if (f.name == e.field()) line = f.line;
      throw InputError(source_, line, e.field().empty() ? "design" : e.field(), e.message(), e.value());
    }
    return c;
  }

 private:
  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& message) const {
    throw InputError(source_, line_of(n), key, message, text_of(n));
  }
  [[noreturn]] void unknown(const toml::node& n, const std::string& key) const {
    throw InputError(source_, line_of(n), key, "is not a known campaign setting");
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    if (const toml::table* t = n.as_table()) return *t;
    fail(n, key, "must be a table");
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (!n.is_string()) fail(n, key, "must be a string");
    return *n.value<std::string>();
  }
  double number(const toml::node& n, const std::string& key) const {
    if (!n.is_number()) fail(n, key, "must be a number");
    const double x = *n.value<double>();
    if (!std::isfinite(x)) fail(n, key, "must be a finite number");
    return x;
  }
  std::uint64_t count(const toml::node& n, const std::string& key) const {
    if (!n.is_integer() || *n.value<std::int64_t>() < 0) fail(n, key, "must be a non-negative integer");
    return static_cast<std::uint64_t>(*n.value<std::int64_t>());
  }
  const toml::array& array(const toml::node& n, const std::string& key) const {
    if (const toml::array* a = n.as_array()) return *a;
    fail(n, key, "must be an array");
  }
  std::vector<double> numbers(const toml::node& n, const std::string& key) const {
    std::vector<double> v;
    for (const toml::node& e : array(n, key)) v.push_back(number(e, key));
    return v;
  }
  void note(const toml::node& n, const std::string& key) const { (void)string(n, key); }

  void read_campaign_table(const toml::table& t, Campaign& c) {
    const toml::node* repetitions = nullptr;
    const toml::node* seeds = nullptr;
    for (const auto& [k, node] : t) {
      const std::string key = "campaign." + std::string(k.str());
      if (k.str() == "name") {
        c.name = string(node, key);
        if (!is_bare_key(c.name)) fail(node, key, "must be letters, digits, '_' or '-'");
      } else if (k.str() == "description") {
        c.description = string(node, key);
      } else if (k.str() == "reference") {
        c.reference = string(node, key);
      } else if (k.str() == "note") {
        note(node, key);
      } else if (k.str() == "repetitions") {
        repetitions = &node;
      } else if (k.str() == "seeds") {
        seeds = &node;
      } else {
        unknown(node, key);
      }
    }
    if (c.name.empty()) throw InputError(source_, line_of(t), "campaign.name", "is missing");
    if (repetitions && seeds) fail(*seeds, "campaign.seeds", "give either repetitions (seeds 1..N) or seeds, not both");
    if (seeds) {
      for (const toml::node& e : array(*seeds, "campaign.seeds")) c.seeds.push_back(count(e, "campaign.seeds"));
      if (c.seeds.empty()) fail(*seeds, "campaign.seeds", "needs at least one seed");
      std::set<std::uint64_t> unique(c.seeds.begin(), c.seeds.end());
      if (unique.size() != c.seeds.size()) fail(*seeds, "campaign.seeds", "names a seed twice");
    } else {
      const std::uint64_t n = repetitions ? count(*repetitions, "campaign.repetitions") : 1;
      if (n == 0) fail(*repetitions, "campaign.repetitions", "needs at least one repetition");
      for (std::uint64_t s = 1; s <= n; ++s) c.seeds.push_back(s);
    }
  }

  CampaignDesign read_design(const toml::table& t) {
    CampaignDesign d;
    d.line = line_of(t);
    const toml::node* kind = nullptr;
    const toml::node* samples = nullptr;
    const toml::node* seed = nullptr;
    const toml::node* columns = nullptr;
    const toml::node* points = nullptr;
    std::map<std::string, const toml::node*> adaptive;
    for (const auto& [k, node] : t) {
      const std::string key = "design." + std::string(k.str());
      if (std::find(kAdaptiveKeys.begin(), kAdaptiveKeys.end(), k.str()) != kAdaptiveKeys.end()) {
        adaptive[std::string(k.str())] = &node;
      } else if (k.str() == "kind") {
        kind = &node;
      } else if (k.str() == "factor") {
        const toml::array* a = node.as_array();
        if (!a || !a->is_array_of_tables()) fail(node, key, "must be an array of tables ([[design.factor]])");
        for (const toml::node& e : *a) d.factors.push_back(read_factor(*e.as_table()));
      } else if (k.str() == "samples") {
        samples = &node;
      } else if (k.str() == "seed") {
        seed = &node;
      } else if (k.str() == "columns") {
        columns = &node;
      } else if (k.str() == "points") {
        points = &node;
      } else if (k.str() == "note") {
        note(node, key);
      } else {
        unknown(node, key);
      }
    }
    if (!kind) throw InputError(source_, d.line, "design.kind", "is missing");
    const std::string name = string(*kind, "design.kind");
    const auto it =
        std::find_if(kDesignNames.begin(), kDesignNames.end(), [&](const auto& p) { return p.second == name; });
    if (it == kDesignNames.end())
      fail(*kind, "design.kind", "must be one of full_factorial, plackett_burman, latin_hypercube, explicit, adaptive");
    d.kind = it->first;
    const auto only = [&](const toml::node* n, const char* key, DesignKind k) {
      if (n && d.kind != k) fail(*n, key, "belongs to a " + std::string(to_string(k)) + " design");
    };
    for (const auto& [key, node] : adaptive) only(node, ("design." + key).c_str(), DesignKind::Adaptive);
    if (d.kind != DesignKind::Adaptive) {
      only(samples, "design.samples", DesignKind::LatinHypercube);
      only(seed, "design.seed", DesignKind::LatinHypercube);
    }
    only(columns, "design.columns", DesignKind::PlackettBurman);
    only(points, "design.points", DesignKind::Explicit);
    if (d.kind == DesignKind::LatinHypercube) {
      if (!samples) throw InputError(source_, d.line, "design.samples", "is missing: a Latin hypercube's point count");
      if (!seed) throw InputError(source_, d.line, "design.seed", "is missing: a Latin hypercube's seed");
      d.samples = count(*samples, "design.samples");
      d.seed = count(*seed, "design.seed");
    }
    if (d.kind == DesignKind::Adaptive) read_adaptive(d, adaptive, samples, seed);
    if (columns)
      for (const toml::node& e : array(*columns, "design.columns")) d.columns.push_back(count(e, "design.columns"));
    if (d.kind == DesignKind::Explicit) {
      if (!points) throw InputError(source_, d.line, "design.points", "is missing: the explicit design's points");
      for (const toml::node& row : array(*points, "design.points")) d.points.push_back(numbers(row, "design.points"));
    }
    if (d.factors.empty()) throw InputError(source_, d.line, "design.factor", "is missing: a design needs factors");
    for (const CampaignFactor& f : d.factors) check_factor(d.kind, f);
    if (d.kind == DesignKind::Adaptive && d.factors.size() != 2)
      throw InputError(source_, d.line, "design.factor", "an adaptive design has exactly two factors (the plane)",
                       std::to_string(d.factors.size()) + " factors");
    return d;
  }

  /// The adaptive design's keys; the budget must hold the initial design.
  void read_adaptive(CampaignDesign& d, const std::map<std::string, const toml::node*>& n, const toml::node* samples,
                     const toml::node* seed) {
    AdaptiveSettings& a = d.adaptive;
    const auto get = [&](const char* key) -> const toml::node* {
      const auto it = n.find(key);
      return it == n.end() ? nullptr : it->second;
    };
    if (const toml::node* v = get("initial")) a.initial = string(*v, "design.initial");
    if (a.initial != "corners_centre" && a.initial != "latin_hypercube")
      fail(*get("initial"), "design.initial", "must be corners_centre or latin_hypercube");
    std::size_t initial = 5;
    if (a.initial == "latin_hypercube") {
      if (!samples || !seed)
        throw InputError(source_, d.line, "design.samples", "a Latin hypercube initial design needs samples and seed");
      d.samples = count(*samples, "design.samples");
      d.seed = count(*seed, "design.seed");
      initial = d.samples;
    } else if (samples || seed) {
      fail(samples ? *samples : *seed, samples ? "design.samples" : "design.seed",
           "belongs to a latin_hypercube initial design");
    }
    const toml::node* budget = get("budget");
    if (!budget) throw InputError(source_, d.line, "design.budget", "is missing: an adaptive design's point count");
    a.budget = count(*budget, "design.budget");
    if (a.budget < initial || a.budget == 0)
      fail(*budget, "design.budget", fmt::format("must be at least the initial design's {} points", initial));
    read_adaptive_steps(a, get("batch"), get("candidates"), get("stable_iou"), get("stable_steps"));
    const toml::node* measured = get("measured");
    if (!measured) throw InputError(source_, d.line, "design.measured", "is missing: the measured file of the CIs");
    a.measured = string(*measured, "design.measured");
    a.measured_path = fs::path(a.measured).is_absolute() ? fs::path(a.measured) : datasets_directory() / a.measured;
    if (!fs::exists(a.measured_path))
      throw InputError(source_, line_of(*measured), "design.measured", "no such file (relative paths: to datasets/)",
                       a.measured);
    const toml::node* kpis = get("kpis");
    if (!kpis) throw InputError(source_, d.line, "design.kpis", "is missing: the KPIs whose CIs are the target");
    for (const toml::node& e : array(*kpis, "design.kpis")) {
      a.kpis.push_back(string(e, "design.kpis"));
      kpi_lines_.push_back(line_of(e));
    }
    if (a.kpis.empty()) fail(*kpis, "design.kpis", "needs at least one KPI");
  }

  void read_adaptive_steps(AdaptiveSettings& a, const toml::node* batch, const toml::node* candidates,
                           const toml::node* iou, const toml::node* steps) const {
    if (batch) a.batch = count(*batch, "design.batch");
    if (batch && a.batch == 0) fail(*batch, "design.batch", "must be at least 1");
    if (candidates) a.candidates = count(*candidates, "design.candidates");
    if (candidates && a.candidates < 2) fail(*candidates, "design.candidates", "must be at least 2");
    if (iou) a.stable_iou = number(*iou, "design.stable_iou");
    if (iou && !(a.stable_iou > 0.0 && a.stable_iou <= 1.0)) fail(*iou, "design.stable_iou", "must be in (0, 1]");
    if (steps) a.stable_steps = count(*steps, "design.stable_steps");
    if (steps && a.stable_steps == 0) fail(*steps, "design.stable_steps", "must be at least 1");
  }

  /// Every KPI of an adaptive design has a measured CI and is a KPI of some case.
  void check_adaptive_kpis(const Campaign& c) const {
    const AdaptiveSettings& a = c.design.adaptive;
    for (std::size_t k = 0; k < a.kpis.size(); ++k) {
      const std::string& kpi = a.kpis[k];
      if (std::find(kMeasuredKpis.begin(), kMeasuredKpis.end(), kpi) == kMeasuredKpis.end())
        throw InputError(source_, kpi_lines_[k], "design.kpis",
                         "has no measured CI: one of coi, daor, saor, psi1, psi3", kpi);
      const bool in_a_case = std::any_of(c.cases.begin(), c.cases.end(), [&](const CampaignCase& cs) {
        const std::vector<std::string> ks = cs.kpis.empty() ? campaign::kpi_names(cs.kind) : cs.kpis;
        return std::find(ks.begin(), ks.end(), kpi) != ks.end();
      });
      if (!in_a_case) throw InputError(source_, kpi_lines_[k], "design.kpis", "is not a KPI of any case", kpi);
    }
  }

  CampaignFactor read_factor(const toml::table& t) {
    CampaignFactor f;
    f.line = line_of(t);
    bool have_lo = false, have_hi = false, have_levels = false;
    const toml::node* count_node = nullptr;
    for (const auto& [k, node] : t) {
      const std::string key = "design.factor." + std::string(k.str());
      if (k.str() == "name") {
        f.name = string(node, key);
      } else if (k.str() == "path") {
        const std::string path = string(node, key);
        for (const std::string& part : split(path))
          if (!is_bare_key(part)) fail(node, key, "must be a dotted path of setup keys (doc/setups.md)");
        f.path = setup_path(path);
      } else if (k.str() == "levels") {
        f.levels = numbers(node, key);
        have_levels = true;
      } else if (k.str() == "lo") {
        f.lo = number(node, key);
        have_lo = true;
      } else if (k.str() == "hi") {
        f.hi = number(node, key);
        have_hi = true;
      } else if (k.str() == "count") {
        count_node = &node;
      } else if (k.str() == "note") {
        note(node, key);
      } else {
        unknown(node, key);
      }
    }
    if (f.path.empty()) throw InputError(source_, f.line, "design.factor.path", "is missing");
    if (f.name.empty()) f.name = f.path;
    if (have_levels && (have_lo || have_hi || count_node))
      throw InputError(source_, f.line, f.name, "give either levels or lo, hi (and count), not both");
    if (have_lo != have_hi) throw InputError(source_, f.line, f.name, "needs both lo and hi");
    if (count_node) {
      if (!have_lo) fail(*count_node, f.name, "count needs lo and hi");
      const std::uint64_t n = count(*count_node, f.name);
      try {
        f.levels = linear_levels(f.lo, f.hi, n, f.name);
      } catch (const InputError& e) {
        throw InputError(source_, f.line, f.name, e.message(), e.value());
      }
    }
    f.ranged = have_lo;
    return f;
  }

  void check_factor(DesignKind kind, const CampaignFactor& f) const {
    switch (kind) {
      case DesignKind::FullFactorial:
        if (f.levels.empty() && !f.ranged)
          throw InputError(source_, f.line, f.name, "a full factorial factor needs levels, or lo, hi and count");
        if (f.levels.empty())
          throw InputError(source_, f.line, f.name, "a full factorial factor with lo and hi needs count");
        break;
      case DesignKind::PlackettBurman:
        if (f.levels.size() != 2)
          throw InputError(source_, f.line, f.name, "a Plackett-Burman factor needs levels = [level -1, level +1]",
                           std::to_string(f.levels.size()) + " levels");
        break;
      case DesignKind::LatinHypercube:
        if (!f.levels.empty() || !f.ranged)
          throw InputError(source_, f.line, f.name, "a Latin hypercube factor takes lo and hi (no levels, no count)");
        break;
      case DesignKind::Adaptive:
        if (!f.levels.empty() || !f.ranged)
          throw InputError(source_, f.line, f.name,
                           "an adaptive design's factor takes lo and hi (no levels, no count)");
        if (!(f.lo < f.hi))
          throw InputError(source_, f.line, f.name, "lo must be below hi", fmt::format("lo = {}, hi = {}", f.lo, f.hi));
        break;
      case DesignKind::Explicit:
        if (!f.levels.empty() || f.ranged)
          throw InputError(source_, f.line, f.name,
                           "an explicit design's factor takes only name and path (the values are in design.points)");
        break;
    }
  }

  CampaignCase read_case(const toml::table& t) {
    CampaignCase c;
    c.line = line_of(t);
    const toml::node* setup = nullptr;
    const toml::node* kpis = nullptr;
    for (const auto& [k, node] : t) {
      const std::string key = "case." + std::string(k.str());
      if (k.str() == "name") {
        c.name = string(node, key);
        if (!is_bare_key(c.name)) fail(node, key, "must be letters, digits, '_' or '-'");
      } else if (k.str() == "setup") {
        setup = &node;
      } else if (k.str() == "protocol") {
        c.protocol = string(node, key);
      } else if (k.str() == "kpis") {
        kpis = &node;
      } else if (k.str() == "overrides") {
        flatten(table(node, key), "", c.overrides);
      } else if (k.str() == "note") {
        note(node, key);
      } else {
        unknown(node, key);
      }
    }
    if (c.name.empty()) throw InputError(source_, c.line, "case.name", "is missing");
    if (!setup) throw InputError(source_, c.line, "case.setup", "is missing (drum, ledge or incline)");
    c.kind = setup_kind_from_string(string(*setup, "case.setup"), source_, line_of(*setup), "case.setup");
    if (kpis) {
      const std::vector<std::string> known = campaign::kpi_names(c.kind);
      for (const toml::node& e : array(*kpis, "case.kpis")) {
        const std::string kpi = string(e, "case.kpis");
        if (std::find(known.begin(), known.end(), kpi) == known.end())
          fail(e, "case.kpis", "is not a KPI of the " + std::string(to_string(c.kind)) + ": one of " + joined(known));
        if (std::find(c.kpis.begin(), c.kpis.end(), kpi) != c.kpis.end()) fail(e, "case.kpis", "is named twice");
        c.kpis.push_back(kpi);
      }
    }
    return c;
  }

  /// [case.overrides]: nested tables (dotted keys) flattened to dotted paths.
  void flatten(const toml::table& t, const std::string& prefix, std::vector<CaseOverride>& out) const {
    for (const auto& [k, node] : t) {
      const std::string path = prefix + std::string(k.str());
      const std::string key = "case.overrides." + path;
      if (!is_bare_key(k.str())) fail(node, key, "must be a dotted path of setup keys (doc/setups.md)");
      if (const toml::table* sub = node.as_table()) {
        flatten(*sub, path + ".", out);
        continue;
      }
      CaseOverride o{setup_path(path), "", line_of(node)};
      if (node.is_integer()) {
        o.value = std::to_string(*node.value<std::int64_t>());
      } else if (node.is_floating_point()) {
        const double x = *node.value<double>();
        if (!std::isfinite(x)) fail(node, key, "must be a finite number");
        o.value = toml_float(x);
      } else if (node.is_boolean()) {
        o.value = *node.value<bool>() ? "true" : "false";
      } else if (node.is_string()) {
        o.value = toml_string(*node.value<std::string>());
      } else {
        fail(node, key, "must be a number, true/false or a string");
      }
      out.push_back(std::move(o));
    }
  }

  /// Each setup key is set once per run: no two factors, overrides or a factor and an
  /// override on the same key; the seed a factor or override only with one repetition.
  void check_paths(const Campaign& c) const {
    std::set<std::string> names, paths;
    for (const CampaignFactor& f : c.design.factors) {
      if (!names.insert(f.name).second) throw InputError(source_, f.line, f.name, "names two factors");
      if (!paths.insert(f.path).second)
        throw InputError(source_, f.line, f.name, "sets a setup key another factor sets", f.path);
    }
    const bool seed_factor = paths.count("protocol.seed") > 0;
    for (const CampaignCase& cs : c.cases) {
      std::set<std::string> own;
      bool seed_override = false;
      for (const CaseOverride& o : cs.overrides) {
        if (paths.count(o.path))
          throw InputError(source_, o.line, "case.overrides." + o.path, "is a factor of the design: set it once",
                           o.value);
        if (!own.insert(o.path).second)
          throw InputError(source_, o.line, "case.overrides." + o.path, "is set twice (an alias and its key)", o.value);
        seed_override = seed_override || o.path == "protocol.seed";
      }
      if ((seed_factor || seed_override) && c.seeds.size() > 1)
        throw InputError(source_, cs.line, "campaign.seeds",
                         "the seed is a factor or override of case '" + cs.name + "': give one repetition",
                         std::to_string(c.seeds.size()));
    }
  }

  std::string source_;
  std::vector<long> kpi_lines_;  ///< the line of each of design.kpis
};

}  // namespace

std::string_view to_string(DesignKind kind) {
  for (const auto& [k, n] : kDesignNames)
    if (k == kind) return n;
  return "?";
}

std::string setup_path(std::string_view path) {
  if (path == "rpm") return "protocol.rpm";
  if (path == "tilt_rate") return "protocol.tilt_rate_deg";
  if (path == "seed") return "protocol.seed";
  return std::string(path);
}

std::vector<DesignPoint> adaptive_initial_points(const CampaignDesign& d) {
  std::vector<RangeFactor> fs;
  for (const CampaignFactor& f : d.factors) fs.push_back({f.name, f.lo, f.hi});
  if (d.adaptive.initial == "latin_hypercube") return latin_hypercube(fs, d.samples, d.seed);
  if (fs.size() != 2) throw InputError("", 0, "design.factor", "an adaptive design has exactly two factors");
  std::vector<DesignPoint> out;
  for (const auto& [u, v] : {std::pair{0, 0}, {0, 1}, {1, 0}, {1, 1}})
    out.push_back({{fs[0].name, u ? fs[0].hi : fs[0].lo}, {fs[1].name, v ? fs[1].hi : fs[1].lo}});
  out.push_back({{fs[0].name, 0.5 * (fs[0].lo + fs[0].hi)}, {fs[1].name, 0.5 * (fs[1].lo + fs[1].hi)}});
  return out;
}

std::vector<DesignPoint> design_points(const CampaignDesign& d) {
  std::vector<std::string> names;
  for (const CampaignFactor& f : d.factors) names.push_back(f.name);
  switch (d.kind) {
    case DesignKind::FullFactorial: {
      std::vector<LevelFactor> fs;
      for (const CampaignFactor& f : d.factors) fs.push_back({f.name, f.levels});
      return full_factorial(fs);
    }
    case DesignKind::PlackettBurman: {
      std::vector<RangeFactor> fs;
      for (const CampaignFactor& f : d.factors) {
        if (f.levels.size() != 2) throw InputError("", 0, f.name, "a Plackett-Burman factor needs two levels");
        fs.push_back({f.name, f.levels[0], f.levels[1]});
      }
      return plackett_burman(fs, d.columns);
    }
    case DesignKind::LatinHypercube: {
      std::vector<RangeFactor> fs;
      for (const CampaignFactor& f : d.factors) fs.push_back({f.name, f.lo, f.hi});
      return latin_hypercube(fs, d.samples, d.seed);
    }
    case DesignKind::Adaptive:
      return adaptive_initial_points(d);
    case DesignKind::Explicit:
      break;
  }
  return explicit_points(names, d.points);
}

Campaign read_campaign(const std::string& text, const std::string& source) { return Reader(source).read(text); }

Campaign read_campaign_file(const std::filesystem::path& file) {
  return read_campaign(read_text_file(file), file.string());
}

std::filesystem::path campaigns_directory() { return datasets_directory() / "campaigns"; }

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::vector<RunSpec> expand(const Campaign& c) {
  std::vector<RunSpec> runs;
  const auto factor_of = [&](const std::string& path) -> const CampaignFactor* {
    for (const CampaignFactor& f : c.design.factors)
      if (f.path == path) return &f;
    return nullptr;
  };
  for (std::size_t ci = 0; ci < c.cases.size(); ++ci) {
    const CampaignCase& cs = c.cases[ci];
    Setup base;
    try {
      base = resolve_setup(cs.kind, cs.protocol);
    } catch (const InputError& e) {
      throw InputError(c.source, cs.line, "case '" + cs.name + "' protocol", e.message(), cs.protocol);
    }
    const bool seed_set = std::any_of(cs.overrides.begin(), cs.overrides.end(),
                                      [](const CaseOverride& o) { return o.path == "protocol.seed"; }) ||
                          factor_of("protocol.seed") != nullptr;
    for (std::size_t pi = 0; pi < c.points.size(); ++pi) {
      const DesignPoint& point = c.points[pi];
      for (std::size_t ri = 0; ri < c.seeds.size(); ++ri) {
        // One overlay: the overrides, the seed, the factor values, each a dotted key.
        std::string overlay;
        for (const CaseOverride& o : cs.overrides) overlay += o.path + " = " + o.value + "\n";
        if (!seed_set) overlay += "protocol.seed = " + std::to_string(c.seeds[ri]) + "\n";
        for (const CampaignFactor& f : c.design.factors)
          overlay += f.path + " = " + value_text(point.at(f.name)) + "\n";
        RunSpec r;
        r.case_name = cs.name;
        r.case_index = ci;
        r.point_index = pi;
        r.repetition = ri;
        r.run_index = pi * c.seeds.size() + ri;
        r.factors = point;
        r.kind = cs.kind;
        r.protocol = cs.protocol;
        r.kpis = cs.kpis;
        const std::string where = fmt::format("case '{}' run {}", cs.name, r.run_index);
        try {
          r.setup = read_setup(overlay, c.source + " (" + where + ")", base);
        } catch (const InputError& e) {
          if (const CampaignFactor* f = factor_of(e.field()))
            throw InputError(c.source, f->line, f->name, where + ": " + e.message(), value_text(point.at(f->name)));
          for (const CaseOverride& o : cs.overrides)
            if (o.path == e.field())
              throw InputError(c.source, o.line, "case.overrides." + o.path, where + ": " + e.message(), o.value);
          throw InputError(c.source, cs.line, e.field(), where + ": " + e.message(), e.value());
        }
        r.seed = seed_of(r.setup);
        r.setup_toml = to_toml(r.setup);
        r.setup_hash = fnv1a64(r.setup_toml);
        std::string key;
        for (const auto& [name, value] : point) key += name + "=" + fmt::format("{}", value) + "\n";
        key += "seed=" + std::to_string(r.seed) + "\n";
        r.id = fmt::format("{}-{:03}-{:08x}", cs.name, r.run_index, fnv1a64(key) >> 32);
        runs.push_back(std::move(r));
      }
    }
  }
  return runs;
}

}  // namespace fl::sim
