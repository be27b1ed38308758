#include "tools/option_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

namespace fl::tools {

namespace {

/// The number in `text` (strtod, the whole text); nullopt-like NaN flag when it is no number at
/// all (CLI11's own conversion reports that).
bool parse(const std::string& text, double& v) {
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

std::string finite(std::string& text) {
  double v = 0.0;
  if (!parse(text, v) || std::isfinite(v)) return {};
  return fmt::format("must be a finite number (value '{}')", text);
}

void add_finite(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_name().rfind("FLOAT", 0) == 0) opt->check(CLI::Validator(finite, "", "FINITE"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) add_finite(*sub);
}

CLI::Validator range_check(double lo, double hi, bool open_lo, const std::string& what) {
  auto check = [lo, hi, open_lo, what](std::string& text) -> std::string {
    double v = 0.0;
    if (!parse(text, v)) return {};
    if ((open_lo ? v > lo : v >= lo) && v <= hi) return {};
    return fmt::format("must lie in {}{:g}, {:g}] ({}) (value '{}')", open_lo ? "(" : "[", lo, hi, what, text);
  };
  return CLI::Validator(check, "", "RANGE");
}

}  // namespace

void require_finite_numbers(CLI::App& app) { add_finite(app); }

CLI::Validator in_range(double lo, double hi, const std::string& what) { return range_check(lo, hi, false, what); }

CLI::Validator positive_up_to(double hi, const std::string& what) { return range_check(0.0, hi, true, what); }

}  // namespace fl::tools
