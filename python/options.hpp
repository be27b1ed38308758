// flowlayer Python module — keyword arguments as the analysis verbs' options: the CLI's option
// record (tools::Common) filled from them, so the module reads, filters and runs Algorithm 1 with
// the CLI's own translation (tools::read_options, apply_setup, layer_options) and its messages.
// A keyword is the CLI option without the dashes, '-' as '_' (doc/python.md lists them).
#pragma once

#include "tools/analysis_options.hpp"

#include <pybind11/pybind11.h>

namespace fl::python {

namespace py = pybind11;

/// Which options a function takes.
struct OptionGroups {
  bool reader = false;     ///< format, density, dt, length_scale
  bool setup = false;      ///< setup, drum_radius, drum_center, ledge_x, ledge_axis, ledge_sign, gravity, plane
  bool layer = false;      ///< bins, bins_m, speed, normalise, wall_fraction, quasi_static_below, gaseous_above
  bool intervals = false;  ///< intervals
};

/// The options from `kw`; TypeError for a keyword the function does not take, ValueError for a
/// value that is not one of the CLI's choices.
tools::Common common_options(const py::kwargs& kw, const char* function, OptionGroups groups);

/// Intervals as the CLI's text: "all", "0.1-1.0,0.3-0.7", or a sequence of (vmin, vmax) pairs.
std::string interval_text(const py::handle& obj);

}  // namespace fl::python
