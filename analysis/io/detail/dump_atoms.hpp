// flowlayer — internal: the atom lines of a LIGGGHTS/LAMMPS dump frame, parsed in parallel
// (OpenMP) into a Frame with the serial reader's errors: the first bad line in file order,
// named by file, line, field and value. Not a public API.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/detail/block_source.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace fl::io::detail {

enum class PosKind { Wrapped, Unwrapped, Scaled, ScaledUnwrapped };

/// The "ITEM: ATOMS" header: column names and the index of each field (-1: absent).
struct DumpColumns {
  std::string header;  // the raw "ITEM: ATOMS" line, to reuse the map while it does not change
  std::vector<std::string> names;
  int id = -1, type = -1, radius = -1, diameter = -1, mass = -1;
  int pos[3] = {-1, -1, -1};
  int vel[3] = {-1, -1, -1};
  int omega[3] = {-1, -1, -1};
  PosKind pos_kind = PosKind::Wrapped;
  [[nodiscard]] bool has_omega() const { return omega[0] >= 0; }
};

/// The box of a frame (triclinic tilts 0 for an orthogonal box).
struct DumpBox {
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  double xy = 0, xz = 0, yz = 0;
};

/// What every atom line of a frame is read with.
struct AtomContext {
  const DumpColumns& cols;
  DumpBox box;
  double length_scale = 1.0;
  std::optional<double> density;  // mass from diameter when the dump has no mass column
  const std::string& file;
  long header_line = 0;
};

/// Particle ids seen in a frame, with the line of each: a dense table around the first id
/// (ids 1..N of an N-atom frame, in any order, land in it) and a hash map for the rest.
class IdLines {
 public:
  void reset(std::size_t atoms);
  /// The line of the earlier atom with this id, or 0 when the id is new (it is then recorded).
  long insert(std::int64_t id, long line);

 private:
  std::size_t atoms_ = 0;
  bool have_lo_ = false;
  std::int64_t lo_ = 0;
  std::vector<std::uint32_t> dense_;  // line numbers (0: not seen; all ones: the line is in sparse_)
  std::unordered_map<std::int64_t, long> sparse_;
};

/// The atom lines of one frame, parsed block by block.
class DumpAtoms {
 public:
  /// Before the first block of a frame of `atoms` atoms.
  void begin_frame(std::size_t atoms) { ids_.reset(atoms); }
  /// Parse `lines` into rows first, first + 1, ... of `out` (sized for the frame). Throws
  /// fl::InputError for the first bad line in file order, as a line-by-line reader would.
  void parse(const AtomContext& c, std::span<const BlockLine> lines, std::size_t first, analysis::Frame& out);

 private:
  void check_in_order(const AtomContext& c, std::span<const BlockLine> lines, std::size_t first, analysis::Frame& out);
  IdLines ids_;
  std::vector<std::uint8_t> ok_;
};

}  // namespace fl::io::detail
