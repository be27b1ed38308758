#include "tools/run_control.hpp"

#include "analysis/io/error.hpp"

#include <algorithm>
#include <array>
#include <string_view>

namespace fl::tools {

void RunControl::add_to(CLI::App* cmd) {
  cmd->add_option("--checkpoint-every", checkpoint_every,
                  "Write OUT.ckpt every this many simulated seconds (0 = only on a signal or --stop-at)")
      ->capture_default_str();
  cmd->add_option("--stop-at", stop_at,
                  "Stop at this simulated time [s] with a checkpoint (split a long run; continue with --resume)");
  cmd->add_flag("--resume", resume,
                "Continue the run named by --out from OUT.ckpt (interrupted or stopped), with the setup stored in it");
  cmd->add_flag("--overwrite", overwrite,
                "Start anew even though OUT.ckpt holds the checkpoint of an unfinished run (deletes it and its "
                "frames in OUT.partial); without it such a run is refused");
}

void RunControl::check() const {
  if (!(checkpoint_every >= 0.0))
    throw InputError("", 0, "--checkpoint-every", "must be >= 0 s (0 = only on interrupt)",
                     std::to_string(checkpoint_every));
  if (stop_at && !(*stop_at > 0.0)) throw InputError("", 0, "--stop-at", "must be > 0 s", std::to_string(*stop_at));
}

void reject_with_resume(const CLI::App& cmd) {
  constexpr std::array<std::string_view, 5> kAllowed = {"--out", "--threads", "--checkpoint-every", "--resume",
                                                        "--help"};
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->count() == 0) continue;
    const std::string name = opt->get_name();
    if (std::find(kAllowed.begin(), kAllowed.end(), name) == kAllowed.end())
      throw InputError("", 0, name,
                       "cannot be combined with --resume: the run continues with the setup in its checkpoint");
  }
}

}  // namespace fl::tools
