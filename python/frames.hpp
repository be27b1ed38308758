// flowlayer Python module — what the bindings share about frames: a Frame from a Python object
// and the sources of the analysis functions (files or frames).
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/reader.hpp"

#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

namespace fl::python {

namespace py = pybind11;

/// What an analysis function reads: file paths (str or os.PathLike) or Frame objects, one or a
/// sequence of them (not both kinds).
struct Source {
  std::vector<std::string> files;
  std::vector<analysis::Frame*> frames;
  py::list keep;  ///< the Frame objects, alive while the source is used
  [[nodiscard]] bool from_files() const { return !files.empty(); }
};
/// TypeError for anything else; ValueError for an empty sequence.
Source source_of(const py::handle& obj, const char* function);

/// The frame with a 0-based index (default 0), or the first nearest to `time`; fl::InputError
/// naming the file when there is no such frame.
analysis::Frame pick_frame(io::FrameReader& r, const std::string& file, std::optional<long> index,
                           std::optional<double> time);

}  // namespace fl::python
