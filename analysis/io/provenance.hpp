// flowlayer — the provenance a run file, bed or checkpoint carries: the build that wrote it
// (version, commit, compiler and compile flags, -march=native), how the run ran (command line, threads, the
// pair kernel in use, time step) and where and when (host, UTC date). In a file it is the group
// /provenance, one attribute per field; a resumed run adds /provenance/resume_1, resume_2, ...
// with its own execution's fields. Schema: doc/runfile.md. The simulation fills it
// (sim/provenance.hpp); readers that only want frames ignore it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::io {

struct Provenance {
  std::string version;            ///< flowlayer version, e.g. "0.1.0"
  std::string commit;             ///< git commit of the build, or "unknown"
  std::string command;            ///< the full command line
  int threads = 1;                ///< OpenMP threads the force loop was given
  std::string simd_kernel;        ///< the pair kernel in use: "avx2" or "scalar"
  int simd_lanes = 1;             ///< contacts per instruction of that kernel (4 or 1)
  bool native_build = false;      ///< compiled with -march=native (FLOWLAYER_NATIVE)
  std::string compile_flags;      ///< flags of every translation unit
  std::string avx2_kernel_flags;  ///< the AVX2 kernel's own flags ("" when not built)
  std::string compiler;           ///< compiler id and version, e.g. "GNU 12.2.0"
  double dt = 0.0;                ///< [s] the time step
  std::string host;               ///< host name
  std::string date_utc;           ///< ISO 8601, e.g. "2026-01-31T12:00:00Z": when the execution started
};

/// The provenance of a file: the execution that wrote it first and each resume after it.
struct FileProvenance {
  std::optional<Provenance> run;  ///< nullopt: the file has no /provenance (written before it existed)
  std::vector<Provenance> resumes;
};

/// /provenance of a run file or state file. fl::InputError naming the file and attribute when a
/// provenance group lacks a field or holds one of the wrong type.
FileProvenance read_provenance(const std::filesystem::path& file);

}  // namespace fl::io
