// flowlayer — measured (and reference) KPI data from datasets/measured/: the loader that tests
// and `flowlayer kpi --compare` read the published values through (never re-typed).
// File schema: datasets/measured/table1_ledge_drum.toml (header comment) and doc/kpi.md.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fl::kpi {

/// One KPI value under one condition, e.g. the drum CoI at 1 rpm: 12.13 +- 1.3.
struct MeasuredKpi {
  std::string setup;      ///< "ledge", "drum", "incline"
  std::string name;       ///< "sAoR", "CoI", "dAoR", "Psi1", "Psi2", "Psi3"
  std::string condition;  ///< human-readable ("1 rpm"); may be empty
  double mean = 0.0;
  std::optional<double> ci95;                     ///< half-width of the 95 % CI, when the source gives one
  std::string unit;                               ///< "deg", "px800", ...
  std::map<std::string, double> conditions;       ///< numeric keys: rpm, tilt_rate_deg_s, mu_s, ...
  std::map<std::string, std::string> attributes;  ///< other text keys (table, note)
  bool uncertain = false;                         ///< the source could not be read unambiguously
  long line = 0;                                  ///< line of the entry in the file
};

struct MeasuredData {
  std::filesystem::path path;
  std::map<std::string, std::string> source;  ///< the [source] table (text values)
  std::vector<MeasuredKpi> kpis;

  /// Entries with this name (case-sensitive) whose numeric conditions include every given one
  /// (compared with a relative tolerance of 1e-9).
  [[nodiscard]] std::vector<const MeasuredKpi*> find(const std::string& name,
                                                     const std::map<std::string, double>& where = {}) const;
  /// Exactly one match, else fl::InputError naming the file and what was looked for.
  [[nodiscard]] const MeasuredKpi& get(const std::string& name, const std::map<std::string, double>& where = {}) const;
  /// A one-line provenance string from [source] (paper, origin).
  [[nodiscard]] std::string provenance() const;
};

/// Load a TOML file of the datasets/measured schema. Throws fl::InputError(file, line, field,
/// message, value) on a syntax error, a missing or mistyped field, a non-finite mean or a negative
/// CI half-width.
MeasuredData load_measured(const std::filesystem::path& path);

/// A discrete PSD: diameter scale factors and mass fractions (datasets/measured/table4_psd.csv).
struct Psd {
  double base_diameter = 0.0;         ///< [m], from the "# base_diameter_m = ..." comment
  std::vector<double> scale;          ///< [-]
  std::vector<double> mass_fraction;  ///< [-] fractions (the file holds percent)
};
/// Throws fl::InputError on a malformed row (file, line, column, value).
Psd load_psd(const std::filesystem::path& path);

}  // namespace fl::kpi
