// flowlayer sim — the setup record: which of the paper's three setups a run is, with all of its
// parameters. The parameters every setup shares (particle material, PSD, contact law,
// particle-particle interaction, time-step fraction, seed, threads; the drum also its neighbour
// skin) live inside each dem::*Params struct; a Setup holds exactly one of them.
#pragma once

#include "dem/setups/drum.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"

#include <string>
#include <string_view>
#include <variant>

namespace fl::sim {

enum class SetupKind { Drum, Ledge, Incline };

/// "drum", "ledge", "incline".
[[nodiscard]] std::string_view to_string(SetupKind kind);
/// The kind named `name`; anything else is an fl::InputError naming `source`, `line`, `field`
/// and the value, and listing the kinds.
[[nodiscard]] SetupKind setup_kind_from_string(std::string_view name, const std::string& source = "", long line = 0,
                                               const std::string& field = "setup.kind");

using SetupParams = std::variant<dem::DrumParams, dem::LedgeParams, dem::InclineParams>;

/// One setup: its kind is the alternative the parameters hold (they cannot disagree).
struct Setup {
  SetupParams params;

  [[nodiscard]] SetupKind kind() const { return static_cast<SetupKind>(params.index()); }
  /// The built-in ("paper") parameters of a kind.
  [[nodiscard]] static Setup defaults(SetupKind kind);
  /// Throws std::invalid_argument naming the field and value of an impossible parameter
  /// (the Params struct's validate() and its contact law's).
  void validate() const;

  template <class P>
  [[nodiscard]] P& get() {
    return std::get<P>(params);
  }
  template <class P>
  [[nodiscard]] const P& get() const {
    return std::get<P>(params);
  }
};

}  // namespace fl::sim
