// flowlayer — checkpoints and particle beds: a dem::SystemState (plus the factory's state
// and the run's progress) in a state file (analysis/io/state_file.hpp, format
// "flowlayer-state"). A checkpoint lets an interrupted or deliberately stopped run continue
// bit-for-bit (`flowlayer simulate drum --resume`); a bed is the settled state at the start
// of rotation, reused by later runs (`--save-bed`, `--bed`). Schema: doc/runfile.md.
#pragma once

#include "analysis/io/provenance.hpp"
#include "dem/state.hpp"
#include "sim/frame_fields.hpp"
#include "sim/setup.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace fl::sim {

struct Checkpoint {
  std::string kind = "checkpoint";         ///< "checkpoint" (resume a run) or "bed" (start runs from it)
  SetupKind setup_kind = SetupKind::Drum;  ///< the setup that wrote it
  std::string setup_toml;                  ///< the resolved setup (as in the run file)
  /// Checkpoints: the identity of the run that wrote it, which its OUT.partial also carries
  /// (io::RunFileOptions::run_id); --resume refuses frames of another run. Empty for beds and
  /// for checkpoints of flowlayer versions before run identities.
  std::string run_id;
  /// Checkpoints: the setup's own progress (the ledge's count of leavers, the incline's escaped
  /// mass, ...), stored as `progress_<name>` attributes.
  std::map<std::string, double> setup_progress;
  dem::SystemState system;
  std::optional<dem::FactoryState> factory;
  // Progress of the run that wrote it (checkpoints only).
  std::int64_t frames_written = 0;
  double next_frame = 0.0;        ///< [s] time of the next frame to write
  double next_checkpoint = 0.0;   ///< [s] time of the next scheduled checkpoint
  double frame_interval = 0.0;    ///< [s] between frames
  double checkpoint_every = 0.0;  ///< [s] between scheduled checkpoints (0 = none)
  /// Checkpoints: the optional per-particle fields every frame of the run carries, stored as the
  /// string `frame_fields` ("force,contacts", "force", "contacts" or "none"); nullopt: a checkpoint
  /// of a flowlayer version before they were stored.
  std::optional<FrameFields> frame_fields;
  /// The execution that wrote it (the state file's /provenance; nullopt: none stored).
  std::optional<io::Provenance> provenance;
};

/// Write atomically (PATH.partial, then rename). Throws std::runtime_error naming the file.
void save_checkpoint(const std::filesystem::path& path, const Checkpoint& c);
/// A new run identity: 128 random bits as 32 hex digits.
std::string new_run_id();

/// Read and check a state file; `kind` ("checkpoint" or "bed", empty = either) must match.
/// Throws fl::InputError naming the file and field.
Checkpoint load_checkpoint(const std::filesystem::path& path, const std::string& kind = "");

}  // namespace fl::sim
