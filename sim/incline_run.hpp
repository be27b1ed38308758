// flowlayer sim — the inclined surface test's part of a run (dem/setups/incline.hpp): the
// protocol's fixed number of steps, a frame at the tilt start besides the regular ones, and the
// particles that fell below the receiving bin's floor removed and counted every 256 steps (on
// the step counts 1, 257, 513, ...); a closing frame holds the final state.
#pragma once

#include "dem/setups/incline.hpp"
#include "sim/driver.hpp"

namespace fl::sim {

class InclineRun final : public SetupRun {
 public:
  explicit InclineRun(const dem::InclineParams& p);

  dem::System& system() override { return *sim_.system; }
  dem::Factory* factory() override { return sim_.factory.get(); }
  [[nodiscard]] SetupKind kind() const override { return SetupKind::Incline; }
  [[nodiscard]] double end_time() const override { return sim_.params.end_time(); }
  [[nodiscard]] std::int64_t max_steps() const override;
  [[nodiscard]] bool extra_frame_due() const override;
  void frame_written(bool extra) override { wrote_tilt_start_ = wrote_tilt_start_ || extra; }
  void after_frames() override;
  [[nodiscard]] bool finished() const override { return sim_.system->step_count() >= steps_total_; }
  bool finish() override { return true; }
  [[nodiscard]] bool writes_closing_frame() const override { return true; }
  [[nodiscard]] std::map<std::string, double> progress() const override;
  void restore_progress(const std::map<std::string, double>& values, const std::string& file) override;

  [[nodiscard]] const dem::InclineParams& params() const { return sim_.params; }
  /// Particles that fell below the receiving bin's floor (removed), and their mass [kg].
  [[nodiscard]] std::size_t escaped() const { return escaped_; }
  [[nodiscard]] double escaped_mass() const { return escaped_mass_; }

 private:
  static constexpr std::int64_t kCheckEvery = 256;
  dem::InclineSim sim_;
  std::int64_t steps_total_;
  std::size_t escaped_ = 0;
  double escaped_mass_ = 0.0;
  bool wrote_tilt_start_ = false;
};

}  // namespace fl::sim
