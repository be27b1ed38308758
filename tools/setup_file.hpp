// flowlayer CLI — reading setup-file tables with every key checked: a value of the wrong type
// or an unknown key (a typo must not silently keep a default) is an fl::InputError naming the
// file, the line and the dotted key.
#pragma once

#include "analysis/io/error.hpp"
#include "dem/factory.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace fl::tools::setupfile {

inline long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }
inline std::string text_of(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& x) { os << x; });
  return os.str();
}

/// A table whose keys are checked off as they are read; reject_unknown() names any other key.
class Checked {
 public:
  Checked(const toml::table& t, std::string prefix, const std::string& source)
      : t_(t), prefix_(std::move(prefix)), source_(source) {}
  const toml::node* get(const std::string& key) {
    seen_.push_back(key);
    return t_.get(key);
  }
  double number(const std::string& key, double v) {
    const toml::node* n = get(key);
    if (!n) return v;
    if (auto x = n->value<double>()) return *x;
    throw InputError(source_, line_of(*n), prefix_ + key, "must be a number", text_of(*n));
  }
  bool flag(const std::string& key, bool v) {
    const toml::node* n = get(key);
    if (!n) return v;
    if (auto x = n->value<bool>()) return *x;
    throw InputError(source_, line_of(*n), prefix_ + key, "must be true or false", text_of(*n));
  }
  std::uint64_t integer(const std::string& key, std::uint64_t v) {
    const toml::node* n = get(key);
    if (!n) return v;
    if (auto x = n->value<std::int64_t>(); x && *x >= 0) return static_cast<std::uint64_t>(*x);
    throw InputError(source_, line_of(*n), prefix_ + key, "must be a non-negative integer", text_of(*n));
  }
  std::string text(const std::string& key, std::string v) {
    const toml::node* n = get(key);
    if (!n) return v;
    if (auto x = n->value<std::string>()) return *x;
    throw InputError(source_, line_of(*n), prefix_ + key, "must be a string", text_of(*n));
  }
  std::vector<double> numbers(const std::string& key) {
    std::vector<double> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) throw InputError(source_, line_of(*n), prefix_ + key, "must be an array of numbers", text_of(*n));
    for (const auto& e : *a) {
      auto v = e.value<double>();
      if (!v) throw InputError(source_, line_of(e), prefix_ + key, "must contain only numbers", text_of(e));
      out.push_back(*v);
    }
    return out;
  }
  const toml::table* table(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    if (const toml::table* t = n->as_table()) return t;
    throw InputError(source_, line_of(*n), prefix_ + key, "must be a table", text_of(*n));
  }
  void reject_unknown() const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (std::find(seen_.begin(), seen_.end(), key) == seen_.end())
        throw InputError(source_, line_of(v), prefix_ + key, "is not a known setting");
    }
  }

 private:
  const toml::table& t_;
  std::string prefix_;
  const std::string& source_;
  std::vector<std::string> seen_;
};

/// Parse TOML text, turning a syntax error into an fl::InputError with the file and line.
inline toml::table parse(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
}

/// The [psd] table (Table 4 form: base_diameter, scale = [...], mass_fraction = [...]) over `psd`;
/// absent keys keep its values, unequal list lengths are an error naming the line.
inline void read_psd(const toml::table& t, const std::string& source, dem::Psd& psd) {
  Checked r(t, "psd.", source);
  psd.base_diameter = r.number("base_diameter", psd.base_diameter);
  const auto scales = r.numbers("scale");
  const auto fractions = r.numbers("mass_fraction");
  r.reject_unknown();
  if (scales.size() != fractions.size())
    throw InputError(source, line_of(t), "psd", "scale and mass_fraction must have the same length",
                     std::to_string(scales.size()) + " vs " + std::to_string(fractions.size()));
  if (!scales.empty()) {
    psd.classes.clear();
    for (std::size_t k = 0; k < scales.size(); ++k) psd.classes.push_back({scales[k], fractions[k]});
  }
}

}  // namespace fl::tools::setupfile
