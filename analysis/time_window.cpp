#include "analysis/time_window.hpp"

#include "analysis/io/error.hpp"

#include <cmath>
#include <sstream>

namespace fl::analysis {

namespace {
std::string num(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}
}  // namespace

void TimeWindow::validate() const {
  for (const auto& b : {from, to}) {
    if (b && !std::isfinite(*b)) throw InputError("command line", 0, "--from/--to", "must be finite", num(*b));
  }
  if (from && to && *to < *from) {
    throw InputError("command line", 0, "--from/--to", "--to is before --from", num(*from) + ".." + num(*to));
  }
}

void TimeWindow::check_seconds(const Frame& f, const std::string& file) const {
  if (!open() && f.time_in_steps) throw InputError(file, 0, "--dt", needs_seconds("--from/--to [s]"));
}

std::string needs_seconds(const std::string& what) {
  return what +
         " needs times in seconds, but the dump gives step numbers (no ITEM: TIME): give --dt S, the run's time "
         "step, so that time = TIMESTEP * dt";
}

}  // namespace fl::analysis
