// flowlayer sim — the rotating drum's part of a run (dem/setups/drum.hpp): fill, settle,
// rotate to the protocol's end; no removal, no closing frame.
#pragma once

#include "dem/setups/drum.hpp"
#include "sim/driver.hpp"

namespace fl::sim {

class DrumRun final : public SetupRun {
 public:
  explicit DrumRun(const dem::DrumParams& p) : sim_(dem::build_drum(p)) {}

  dem::System& system() override { return *sim_.system; }
  dem::Factory* factory() override { return sim_.factory.get(); }
  [[nodiscard]] SetupKind kind() const override { return SetupKind::Drum; }
  [[nodiscard]] double end_time() const override { return sim_.params.end_time(); }
  [[nodiscard]] std::int64_t max_steps() const override;
  [[nodiscard]] bool finished() const override;
  bool finish() override { return false; }
  [[nodiscard]] bool writes_closing_frame() const override { return false; }
  [[nodiscard]] const dem::DrumParams& params() const { return sim_.params; }

 private:
  dem::DrumSim sim_;
};

}  // namespace fl::sim
