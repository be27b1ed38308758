// flowlayer — the HDF5 form of io::Provenance (analysis/io/provenance.hpp). Not a public API.
#pragma once

#include "analysis/io/provenance.hpp"

#include <hdf5.h>

#include <string>

namespace fl::io::detail {

/// The group name of the provenance (at the file's root).
inline constexpr const char* kProvenanceGroup = "provenance";

/// Write `p` as the attributes of a new group `name` under `loc`. std::runtime_error naming
/// `file` on failure.
void write_provenance_group(hid_t loc, const std::string& name, const Provenance& p, const std::string& file);

/// A resumed run's provenance: /provenance/resume_N with N one more than the resumes already
/// there (/provenance is created when the file has none).
void append_resume_provenance(hid_t file_id, const Provenance& p, const std::string& file);

}  // namespace fl::io::detail
