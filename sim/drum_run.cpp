#include "sim/drum_run.hpp"

#include <algorithm>

namespace fl::sim {

std::int64_t DrumRun::max_steps() const {
  const dem::System& s = *sim_.system;
  return std::max<std::int64_t>(1, s.steps_until(end_time()) - 1);
}

bool DrumRun::finished() const {
  const dem::System& s = *sim_.system;
  return s.time() + 0.5 * s.dt() >= end_time();
}

}  // namespace fl::sim
