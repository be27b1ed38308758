#include "sim/setup_runs.hpp"

#include "sim/drum_run.hpp"
#include "sim/incline_run.hpp"
#include "sim/ledge_run.hpp"
#include "sim/run_meta.hpp"

#include <type_traits>
#include <variant>

namespace fl::sim {

std::unique_ptr<SetupRun> make_setup_run(const Setup& setup) {
  return std::visit(
      [](const auto& p) -> std::unique_ptr<SetupRun> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, dem::DrumParams>) {
          return std::make_unique<DrumRun>(p);
        } else if constexpr (std::is_same_v<P, dem::LedgeParams>) {
          return std::make_unique<LedgeRun>(p);
        } else {
          return std::make_unique<InclineRun>(p);
        }
      },
      setup.params);
}

analysis::SetupMeta setup_meta(const Setup& setup, const std::string& setup_toml) {
  return std::visit(
      [&](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, dem::DrumParams>) {
          return drum_meta(p, setup_toml);
        } else if constexpr (std::is_same_v<P, dem::LedgeParams>) {
          return ledge_meta(p, setup_toml);
        } else {
          return incline_meta(p, setup_toml);
        }
      },
      setup.params);
}

double first_frame_time(const Setup& setup, double drum_skip) {
  return std::visit(
      [&](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, dem::DrumParams>) {
          return p.rotation_start() + drum_skip;
        } else if constexpr (std::is_same_v<P, dem::LedgeParams>) {
          return p.hatch_time;
        } else {
          return p.hatch_time();
        }
      },
      setup.params);
}

}  // namespace fl::sim
