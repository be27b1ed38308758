// flowlayer — what this build is and what it was compiled with (generated at build time by
// cmake/build_info.cmake from cmake/build_info.cpp.in): the provenance that run files, beds,
// checkpoints and campaign records carry (sim/provenance.hpp, doc/runfile.md).
#pragma once

#include <string_view>

namespace fl::build {

/// The project version (CMakeLists.txt's project(VERSION)), e.g. "0.1.0".
std::string_view version();
/// The git commit the build was made from (12 hex digits, "-dirty" when tracked files differed
/// from it), or "unknown" outside a git work tree (a source tarball).
std::string_view commit();
/// Compiled for the build machine's CPU (FLOWLAYER_NATIVE: -march=native).
bool native();
/// The flags every translation unit was compiled with (build type's and global options).
std::string_view compile_flags();
/// The AVX2 pair kernel's own flags; empty when the build has no AVX2 kernel (not x86-64).
std::string_view avx2_kernel_flags();
/// Compiler id and version, e.g. "GNU 12.2.0" (CMake's compiler id).
std::string_view compiler();

}  // namespace fl::build
