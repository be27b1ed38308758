// flowlayer — EDEM-exported CSV particle data. Accepted column names: doc/input-formats.md.
#pragma once

#include "analysis/io/reader.hpp"

#include <filesystem>
#include <memory>

namespace fl::io {

/// Streamed reader of an EDEM CSV export (plain or gzip). Prefer open_frames().
std::unique_ptr<FrameReader> open_edem_csv(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace fl::io
