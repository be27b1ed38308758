// flowlayer io — the XDMF sidecar of a run file: what each frame holds (its record) and the
// XML text that points ParaView at the run file's datasets (doc/runfile.md, "ParaView"); the
// writer writes it durably (detail/durable.hpp).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fl::io::detail {

/// What one frame group of a run file holds: enough to describe it in the sidecar.
struct FrameRecord {
  double time = 0.0;
  std::int64_t step = -1;
  hsize_t n = 0;
  bool omega = false;
  bool material = false;
  bool force = false;          ///< force [N,3] (simulate --frame-fields)
  bool contacts = false;       ///< contacts [N]
  hsize_t wall_vertices = 0;   ///< rows of walls/vertices (0: the frame has no walls)
  hsize_t wall_triangles = 0;  ///< rows of walls/triangles
};

/// The sidecar's text. Datasets are named `H5_NAME:/frames/NNNNNN/...`, with H5_NAME the run
/// file's name alone, so the reference resolves against the sidecar's own directory. One temporal
/// collection `frames` (a polyvertex grid of the particles per frame) and, when any frame has
/// walls, a second one `walls` (a triangle grid per frame with the cell array `wall`).
std::string xdmf_text(const std::string& h5_name, const std::vector<FrameRecord>& frames);

}  // namespace fl::io::detail
