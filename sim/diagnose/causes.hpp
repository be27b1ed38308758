// flowlayer diagnose — the registry of candidate causes: each a model extension with one
// parameter (a setup key, doc/setups.md), its physical range and the values its sensitivity runs
// sample. Names are stable (reports and scripts use them): particle-friction, particle-rolling,
// rolling-model, cohesion, wall-friction, wall-rolling, end-plate-friction, end-plate-rolling, end-plate-motion,
// restitution, stiffness, time-step, scale (and, per setup, the walls that setup has). Definitions: doc/diagnose.md.
#pragma once

#include "sim/setup.hpp"

#include <string>
#include <vector>

namespace fl::sim::diagnose {

struct Cause {
  std::string name;           ///< e.g. "wall-friction"
  std::string parameter;      ///< the setup key it sets, e.g. "interactions.particle_drum.mu_s"
  double lo = 0.0, hi = 0.0;  ///< physical range; with `relative`, factors of the base value
  bool relative = false;      ///< stiffness: the range scales the base model's value
  std::string what;           ///< one line for reports
  /// A discrete cause (a setup key with text values, e.g. the end plates' motion): its values;
  /// the parameter is the index of one of them, lo and hi are 0 and the last index.
  std::vector<std::string> choices;
  /// Keys set in proportion to the parameter: each to its base value times value / the
  /// parameter's base value (the scale cause: the fill's mass and rate with the slice's width).
  std::vector<std::string> scaled_with;
  [[nodiscard]] bool discrete() const { return !choices.empty(); }
};

/// The causes a setup kind has, in registry order.
[[nodiscard]] const std::vector<Cause>& causes_of(SetupKind kind);

/// The causes named in `list` (comma-separated; empty: all of the kind), in the list's order.
/// An unknown name is an fl::InputError on field "--causes" listing the kind's causes.
[[nodiscard]] std::vector<Cause> select_causes(SetupKind kind, const std::string& list);

/// The value of a setup key in `setup` (a number), read from its TOML form. fl::InputError when
/// the key is not a number of that setup.
[[nodiscard]] double setup_value(const Setup& setup, const std::string& key);

/// A cause's parameter in `setup`: the key's number, or the index of its text among the choices
/// of a discrete cause (fl::InputError for a text that is none of them).
[[nodiscard]] double cause_value(const Cause& c, const Setup& setup);

/// The setup-file lines that set a cause's parameter to `value` ("key = 0.3", "key = \"static\"")
/// over `base`, with the keys scaled with it (Cause::scaled_with) in proportion.
[[nodiscard]] std::string cause_overlay(const Cause& c, double value, const Setup& base);

/// The range of a cause over a base model: [lo, hi], or [lo, hi] x base for a relative cause.
[[nodiscard]] std::pair<double, double> cause_range(const Cause& c, const Setup& base);

/// The values a cause's sensitivity runs sample besides the base value: `count` values equally
/// spaced over the part of the range on each side of the base value, ends included, the base
/// value itself excluded (e.g. range [0, 1], base 0.5, count 2 -> 0, 1; base 0 -> 0.5, 1). A
/// discrete cause samples each of its other choices.
[[nodiscard]] std::vector<double> sample_values(const Cause& c, const Setup& base, std::size_t count = 2);

}  // namespace fl::sim::diagnose
