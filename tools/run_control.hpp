// flowlayer CLI — the options every `simulate` verb shares to control a run: checkpoints,
// a deliberate stop, resuming and starting anew over an unfinished run (sim/driver.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace fl::tools {

struct RunControl {
  double checkpoint_every = 1.0;  ///< [s] of simulated time; 0 = only on a signal or --stop-at
  std::optional<double> stop_at;
  bool resume = false, overwrite = false;
  bool checkpoint_given = false;  ///< --checkpoint-every was given (set by the verb's callback)

  void add_to(CLI::App* cmd);
  /// fl::InputError for an impossible --checkpoint-every or --stop-at.
  void check() const;
};

/// --resume takes the whole setup from the checkpoint: any option of `cmd` other than --out,
/// --threads, --checkpoint-every and --resume itself is an error naming it.
void reject_with_resume(const CLI::App& cmd);

}  // namespace fl::tools
