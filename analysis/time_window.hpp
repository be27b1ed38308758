// flowlayer — the time window of the analysis verbs' --from/--to (layer, sweep, quiver, kpi
// drum): which frames an analysis uses, one rule for all of them. Times in seconds.
#pragma once

#include "analysis/frame.hpp"

#include <optional>
#include <string>

namespace fl::analysis {

struct TimeWindow {
  std::optional<double> from, to;  ///< [s] frames used lie in [from, to] (1e-12 s slack); unset: open

  /// Neither bound set: every frame is used.
  [[nodiscard]] bool open() const { return !from && !to; }
  [[nodiscard]] bool contains(double t) const { return !(from && t < *from - kSlack) && !(to && t > *to + kSlack); }
  /// fl::InputError naming "--from/--to" when to < from or a bound is not finite.
  void validate() const;
  /// fl::InputError naming `--dt` (at `file`) when a bound is set and `f`'s time is a step
  /// number (Frame::time_in_steps): seconds cannot be compared with steps.
  void check_seconds(const Frame& f, const std::string& file) const;

  static constexpr double kSlack = 1e-12;  ///< [s] a frame this close to a bound is inside
};

/// The message of an fl::InputError (field "--dt") for `what` that needs times in seconds
/// from a dump whose times are step numbers.
std::string needs_seconds(const std::string& what);

}  // namespace fl::analysis
