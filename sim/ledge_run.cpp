#include "sim/ledge_run.hpp"

#include <algorithm>
#include <cmath>

namespace fl::sim {

LedgeRun::LedgeRun(const dem::LedgeParams& p)
    : sim_(dem::build_ledge(p)),
      check_every_(std::max<std::int64_t>(1, std::lround(1e-3 / sim_.system->dt()))),
      last_exit_(p.hatch_open_time()) {}

std::int64_t LedgeRun::max_steps() const {
  const dem::System& s = *sim_.system;
  const std::int64_t to_check = check_every_ - s.step_count() % check_every_;
  // The stop rule cannot hold before this time; from one step short of it, the driver steps one
  // at a time and finished() sees every step.
  const dem::LedgeParams& p = sim_.params;
  const double earliest = std::min(p.max_time, std::max(p.hatch_open_time(), last_exit_ + p.quiet_time));
  const std::int64_t to_stop = std::max<std::int64_t>(1, s.steps_until(earliest) - 1);
  return std::min(to_check, to_stop);
}

void LedgeRun::after_steps() {
  const dem::System& s = *sim_.system;
  if (s.step_count() % check_every_ == 0) remove_leavers();
  const double t = s.time();
  if (t >= sim_.params.max_time && !(t - last_exit_ >= sim_.params.quiet_time)) capped_ = true;
}

bool LedgeRun::finished() const {
  const double t = sim_.system->time();
  const dem::LedgeParams& p = sim_.params;
  if (t >= p.max_time) return true;
  return t > p.hatch_open_time() && t - last_exit_ >= p.quiet_time;
}

bool LedgeRun::finish() {
  remove_leavers();
  return true;  // the final heap, for the sAoR
}

std::size_t LedgeRun::remove_leavers() {
  dem::System& sys = *sim_.system;
  const std::vector<char> flag = dem::ledge_leavers(sys, sim_.params);
  std::size_t n = 0;
  double m = 0.0;
  for (std::size_t i = 0; i < flag.size(); ++i) {
    if (flag[i] != 0) {
      ++n;
      m += sys.particles().mass[i];
    }
  }
  if (n == 0) return 0;
  sys.remove_particles(flag);
  left_count_ += n;
  left_mass_ += m;
  last_exit_ = std::max(last_exit_, sys.time());
  return n;
}

std::map<std::string, double> LedgeRun::progress() const {
  return {{"left_count", static_cast<double>(left_count_)},
          {"left_mass", left_mass_},
          {"last_exit", last_exit_},
          {"capped", capped_ ? 1.0 : 0.0}};
}

void LedgeRun::restore_progress(const std::map<std::string, double>& values, const std::string& file) {
  const auto get = [&](const char* name) { return progress_value(values, name, file); };
  left_count_ = static_cast<std::size_t>(get("left_count"));
  left_mass_ = get("left_mass");
  last_exit_ = get("last_exit");
  capped_ = get("capped") != 0.0;
}

}  // namespace fl::sim
