// flowlayer CLI — checks of option values made by CLI11 while the command line is parsed, so a
// bad value is refused (exit 2, "OPTION: ... (value 'V')") before a verb reads, writes or runs
// anything: every floating-point option must be finite, and options with a physical range say so
// where they are registered (in_range).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace fl::tools {

/// Every option of `app` and of its subcommands, at any depth, whose value is a floating-point
/// number (CLI11 type FLOAT) refuses NaN and infinities. Call once, after every verb is
/// registered.
void require_finite_numbers(CLI::App& app);

/// A value in [lo, hi] (`what` says why, e.g. "a mass in kg"): "must lie in [lo, hi] (what)
/// (value 'V')" otherwise.
CLI::Validator in_range(double lo, double hi, const std::string& what);
/// A value in (0, hi].
CLI::Validator positive_up_to(double hi, const std::string& what);

}  // namespace fl::tools
