// flowlayer Python module — the module itself: its parts are bound in their own files.
#include "python/bindings.hpp"

PYBIND11_MODULE(flowlayer, m) {
  m.doc() =
      "flowlayer: frames of DEM runs and other codes' snapshots, Algorithm 1 (flowing layer, inertial number), "
      "drum regimes, drum and heap KPIs, and running the paper's setups (doc/python.md).";
  fl::python::bind_errors(m);
  fl::python::bind_frames(m);
  fl::python::bind_layer(m);
  fl::python::bind_regime(m);
  fl::python::bind_kpi(m);
  fl::python::bind_run(m);
}
