// flowlayer Python module — the parts of the module, one per source file (doc/python.md).
#pragma once

#include <pybind11/pybind11.h>

namespace fl::python {

namespace py = pybind11;

void bind_errors(py::module_& m);  ///< fl::InputError -> flowlayer.InputError (errors.cpp)
void bind_frames(py::module_& m);  ///< Frame, SetupMeta, the readers (frames.cpp)
void bind_layer(py::module_& m);   ///< Algorithm 1: layer, sweep, quiver (layer.cpp)
void bind_regime(py::module_& m);  ///< drum regimes, the inertial number (regime.cpp)
void bind_kpi(py::module_& m);     ///< drum and heap KPIs, mean +- CI (kpi.cpp)
void bind_run(py::module_& m);     ///< running a setup through the driver (run.cpp)

}  // namespace fl::python
