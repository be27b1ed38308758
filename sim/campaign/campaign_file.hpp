// flowlayer sim — campaign files (datasets/campaigns/*.toml, doc/campaigns.md): a design of
// experiments over setup parameters, the cases it is run on and the repetitions (seeds), and
// its expansion into every run with its resolved setup.
//
// A factor is addressed by a dotted path into the setup TOML (doc/setups.md, e.g.
// "interactions.particle_particle.mu_s") or a protocol option: "rpm" (protocol.rpm),
// "tilt_rate" (protocol.tilt_rate_deg), "seed" (protocol.seed). Every problem is an
// fl::InputError naming the campaign file, the line, the key or factor and the value.
#pragma once

#include "sim/campaign/design.hpp"
#include "sim/datasets_dir.hpp"
#include "sim/setup.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fl::sim {

enum class DesignKind { FullFactorial, PlackettBurman, LatinHypercube, Explicit, Adaptive };

/// "full_factorial", "plackett_burman", "latin_hypercube", "explicit", "adaptive".
[[nodiscard]] std::string_view to_string(DesignKind kind);

/// One factor of a campaign's design ([[design.factor]]).
struct CampaignFactor {
  std::string name;            ///< the key of the design's points (defaults to `path`)
  std::string path;            ///< the setup key it sets, aliases resolved ("rpm" -> "protocol.rpm")
  std::vector<double> levels;  ///< full factorial, Plackett–Burman (two: level -1, level +1)
  double lo = 0.0, hi = 0.0;   ///< Latin hypercube (with count: full factorial levels)
  bool ranged = false;         ///< lo and hi given
  long line = 0;
};

/// An adaptive design's settings (doc/campaigns.md, "Adaptive designs"): two ranged factors, an
/// initial design, then batches proposed from the records where the CI-region intersection's
/// boundary is least certain (analysis/calibration/adaptive.hpp).
struct AdaptiveSettings {
  std::string initial = "corners_centre";  ///< or "latin_hypercube" (design.samples, design.seed)
  std::size_t budget = 0;                  ///< design points at most, the initial ones included
  std::size_t batch = 1;                   ///< points proposed per step
  std::size_t candidates = 21;             ///< candidate grid nodes per axis
  std::string measured;                    ///< the measured file as given (relative: to datasets/)
  std::filesystem::path measured_path;     ///< resolved
  std::vector<std::string> kpis;           ///< record KPI names whose measured CIs are the target
  double stable_iou = 0.95;                ///< stop when consecutive intersections agree this well ...
  std::size_t stable_steps = 2;            ///< ... over this many steps in a row
};

struct CampaignDesign {
  DesignKind kind = DesignKind::FullFactorial;
  std::vector<CampaignFactor> factors;
  std::vector<std::size_t> columns;         ///< Plackett–Burman: factor k on column columns[k]
  std::size_t samples = 0;                  ///< Latin hypercube: the number of points
  std::uint64_t seed = 0;                   ///< Latin hypercube: the generator's seed
  std::vector<std::vector<double>> points;  ///< explicit: one row per point, in factor order
  AdaptiveSettings adaptive;                ///< adaptive
  long line = 0;
};

/// One setting fixed for every run of a case: a setup key and its value as TOML text.
struct CaseOverride {
  std::string path;   ///< aliases resolved
  std::string value;  ///< TOML value text ("1.0", "true", "\"A\"")
  long line = 0;
};

/// One case ([[case]]): a setup and protocol the whole design runs on.
struct CampaignCase {
  std::string name;
  SetupKind kind = SetupKind::Drum;
  std::string protocol = "paper";
  std::vector<CaseOverride> overrides;
  std::vector<std::string> kpis;  ///< drum: coi, daor; ledge: saor; incline: psi1, psi2, psi3, psimax
  long line = 0;
};

struct Campaign {
  std::string source;  ///< the file, named in every error
  std::string name, description, reference;
  CampaignDesign design;
  std::vector<DesignPoint> points;  ///< the design's points (design_points(design))
  std::vector<CampaignCase> cases;
  std::vector<std::uint64_t> seeds;  ///< the repetitions: one run per seed
};

/// The setup key a factor or override path names: "rpm" -> "protocol.rpm", "tilt_rate" ->
/// "protocol.tilt_rate_deg", "seed" -> "protocol.seed", anything else itself.
[[nodiscard]] std::string setup_path(std::string_view path);

/// The points of a design (design.hpp), in its order; an adaptive design's initial points (the
/// corners of [lo, hi] x [lo, hi] and the centre, or its Latin hypercube).
[[nodiscard]] std::vector<DesignPoint> design_points(const CampaignDesign& design);

/// The corners of [lo, hi] x [lo, hi] of the two factors (first factor slowest) and the centre,
/// or the Latin hypercube of design.samples and design.seed when initial = "latin_hypercube".
[[nodiscard]] std::vector<DesignPoint> adaptive_initial_points(const CampaignDesign& design);

/// A campaign from TOML text; `source` names it in errors.
[[nodiscard]] Campaign read_campaign(const std::string& text, const std::string& source);
[[nodiscard]] Campaign read_campaign_file(const std::filesystem::path& file);

/// The campaigns/ of the datasets (installed, or the source tree's; sim/datasets_dir.hpp, whose
/// datasets_directory() an adaptive design's measured file is relative to).
[[nodiscard]] std::filesystem::path campaigns_directory();

/// One run of a campaign.
struct RunSpec {
  /// "CASE-INDEX-HASH": the case name, the run's index in its case (3 digits at least) and the
  /// first 8 hex digits of fnv1a64 of the run's factor values and seed ("name=value\n" per
  /// factor in name order, values in their shortest round-trip form, then "seed=N\n").
  std::string id;
  std::string case_name;
  std::size_t case_index = 0;   ///< in Campaign::cases
  std::size_t run_index = 0;    ///< in its case: point_index * seeds + repetition
  std::size_t point_index = 0;  ///< in Campaign::points
  std::size_t repetition = 0;   ///< in Campaign::seeds
  DesignPoint factors;
  std::uint64_t seed = 0;  ///< the resolved setup's protocol.seed
  SetupKind kind = SetupKind::Drum;
  std::string protocol;
  std::vector<std::string> kpis;
  Setup setup;                   ///< defaults -> protocol -> case overrides -> seed -> factor values
  std::string setup_toml;        ///< to_toml(setup): every key, readable by read_setup
  std::uint64_t setup_hash = 0;  ///< fnv1a64(setup_toml)
};

/// Every run: for each case in order, each design point in order, each seed in order. The
/// overrides, the seed and the factor values are written over the case's resolved protocol
/// (resolve_setup) and read through read_setup: an unknown key or an impossible value is an
/// fl::InputError naming the campaign file, the case, the factor (or override) and the value.
[[nodiscard]] std::vector<RunSpec> expand(const Campaign& campaign);

/// FNV-1a, 64 bit (offset basis 0xcbf29ce484222325, prime 0x100000001b3), over the bytes.
[[nodiscard]] std::uint64_t fnv1a64(std::string_view bytes);

}  // namespace fl::sim
