#include "sim/incline_run.hpp"

#include <algorithm>
#include <cmath>

namespace fl::sim {

InclineRun::InclineRun(const dem::InclineParams& p)
    : sim_(dem::build_incline(p)), steps_total_(std::llround(p.end_time() / sim_.system->dt())) {}

std::int64_t InclineRun::max_steps() const {
  const dem::System& s = *sim_.system;
  const std::int64_t c = s.step_count();
  const std::int64_t since_check = ((c - 1) % kCheckEvery + kCheckEvery) % kCheckEvery;
  std::int64_t k = std::min(kCheckEvery - since_check, std::max<std::int64_t>(1, steps_total_ - c));
  // The tilt-start frame (time >= tilt start): from one step short of it, one step at a time.
  if (!wrote_tilt_start_) k = std::min(k, std::max<std::int64_t>(1, s.steps_until(sim_.params.tilt_start()) - 1));
  return k;
}

bool InclineRun::extra_frame_due() const {
  return !wrote_tilt_start_ && sim_.system->time() >= sim_.params.tilt_start();
}

void InclineRun::after_frames() {
  dem::System& sys = *sim_.system;
  if ((sys.step_count() - 1) % kCheckEvery != 0) return;
  const auto& part = sys.particles();
  const double below = sim_.params.receiver_floor() - 4.0 * sim_.params.psd.max_diameter();
  std::vector<char> flag(part.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < part.size(); ++i) {
    if (part.position[i].z() < below) {
      flag[i] = 1;
      any = true;
      ++escaped_;
      escaped_mass_ += part.mass[i];
    }
  }
  if (any) sys.remove_particles(flag);
}

std::map<std::string, double> InclineRun::progress() const {
  return {{"escaped", static_cast<double>(escaped_)},
          {"escaped_mass", escaped_mass_},
          {"wrote_tilt_start", wrote_tilt_start_ ? 1.0 : 0.0}};
}

void InclineRun::restore_progress(const std::map<std::string, double>& values, const std::string& file) {
  const auto get = [&](const char* name) { return progress_value(values, name, file); };
  escaped_ = static_cast<std::size_t>(get("escaped"));
  escaped_mass_ = get("escaped_mass");
  wrote_tilt_start_ = get("wrote_tilt_start") != 0.0;
}

}  // namespace fl::sim
