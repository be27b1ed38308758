// flowlayer sim — the ledge test's part of a run (dem/setups/ledge.hpp): particles that leave
// the box are removed and counted about every millisecond of simulated time (on the step counts
// that are multiples of that interval), and the run ends when none has left for the quiet time
// after the hatch opened (the paper's rule, §3.2) or at the cap; a closing frame holds the final
// heap.
#pragma once

#include "dem/setups/ledge.hpp"
#include "sim/driver.hpp"

namespace fl::sim {

class LedgeRun final : public SetupRun {
 public:
  explicit LedgeRun(const dem::LedgeParams& p);

  dem::System& system() override { return *sim_.system; }
  dem::Factory* factory() override { return sim_.factory.get(); }
  [[nodiscard]] SetupKind kind() const override { return SetupKind::Ledge; }
  [[nodiscard]] double end_time() const override { return sim_.params.max_time; }
  [[nodiscard]] std::int64_t max_steps() const override;
  void after_steps() override;
  [[nodiscard]] bool finished() const override;
  bool finish() override;
  [[nodiscard]] bool writes_closing_frame() const override { return true; }
  [[nodiscard]] std::map<std::string, double> progress() const override;
  void restore_progress(const std::map<std::string, double>& values, const std::string& file) override;

  [[nodiscard]] const dem::LedgeParams& params() const { return sim_.params; }
  /// The stop came from the cap (max_time) while particles were still leaving.
  [[nodiscard]] bool capped() const { return capped_; }
  [[nodiscard]] std::size_t left_count() const { return left_count_; }
  [[nodiscard]] double left_mass() const { return left_mass_; }
  /// [s] the last particle's leaving (the hatch's opening while none has left).
  [[nodiscard]] double last_exit_time() const { return last_exit_; }
  /// Remove the particles out of the box now; returns how many.
  std::size_t remove_leavers();

 private:
  dem::LedgeSim sim_;
  std::int64_t check_every_;
  std::size_t left_count_ = 0;
  double left_mass_ = 0.0;
  double last_exit_;
  bool capped_ = false;
};

}  // namespace fl::sim
