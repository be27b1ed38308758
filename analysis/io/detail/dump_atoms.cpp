#include "analysis/io/detail/dump_atoms.hpp"

#include "analysis/huge_pages.hpp"
#include "analysis/io/detail/text.hpp"
#include "analysis/io/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <system_error>

namespace fl::io::detail {

namespace {

constexpr std::size_t kParallelLines = 2048;  // fewer lines are parsed on one thread

/// split_blanks into `out`.
/// Scaled (fractional) coordinates of a possibly triclinic box into lengths, in place.
void unscale(const DumpBox& b, double* p) {
  const double x = b.lo[0] + p[0] * (b.hi[0] - b.lo[0]) + p[1] * b.xy + p[2] * b.xz;
  const double y = b.lo[1] + p[1] * (b.hi[1] - b.lo[1]) + p[2] * b.yz;
  const double z = b.lo[2] + p[2] * (b.hi[2] - b.lo[2]);
  p[0] = x;
  p[1] = y;
  p[2] = z;
}

void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  const char* p = s.data();
  const char* e = p + s.size();
  while (p < e) {
    while (p < e && (*p == ' ' || *p == '\t')) ++p;
    const char* b = p;
    while (p < e && *p != ' ' && *p != '\t') ++p;
    if (p > b) out.emplace_back(b, static_cast<std::size_t>(p - b));
  }
}

[[noreturn]] void bad(const AtomContext& c, long line, const std::string& field, const std::string& message,
                      std::string_view value) {
  throw InputError(c.file, line, field, message, excerpt(value));
}

/// The ordered pass over one atom line (a line the fast pass refused): the checks in the order
/// of the columns' meaning — value count, id (then `on_id`, the duplicate check), type, position,
/// velocity and spin, size, mass — the first failing one thrown as fl::InputError.
template <class OnId>
void parse_row(const AtomContext& c, const BlockLine& l, std::vector<std::string_view>& tok, analysis::Frame& out,
               std::size_t i, OnId&& on_id) {
  const DumpColumns& cols = c.cols;
  const long line = l.line_no;
  split(l.text, tok);
  if (tok.size() != cols.names.size()) {
    bad(c, line, "ATOMS",
        "atom line has " + std::to_string(tok.size()) + " values, the 'ITEM: ATOMS' header at line " +
            std::to_string(c.header_line) + " names " + std::to_string(cols.names.size()) + " columns",
        l.text);
  }
  const auto num = [&](int col) { return parse_double(tok[col], c.file, line, cols.names[col]); };
  out.id[i] = parse_int(tok[cols.id], c.file, line, "id");
  on_id(out.id[i], tok[cols.id]);
  if (cols.type >= 0) {
    const std::int64_t t = parse_int(tok[cols.type], c.file, line, "type");
    if (t < std::numeric_limits<std::int32_t>::min() || t > std::numeric_limits<std::int32_t>::max()) {
      bad(c, line, "type", "is out of range", tok[cols.type]);
    }
    out.material[i] = static_cast<std::int32_t>(t);
  }
  const auto k = static_cast<Eigen::Index>(i);
  double p[3] = {num(cols.pos[0]), num(cols.pos[1]), num(cols.pos[2])};
  if (cols.pos_kind == PosKind::Scaled || cols.pos_kind == PosKind::ScaledUnwrapped) unscale(c.box, p);
  const double ls = c.length_scale;
  for (int a = 0; a < 3; ++a) {
    out.position(k, a) = p[a] * ls;
    out.velocity(k, a) = num(cols.vel[a]) * ls;
    if (cols.has_omega()) (*out.angular_velocity)(k, a) = num(cols.omega[a]);
  }
  double d = 0.0;
  if (cols.radius >= 0) {
    d = 2.0 * num(cols.radius) * ls;
    if (!(d > 0.0)) bad(c, line, "radius", "must be > 0", tok[cols.radius]);
  } else {
    d = num(cols.diameter) * ls;
    if (!(d > 0.0)) bad(c, line, "diameter", "must be > 0", tok[cols.diameter]);
  }
  out.diameter[k] = d;
  if (cols.mass >= 0) {
    const double m = num(cols.mass);
    if (!(m > 0.0)) bad(c, line, "mass", "must be > 0", tok[cols.mass]);
    out.mass[k] = m;
  } else {
    out.mass[k] = *c.density * std::numbers::pi * d * d * d / 6.0;
  }
}

/// What a column is read into by the fast pass.
enum Role : std::uint8_t { kSkip, kId, kType, kPos, kVel = kPos + 3, kOmega = kVel + 3, kSize = kOmega + 3, kMass };

std::vector<std::uint8_t> roles(const DumpColumns& cols) {
  std::vector<std::uint8_t> r(cols.names.size(), kSkip);
  const auto set = [&](int col, int role) {
    if (col >= 0) r[static_cast<std::size_t>(col)] = static_cast<std::uint8_t>(role);
  };
  set(cols.id, kId);
  set(cols.type, kType);
  for (int a = 0; a < 3; ++a) {
    set(cols.pos[a], kPos + a);
    set(cols.vel[a], kVel + a);
    set(cols.omega[a], kOmega + a);
  }
  set(cols.radius >= 0 ? cols.radius : cols.diameter, kSize);
  set(cols.mass, kMass);
  return r;
}

inline bool blank(char c) { return c == ' ' || c == '\t'; }

/// One number at p, ending at a blank or at e (else false: the line goes to the ordered pass).
inline bool scan_double(const char*& p, const char* e, double& v) {
  if (*p == '+') ++p;
  const auto [q, ec] = std::from_chars(p, e, v);
  if (ec != std::errc() || (q < e && !blank(*q)) || !std::isfinite(v)) return false;
  p = q;
  return true;
}

inline bool scan_int(const char*& p, const char* e, std::int64_t& v) {
  const char* b = p;
  if (*p == '+') ++p;
  const auto [q, ec] = std::from_chars(p, e, v);
  if (ec == std::errc() && (q == e || blank(*q))) {
    p = q;
    return true;
  }
  p = b;
  while (p < e && !blank(*p)) ++p;
  return try_parse_int(std::string_view(b, static_cast<std::size_t>(p - b)), v);
}

/// The fast pass over one well-formed atom line: every value read straight from the text in one
/// scan. False for anything unusual; that line is then parsed by parse_row, in order.
bool fast_row(const AtomContext& c, const std::vector<std::uint8_t>& role, std::string_view text, analysis::Frame& out,
              std::size_t i) {
  const char* p = text.data();
  const char* e = p + text.size();
  double v[kMass + 1];
  std::int64_t id = 0, type = 0;
  for (const std::uint8_t r : role) {
    while (p < e && blank(*p)) ++p;
    if (p == e) return false;  // too few values
    if (r == kSkip) {
      while (p < e && !blank(*p)) ++p;
    } else if (r == kId || r == kType) {
      if (!scan_int(p, e, r == kId ? id : type)) return false;
    } else if (!scan_double(p, e, v[r])) {
      return false;
    }
  }
  while (p < e && blank(*p)) ++p;
  if (p != e) return false;  // too many values
  const DumpColumns& cols = c.cols;
  if (cols.type >= 0) {
    if (type < std::numeric_limits<std::int32_t>::min() || type > std::numeric_limits<std::int32_t>::max()) {
      return false;
    }
    out.material[i] = static_cast<std::int32_t>(type);
  }
  out.id[i] = id;
  const auto k = static_cast<Eigen::Index>(i);
  double* pos = v + kPos;
  if (cols.pos_kind == PosKind::Scaled || cols.pos_kind == PosKind::ScaledUnwrapped) unscale(c.box, pos);
  const double ls = c.length_scale;
  for (int a = 0; a < 3; ++a) {
    out.position(k, a) = pos[a] * ls;
    out.velocity(k, a) = v[kVel + a] * ls;
    if (cols.has_omega()) (*out.angular_velocity)(k, a) = v[kOmega + a];
  }
  const double d = cols.radius >= 0 ? 2.0 * v[kSize] * ls : v[kSize] * ls;
  if (!(d > 0.0)) return false;
  out.diameter[k] = d;
  if (cols.mass >= 0) {
    if (!(v[kMass] > 0.0)) return false;
    out.mass[k] = v[kMass];
  } else {
    out.mass[k] = *c.density * std::numbers::pi * d * d * d / 6.0;
  }
  return true;
}

[[noreturn]] void twice(const AtomContext& c, long line, long first, std::string_view value) {
  throw InputError(c.file, line, "id",
                   "particle id appears twice in this frame (first at line " + std::to_string(first) + ")",
                   excerpt(value));
}

}  // namespace

void IdLines::reset(std::size_t atoms) {
  atoms_ = atoms;
  have_lo_ = false;
  sparse_.clear();
}

long IdLines::insert(std::int64_t id, long line) {
  if (!have_lo_) {
    const auto n = static_cast<std::int64_t>(atoms_);
    lo_ = id < std::numeric_limits<std::int64_t>::min() + n ? std::numeric_limits<std::int64_t>::min() : id - n;
    analysis::resize_huge(dense_, 2 * atoms_ + 1024);
    std::fill(dense_.begin(), dense_.end(), 0U);
    have_lo_ = true;
  }
  const std::uint64_t off = static_cast<std::uint64_t>(id) - static_cast<std::uint64_t>(lo_);
  if (id >= lo_ && off < dense_.size()) {
    constexpr std::uint32_t kInSparse = std::numeric_limits<std::uint32_t>::max();  // a line too large for a slot
    std::uint32_t& slot = dense_[off];
    if (slot == kInSparse) return sparse_.at(id);
    if (slot != 0) return static_cast<long>(slot);
    if (line < static_cast<long>(kInSparse)) {
      slot = static_cast<std::uint32_t>(line);
      return 0;
    }
    slot = kInSparse;
  }
  const auto [it, inserted] = sparse_.emplace(id, line);
  return inserted ? 0 : it->second;
}

void DumpAtoms::parse(const AtomContext& c, std::span<const BlockLine> lines, std::size_t first, analysis::Frame& out) {
  const auto m = static_cast<std::ptrdiff_t>(lines.size());
  ok_.assign(lines.size(), 0);
  const std::vector<std::uint8_t> role = roles(c.cols);
#pragma omp parallel for schedule(static) if (lines.size() >= kParallelLines)
  for (std::ptrdiff_t k = 0; k < m; ++k) {
    const auto u = static_cast<std::size_t>(k);
    ok_[u] = fast_row(c, role, lines[u].text, out, first + u) ? 1 : 0;
  }
  check_in_order(c, lines, first, out);
}

void DumpAtoms::check_in_order(const AtomContext& c, std::span<const BlockLine> lines, std::size_t first,
                               analysis::Frame& out) {
  std::vector<std::string_view> tok;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const BlockLine& l = lines[k];
    if (ok_[k] != 0) {
      const long before = ids_.insert(out.id[first + k], l.line_no);
      if (before != 0) {
        split(l.text, tok);
        twice(c, l.line_no, before, tok[static_cast<std::size_t>(c.cols.id)]);
      }
      continue;
    }
    // The line failed the parallel pass: parse it again in order, now throwing its first error.
    parse_row(c, l, tok, out, first + k, [&](std::int64_t id, std::string_view text) {
      const long before = ids_.insert(id, l.line_no);
      if (before != 0) twice(c, l.line_no, before, text);
    });
  }
}

}  // namespace fl::io::detail
