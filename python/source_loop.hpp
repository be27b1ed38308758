// flowlayer Python module — one loop over the frames of an analysis function's source: the
// files through the CLI's per-frame loop (setup options applied, the GIL released), or the
// caller's Frames with the setup options applied for the call only.
#pragma once

#include "analysis/io/error.hpp"
#include "python/frames.hpp"
#include "tools/analysis_options.hpp"

#include <pybind11/pybind11.h>

#include <string>

namespace fl::python {

/// Run `fn(frame, where)` on every frame of `src`, with the options' setup overrides.
template <class Fn>
void for_each_source_frame(const tools::Common& options, const Source& src, const char* verb, Fn&& fn) {
  if (src.from_files()) {
    tools::Common o = options;
    o.files = src.files;
    py::gil_scoped_release free;
    tools::for_each_frame(o, verb, [&](const analysis::Frame& f, const std::string& file) {
      tools::with_file_context(file, [&] { fn(f, file); });
    });
    return;
  }
  for (analysis::Frame* f : src.frames) {
    const analysis::SetupMeta saved = f->setup;
    try {
      tools::apply_setup(options, f->setup, "frame", true);  // a frame made in Python carries its setup
      tools::with_file_context("frame", [&] { fn(*f, std::string("frame")); });
    } catch (...) {
      f->setup = saved;
      throw;
    }
    f->setup = saved;
  }
}

}  // namespace fl::python
