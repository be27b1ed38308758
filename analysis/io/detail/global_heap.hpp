// flowlayer — a check of a file's HDF5 global heap collections before HDF5 opens it. Not a public
// API. Every variable-length string (attributes such as `format` and `units`, `/setup/setup_toml`,
// the state files' strings) lives in a global heap collection ("GCOL"). HDF5 1.10.8 decodes a
// collection's objects in a loop that advances by each object's stated size: an object 0 (free
// space) of size 0 never advances, so HDF5 loops forever, and a size beyond the collection moves
// past its end. Damaged or hostile files do this, so the readers refuse them first.
#pragma once

#include <string>

namespace fl::io::detail {

/// Scan the file for global heap collections (the signature "GCOL", version 1, within the file)
/// and walk each one's objects as HDF5 does: fl::InputError(file, 0, "global heap at byte N",
/// ...) naming the object and its size if one would not advance the walk or would end past the
/// collection. Reads the file once; a file that cannot be read is left to HDF5 to report.
void check_global_heaps(const std::string& file);

}  // namespace fl::io::detail
