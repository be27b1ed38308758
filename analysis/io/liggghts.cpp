#include "analysis/io/liggghts.hpp"

#include "analysis/io/detail/block_source.hpp"
#include "analysis/io/detail/dump_atoms.hpp"
#include "analysis/io/detail/text.hpp"
#include "analysis/io/error.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace fl::io {
namespace fs = std::filesystem;
using detail::parse_double;
using detail::parse_int;

namespace {

constexpr std::string_view kItem = "ITEM:";

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

/// The text after "ITEM:" (trimmed), or nullopt-like empty view with ok=false.
bool item_name(std::string_view line, std::string_view& name) {
  const std::string_view t = detail::trim(line);
  if (!starts_with(t, kItem)) return false;
  name = detail::trim(t.substr(kItem.size()));
  return true;
}

using detail::DumpBox;
using detail::DumpColumns;
using detail::PosKind;

class DumpReader final : public FrameReader {
 public:
  DumpReader(const fs::path& path, const ReadOptions& options)
      : path_(path), src_(path), file_(src_.file()), options_(options) {
    if (options_.density && !(std::isfinite(*options_.density) && *options_.density > 0.0)) {
      throw std::invalid_argument("ReadOptions::density must be finite and > 0");
    }
    if (options_.timestep && !(std::isfinite(*options_.timestep) && *options_.timestep > 0.0)) {
      throw std::invalid_argument("ReadOptions::timestep must be finite and > 0");
    }
    if (!(std::isfinite(options_.length_scale) && options_.length_scale > 0.0)) {
      throw std::invalid_argument("ReadOptions::length_scale must be finite and > 0");
    }
  }

  bool next(analysis::Frame& out) override {
    for (;;) {
      if (!next_line()) {
        if (returned_ == 0) {
          if (empty_seen_ > 0) {
            throw InputError(file_, src_.line_no(), "NUMBER OF ATOMS",
                             "file has no particles: all " + std::to_string(empty_seen_) + " frames are empty");
          }
          throw InputError(file_, src_.line_no(), "TIMESTEP", "file is empty: no 'ITEM: TIMESTEP' found");
        }
        return false;
      }
      if (read_frame(out)) {
        ++returned_;
        return true;
      }
    }
  }

  [[nodiscard]] const fs::path& path() const override { return path_; }

 private:
  /// Load the next non-blank line into line_ (from the look-ahead if any). False at EOF.
  bool next_line() {
    if (have_pending_) {
      have_pending_ = false;
      line_ = pending_;
      line_no_ = pending_no_;
      return true;
    }
    std::string_view line;
    while (src_.getline(line)) {
      if (!detail::is_blank(line)) {
        line_.assign(line);
        line_no_ = src_.line_no();
        return true;
      }
    }
    line_no_ = src_.line_no();
    return false;
  }

  [[noreturn]] void fail(const std::string& field, const std::string& message, std::string_view value = {}) const {
    throw InputError(file_, line_no_, field, message, detail::excerpt(value));
  }

  /// Read "ITEM: <want>"; `line_` already holds the candidate line.
  void expect_item(std::string_view want, std::string_view& rest) {
    std::string_view name;
    if (!item_name(line_, name) || !starts_with(name, want)) {
      fail(std::string(want), "expected 'ITEM: " + std::string(want) + "'", line_);
    }
    rest = detail::trim(name.substr(want.size()));
  }

  void need_line(const std::string& field, const char* what) {
    if (!next_line()) fail(field, std::string("file ends early: expected ") + what);
    std::string_view name;
    if (item_name(line_, name)) fail(field, std::string("expected ") + what + ", found another ITEM line", line_);
  }

  /// Parse one frame starting at line_ (which is its first line). False for an empty frame that is skipped.
  bool read_frame(analysis::Frame& out) {
    std::string_view rest;
    std::string_view name;
    bool have_time = false;
    double item_time = 0.0;
    // Optional items LAMMPS may write before TIMESTEP.
    while (item_name(line_, name) && !starts_with(name, "TIMESTEP")) {
      if (name == "UNITS") {
        need_line("UNITS", "the units style");
      } else if (name == "TIME") {
        need_line("TIME", "the simulation time");
        item_time = parse_double(line_, file_, line_no_, "TIME");
        have_time = true;
      } else {
        fail("TIMESTEP", "expected 'ITEM: TIMESTEP' (the start of a frame)", line_);
      }
      if (!next_line()) fail("TIMESTEP", "file ends early: expected 'ITEM: TIMESTEP'");
    }
    expect_item("TIMESTEP", rest);
    const long frame_line = line_no_;
    need_line("TIMESTEP", "the step number");
    const std::int64_t step = parse_int(line_, file_, line_no_, "TIMESTEP");
    check_step_order(step);

    if (!next_line()) fail("NUMBER OF ATOMS", "file ends early: expected 'ITEM: NUMBER OF ATOMS'");
    expect_item("NUMBER OF ATOMS", rest);
    need_line("NUMBER OF ATOMS", "the number of atoms");
    const long count_line = line_no_;
    const std::int64_t n64 = parse_int(line_, file_, line_no_, "NUMBER OF ATOMS");
    if (n64 < 0) fail("NUMBER OF ATOMS", "must not be negative", line_);
    const auto n = static_cast<std::size_t>(n64);

    if (!next_line()) fail("BOX BOUNDS", "file ends early: expected 'ITEM: BOX BOUNDS'");
    expect_item("BOX BOUNDS", rest);
    const bool triclinic = starts_with(rest, "xy");
    DumpBox box;
    for (int k = 0; k < 3; ++k) {
      static const char* const kAxis[3] = {"BOX BOUNDS x", "BOX BOUNDS y", "BOX BOUNDS z"};
      need_line(kAxis[k], "a line of box bounds");
      detail::split_blanks(line_, tok_);
      const std::size_t want = triclinic ? 3 : 2;
      if (tok_.size() != want) {
        fail(kAxis[k], "expected " + std::to_string(want) + " numbers (lo hi" + (triclinic ? " tilt)" : ")"), line_);
      }
      box.lo[k] = parse_double(tok_[0], file_, line_no_, kAxis[k]);
      box.hi[k] = parse_double(tok_[1], file_, line_no_, kAxis[k]);
      if (box.lo[k] > box.hi[k]) fail(kAxis[k], "lo is above hi", line_);
      if (triclinic) {
        const double t = parse_double(tok_[2], file_, line_no_, kAxis[k]);
        (k == 0 ? box.xy : k == 1 ? box.xz : box.yz) = t;
      }
    }
    if (triclinic) {
      // The dump holds the bounding box; recover the true box (LAMMPS dump documentation).
      box.lo[0] -= std::min({0.0, box.xy, box.xz, box.xy + box.xz});
      box.hi[0] -= std::max({0.0, box.xy, box.xz, box.xy + box.xz});
      box.lo[1] -= std::min(0.0, box.yz);
      box.hi[1] -= std::max(0.0, box.yz);
    }

    if (!next_line()) fail("ATOMS", "file ends early: expected 'ITEM: ATOMS'");
    expect_item("ATOMS", rest);
    const long header_line = line_no_;
    if (line_ != cols_.header) parse_columns(rest);
    check_count_fits(n, count_line);

    if (n == 0) {
      ++empty_seen_;
      if (!options_.skip_empty_frames) {
        throw InputError(file_, count_line, "NUMBER OF ATOMS",
                         "frame at step " + std::to_string(step) + " has no particles (0 atoms)");
      }
      check_no_extra_atoms(n, count_line);
      return false;
    }

    const bool omega = cols_.has_omega();
    out.resize(n, omega);
    if (cols_.type < 0) out.material.clear();
    read_atoms(out, n, count_line, header_line, box);
    check_no_extra_atoms(n, count_line);

    out.step = step;
    out.time_in_steps = !options_.timestep && !have_time;
    if (options_.timestep) {
      out.time = static_cast<double>(step) * *options_.timestep;
    } else if (have_time) {
      out.time = item_time;
    } else {
      out.time = static_cast<double>(step);
    }
    out.setup = options_.setup ? *options_.setup : analysis::SetupMeta{};
    try {
      out.validate(file_);
    } catch (const InputError& e) {
      throw InputError(file_, frame_line, e.field(), e.message() + " (frame starting at this line)", e.value());
    }
    return true;
  }

  /// The n atom lines of a frame, block by block (each block's lines parsed in parallel).
  void read_atoms(analysis::Frame& out, std::size_t n, long count_line, long header_line, const DumpBox& box) {
    const detail::AtomContext ctx{cols_, box, options_.length_scale, options_.density, file_, header_line};
    atoms_.begin_frame(n);
    std::size_t i = 0;
    while (i < n) {
      src_.lines(n - i, kItem, block_);
      if (block_.empty()) atoms_end_early(n, i, count_line);
      atoms_.parse(ctx, block_, i, out);
      i += block_.size();
    }
  }

  /// The file ends, or an ITEM line comes, after `i` of the `n` atoms.
  [[noreturn]] void atoms_end_early(std::size_t n, std::size_t i, long count_line) {
    const std::string expected = "frame ends early: expected " + std::to_string(n) +
                                 " atoms (NUMBER OF ATOMS at line " + std::to_string(count_line) + "), read " +
                                 std::to_string(i);
    if (!next_line()) throw InputError(file_, src_.line_no(), "ATOMS", expected + " before the end of the file");
    fail("ATOMS", expected + " before the next ITEM line", line_);
  }

  /// TIMESTEP never decreases from one frame to the next (equal steps are allowed).
  void check_step_order(std::int64_t step) {
    if (have_step_ && step < last_step_) {
      fail("TIMESTEP",
           "goes back: the frame before (TIMESTEP at line " + std::to_string(last_step_line_) + ") is at step " +
               std::to_string(last_step_) + "; frames must be in step order",
           line_);
    }
    have_step_ = true;
    last_step_ = step;
    last_step_line_ = line_no_;
  }

  /// Refuse a NUMBER OF ATOMS the rest of the file cannot hold, before allocating for it: every
  /// atom line has a value and a separator per column, at least two bytes each.
  void check_count_fits(std::size_t n, long count_line) const {
    const std::uint64_t per_atom = 2 * static_cast<std::uint64_t>(cols_.names.size());
    const std::uint64_t room = src_.remaining_bound();
    if (static_cast<std::uint64_t>(n) <= room / per_atom) return;
    throw InputError(file_, count_line, "NUMBER OF ATOMS",
                     "is more atoms than the rest of the file can hold (" + std::to_string(cols_.names.size()) +
                         " columns need at least " + std::to_string(per_atom) + " bytes per atom line, at most " +
                         std::to_string(room) + " bytes remain)",
                     std::to_string(n));
  }

  /// After a frame: the next non-blank line must start a new frame (or the file must end).
  void check_no_extra_atoms(std::size_t n, long count_line) {
    if (!next_line()) return;
    std::string_view name;
    if (!item_name(line_, name)) {
      fail(
          "ATOMS",
          "more atom lines than NUMBER OF ATOMS (" + std::to_string(n) + " at line " + std::to_string(count_line) + ")",
          line_);
    }
    pending_ = line_;
    pending_no_ = line_no_;
    have_pending_ = true;
  }

  void parse_columns(std::string_view rest) {
    DumpColumns c;
    c.header = line_;
    detail::split_blanks(rest, tok_);
    for (std::string_view t : tok_) c.names.emplace_back(t);
    const auto find = [&](const char* nm) -> int {
      int found = -1;
      for (std::size_t i = 0; i < c.names.size(); ++i) {
        if (c.names[i] == nm) {
          if (found >= 0) fail(nm, "column appears twice in the 'ITEM: ATOMS' header", line_);
          found = static_cast<int>(i);
        }
      }
      return found;
    };
    const std::string listed = " (columns: " + std::string(rest) + ")";
    const auto require = [&](const char* nm) {
      const int i = find(nm);
      if (i < 0) fail(nm, std::string("required column '") + nm + "' is missing from 'ITEM: ATOMS'" + listed);
      return i;
    };
    c.id = require("id");
    c.type = find("type");
    // Position: x y z, else unwrapped xu yu zu, else scaled xs ys zs, else xsu ysu zsu.
    static const char* const kSets[4][3] = {
        {"x", "y", "z"}, {"xu", "yu", "zu"}, {"xs", "ys", "zs"}, {"xsu", "ysu", "zsu"}};
    int chosen = -1;
    for (int s = 0; s < 4 && chosen < 0; ++s) {
      if (find(kSets[s][0]) >= 0 || find(kSets[s][1]) >= 0 || find(kSets[s][2]) >= 0) chosen = s;
    }
    if (chosen < 0)
      fail("x", "no position columns (x y z, xu yu zu, xs ys zs or xsu ysu zsu) in 'ITEM: ATOMS'" + listed);
    for (int k = 0; k < 3; ++k) c.pos[k] = require(kSets[chosen][k]);
    c.pos_kind = static_cast<PosKind>(chosen);
    c.vel[0] = require("vx");
    c.vel[1] = require("vy");
    c.vel[2] = require("vz");
    const int ox = find("omegax"), oy = find("omegay"), oz = find("omegaz");
    if (ox >= 0 || oy >= 0 || oz >= 0) {
      c.omega[0] = require("omegax");
      c.omega[1] = require("omegay");
      c.omega[2] = require("omegaz");
    }
    c.radius = find("radius");
    c.diameter = find("diameter");
    if (c.radius < 0 && c.diameter < 0) fail("radius", "required column 'radius' (or 'diameter') is missing" + listed);
    c.mass = find("mass");
    if (c.mass < 0 && !options_.density) {
      fail("mass",
           "column 'mass' is missing and no particle density was given: pass a density "
           "(ReadOptions::density, CLI --density) to compute mass = density*pi*d^3/6" +
               listed);
    }
    cols_ = std::move(c);
  }

  fs::path path_;
  detail::BlockSource src_;
  std::string file_;
  ReadOptions options_;
  std::string line_;
  long line_no_ = 0;
  std::string pending_;
  long pending_no_ = 0;
  bool have_pending_ = false;
  std::vector<std::string_view> tok_;
  DumpColumns cols_;
  detail::DumpAtoms atoms_;
  std::vector<detail::BlockLine> block_;
  long returned_ = 0;
  long empty_seen_ = 0;
  bool have_step_ = false;
  std::int64_t last_step_ = 0;
  long last_step_line_ = 0;
};

// ---------------------------------------------------------------- writer

class Sink {
 public:
  Sink(const fs::path& p, bool gz) : gz_(gz), name_(p.string()) {
    if (gz_) {
      g_ = gzopen(name_.c_str(), "wb6");
      if (g_ == nullptr) throw std::runtime_error(name_ + ": cannot open for writing");
    } else {
      f_ = std::fopen(name_.c_str(), "wb");
      if (f_ == nullptr) throw std::runtime_error(name_ + ": cannot open for writing");
    }
  }
  ~Sink() { finish(false); }
  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;
  void write(const std::string& s) {
    if (s.empty()) return;
    bool ok = false;
    if (gz_) {
      ok = gzwrite(g_, s.data(), static_cast<unsigned>(s.size())) == static_cast<int>(s.size());
    } else {
      ok = std::fwrite(s.data(), 1, s.size(), f_) == s.size();
    }
    if (!ok) throw std::runtime_error(name_ + ": write failed");
  }
  void finish(bool check) {
    int rc = 0;
    if (g_ != nullptr) rc = gzclose(g_) == Z_OK ? 0 : 1;
    if (f_ != nullptr) rc = std::fclose(f_) == 0 ? 0 : 1;
    g_ = nullptr;
    f_ = nullptr;
    if (check && rc != 0) throw std::runtime_error(name_ + ": cannot finish writing");
  }

 private:
  bool gz_;
  std::string name_;
  gzFile g_ = nullptr;
  std::FILE* f_ = nullptr;
};

}  // namespace

std::unique_ptr<FrameReader> open_liggghts_dump(const fs::path& path, const ReadOptions& options) {
  return std::make_unique<DumpReader>(path, options);
}

void write_liggghts_dump(const fs::path& path, const analysis::Frame& frame, const DumpWriteOptions& options) {
  const std::size_t n = frame.size();
  if (n == 0) throw std::invalid_argument(path.string() + ": cannot write a dump of a frame with no particles");
  frame.validate(path.string());
  for (std::size_t i = 0; i < frame.material.size(); ++i) {
    if (static_cast<long>(frame.material[i]) + options.type_offset < 1) {
      throw std::invalid_argument(path.string() + ": LIGGGHTS atom types start at 1, particle id " +
                                  std::to_string(frame.id[i]) + " has material " + std::to_string(frame.material[i]) +
                                  " (set DumpWriteOptions::type_offset)");
    }
  }
  std::array<double, 6> box{};
  if (options.box) {
    box = *options.box;
    for (int k = 0; k < 3; ++k) {
      if (!(box[2 * k] < box[2 * k + 1])) {
        throw std::invalid_argument(path.string() + ": box lo must be below hi on every axis");
      }
    }
  } else {
    const double pad = frame.diameter.maxCoeff();
    for (int k = 0; k < 3; ++k) {
      box[2 * k] = frame.position.col(k).minCoeff() - pad;
      box[2 * k + 1] = frame.position.col(k).maxCoeff() + pad;
    }
  }
  fs::path partial = path;
  partial += ".partial";
  const bool gz = path.extension() == ".gz";
  try {
    Sink out(partial, gz);
    std::string s;
    s.reserve(1 << 16);
    s += "ITEM: TIMESTEP\n";
    detail::append_number(s, frame.step < 0 ? std::int64_t{0} : frame.step);
    s += "\nITEM: NUMBER OF ATOMS\n";
    detail::append_number(s, static_cast<std::int64_t>(n));
    s += "\nITEM: BOX BOUNDS " + options.boundary + "\n";
    for (int k = 0; k < 3; ++k) {
      detail::append_number(s, box[2 * k]);
      s += ' ';
      detail::append_number(s, box[2 * k + 1]);
      s += '\n';
    }
    s += "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius mass\n";
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      detail::append_number(s, frame.id[i]);
      s += ' ';
      const std::int64_t type =
          frame.material.empty() ? 1 : static_cast<std::int64_t>(frame.material[i]) + options.type_offset;
      detail::append_number(s, type);
      for (int c = 0; c < 3; ++c) {
        s += ' ';
        detail::append_number(s, frame.position(k, c));
      }
      for (int c = 0; c < 3; ++c) {
        s += ' ';
        detail::append_number(s, frame.velocity(k, c));
      }
      for (int c = 0; c < 3; ++c) {
        s += ' ';
        detail::append_number(s, frame.angular_velocity ? (*frame.angular_velocity)(k, c) : 0.0);
      }
      s += ' ';
      detail::append_number(s, frame.diameter[k] / 2.0);
      s += ' ';
      detail::append_number(s, frame.mass[k]);
      s += '\n';
      if (s.size() > (1 << 16) - 512) {
        out.write(s);
        s.clear();
      }
    }
    out.write(s);
    out.finish(true);
  } catch (...) {
    std::error_code ec;
    fs::remove(partial, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) throw std::runtime_error(partial.string() + ": cannot rename onto " + path.string() + ": " + ec.message());
}

}  // namespace fl::io
