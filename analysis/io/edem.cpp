#include "analysis/io/edem.hpp"

#include "analysis/io/detail/csv.hpp"
#include "analysis/io/detail/text.hpp"
#include "analysis/io/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace fl::io {
namespace fs = std::filesystem;
using detail::CsvColumn;
using detail::Slot;

namespace {

struct Row {
  long line = 0;
  double time = 0.0;
  std::int64_t id = 0;
  double pos[3] = {0, 0, 0};
  double vel[3] = {0, 0, 0};
  double omega[3] = {0, 0, 0};
  double diameter = 0.0;
  double mass = 0.0;
  std::int32_t material = 0;
};

class EdemReader final : public FrameReader {
 public:
  EdemReader(const fs::path& path, const ReadOptions& options)
      : path_(path), src_(path), file_(src_.file()), options_(options) {
    if (options_.density && !(std::isfinite(*options_.density) && *options_.density > 0.0)) {
      throw std::invalid_argument("ReadOptions::density must be finite and > 0");
    }
    if (!(std::isfinite(options_.length_scale) && options_.length_scale > 0.0)) {
      throw std::invalid_argument("ReadOptions::length_scale must be finite and > 0");
    }
    find_header();
  }

  bool next(analysis::Frame& out) override {
    rows_.clear();
    first_line_.clear();
    if (have_pending_) {
      add_row(pending_);
      have_pending_ = false;
    } else {
      Row r;
      if (!read_row(r)) {
        if (returned_ == 0)
          throw InputError(file_, src_.line_no(), "row",
                           "no particle rows after the header (line " + std::to_string(header_line_) + ")");
        return false;
      }
      add_row(r);
    }
    const double t0 = rows_.front().time;
    Row r;
    while (read_row(r)) {
      if (r.time != t0) {
        if (r.time < t0) time_went_back(r, t0);
        pending_ = r;
        have_pending_ = true;
        break;
      }
      add_row(r);
    }
    fill(out);
    ++returned_;
    return true;
  }

  [[nodiscard]] const fs::path& path() const override { return path_; }

 private:
  void find_header() {
    std::string line;
    constexpr long kMaxLines = 50;
    while (src_.getline(line)) {
      if (detail::is_blank(line)) continue;
      std::vector<CsvColumn> cols;
      char delim = ',';
      if (detail::parse_csv_header(line, cols, delim)) {
        header_line_ = src_.line_no();
        delim_ = delim;
        ncols_ = cols.size();
        setup_columns(cols);
        return;
      }
      if (src_.line_no() >= kMaxLines) break;
    }
    throw InputError(file_, src_.line_no() == 0 ? 1 : src_.line_no(), "header",
                     "no CSV header row naming position columns (e.g. 'Position X', 'X') in the first " +
                         std::to_string(kMaxLines) + " lines");
  }

  /// A row of the frame being collected; an id seen before in this frame is an error.
  void add_row(const Row& r) {
    const auto [it, inserted] = first_line_.emplace(r.id, r.line);
    if (!inserted) {
      const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(Slot::Id)]);
      throw InputError(file_, r.line, names_[c],
                       "particle id appears twice in the frame at time " + detail::excerpt(std::to_string(r.time)) +
                           " (first at line " + std::to_string(it->second) + ")",
                       std::to_string(r.id));
    }
    rows_.push_back(r);
  }

  [[noreturn]] void time_went_back(const Row& r, double t0) const {
    const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(Slot::Time)]);
    throw InputError(file_, r.line, names_[c],
                     "goes back in time: the rows before (from line " + std::to_string(rows_.front().line) +
                         ") are at time " + std::to_string(t0) + "; rows must be in time order",
                     std::string(detail::trim(fields_[c])));
  }

  void setup_columns(const std::vector<CsvColumn>& cols) {
    slot_.fill(-1);
    scale_.fill(1.0);
    names_.clear();
    // Before the loop: its errors name columns.
    std::transform(cols.begin(), cols.end(), std::back_inserter(names_), [](const CsvColumn& c) { return c.name; });
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const CsvColumn& c = cols[i];
      if (c.slot == Slot::None) continue;
      const auto s = static_cast<std::size_t>(c.slot);
      if (slot_[s] >= 0) {
        throw InputError(file_, header_line_, c.name,
                         "column " + std::to_string(i + 1) + " names the same quantity as column " +
                             std::to_string(slot_[s] + 1) + " '" + names_[static_cast<std::size_t>(slot_[s])] + "'");
      }
      slot_[s] = static_cast<int>(i);
      double f = 1.0;
      if (!detail::unit_factor(c, f)) {
        throw InputError(file_, header_line_, c.name,
                         "unrecognised unit for a " + std::string(detail::quantity_name(c.slot)) +
                             " (use SI, or one of the units listed in doc/input-formats.md)",
                         c.unit);
      }
      if (c.unit.empty() && detail::is_length_like(c.slot)) f = options_.length_scale;
      scale_[s] = f;
    }
    const auto need = [&](Slot s, const char* shown) {
      if (slot_[static_cast<std::size_t>(s)] < 0) {
        throw InputError(file_, header_line_, shown,
                         std::string("required column is missing (accepted names: ") + detail::accepted_names(s) + ")");
      }
    };
    need(Slot::Id, "ID");
    need(Slot::PosX, "Position X");
    need(Slot::PosY, "Position Y");
    need(Slot::PosZ, "Position Z");
    need(Slot::VelX, "Velocity X");
    need(Slot::VelY, "Velocity Y");
    need(Slot::VelZ, "Velocity Z");
    const bool any_omega = has(Slot::AngX) || has(Slot::AngY) || has(Slot::AngZ);
    if (any_omega) {
      need(Slot::AngX, "Angular Velocity X");
      need(Slot::AngY, "Angular Velocity Y");
      need(Slot::AngZ, "Angular Velocity Z");
    }
    if (!has(Slot::Diameter) && !has(Slot::Radius)) need(Slot::Diameter, "Diameter");
    if (has(Slot::Diameter) && has(Slot::Radius)) slot_[static_cast<std::size_t>(Slot::Radius)] = -1;
    if (!has(Slot::Mass) && !options_.density) {
      throw InputError(file_, header_line_, "Mass",
                       "column is missing and no particle density was given: pass a density (ReadOptions::density, "
                       "CLI --density) to compute mass = density*pi*d^3/6");
    }
  }

  [[nodiscard]] bool has(Slot s) const { return slot_[static_cast<std::size_t>(s)] >= 0; }

  double value(Slot s, long line) {
    const auto k = static_cast<std::size_t>(s);
    const auto c = static_cast<std::size_t>(slot_[k]);
    return detail::parse_double(detail::csv_number_text(fields_[c], delim_, buf_), file_, line, names_[c]) * scale_[k];
  }

  bool read_row(Row& r) {
    while (src_.getline(line_)) {
      if (detail::is_blank(line_)) continue;
      const long ln = src_.line_no();
      detail::split_csv(line_, delim_, fields_);
      if (fields_.size() == ncols_ + 1 && detail::trim(fields_.back()).empty()) fields_.pop_back();
      if (fields_.size() != ncols_) {
        throw InputError(file_, ln, "row",
                         "has " + std::to_string(fields_.size()) + " fields, the header at line " +
                             std::to_string(header_line_) + " has " + std::to_string(ncols_),
                         detail::excerpt(line_));
      }
      r.line = ln;
      r.time = has(Slot::Time) ? value(Slot::Time, ln) : 0.0;
      {
        const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(Slot::Id)]);
        r.id = detail::parse_int(detail::csv_number_text(fields_[c], delim_, buf_), file_, ln, names_[c]);
      }
      for (int k = 0; k < 3; ++k) {
        r.pos[k] = value(static_cast<Slot>(static_cast<int>(Slot::PosX) + k), ln);
        r.vel[k] = value(static_cast<Slot>(static_cast<int>(Slot::VelX) + k), ln);
        if (has(Slot::AngX)) r.omega[k] = value(static_cast<Slot>(static_cast<int>(Slot::AngX) + k), ln);
      }
      const bool by_radius = !has(Slot::Diameter);
      const Slot ds = by_radius ? Slot::Radius : Slot::Diameter;
      r.diameter = value(ds, ln) * (by_radius ? 2.0 : 1.0);
      if (!(r.diameter > 0.0)) {
        const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(ds)]);
        throw InputError(file_, ln, names_[c], "must be > 0", std::string(detail::trim(fields_[c])));
      }
      if (has(Slot::Mass)) {
        r.mass = value(Slot::Mass, ln);
        if (!(r.mass > 0.0)) {
          const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(Slot::Mass)]);
          throw InputError(file_, ln, names_[c], "must be > 0", std::string(detail::trim(fields_[c])));
        }
      } else {
        r.mass = *options_.density * std::numbers::pi * r.diameter * r.diameter * r.diameter / 6.0;
      }
      if (has(Slot::Type)) r.material = material(ln);
      return true;
    }
    return false;
  }

  /// Integer types are used as they are; text types (names) are numbered 1, 2, ... in order of appearance.
  std::int32_t material(long ln) {
    const auto c = static_cast<std::size_t>(slot_[static_cast<std::size_t>(Slot::Type)]);
    std::string text(detail::trim(fields_[c]));
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"') text = text.substr(1, text.size() - 2);
    std::int64_t v = 0;
    if (!type_names_ && detail::try_parse_int(text, v)) {
      if (v < INT32_MIN || v > INT32_MAX) throw InputError(file_, ln, names_[c], "is out of range", text);
      type_numeric_ = true;
      return static_cast<std::int32_t>(v);
    }
    if (type_numeric_) throw InputError(file_, ln, names_[c], "is not an integer like the rows before", text);
    if (!type_names_) type_names_.emplace();
    auto [it, inserted] = type_names_->emplace(text, static_cast<std::int32_t>(type_names_->size() + 1));
    return it->second;
  }

  void fill(analysis::Frame& out) {
    const std::size_t n = rows_.size();
    const bool omega = has(Slot::AngX);
    out.resize(n, omega);
    if (!has(Slot::Type)) out.material.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Row& r = rows_[i];
      const auto k = static_cast<Eigen::Index>(i);
      out.id[i] = r.id;
      for (int c = 0; c < 3; ++c) {
        out.position(k, c) = r.pos[c];
        out.velocity(k, c) = r.vel[c];
        if (omega) (*out.angular_velocity)(k, c) = r.omega[c];
      }
      out.diameter[k] = r.diameter;
      out.mass[k] = r.mass;
      if (has(Slot::Type)) out.material[i] = r.material;
    }
    out.time = rows_.front().time;
    out.time_in_steps = false;
    out.step = -1;
    out.setup = options_.setup ? *options_.setup : analysis::SetupMeta{};
    try {
      out.validate(file_);
    } catch (const InputError& e) {
      throw InputError(file_, rows_.front().line, e.field(), e.message() + " (frame starting at this line)", e.value());
    }
  }

  fs::path path_;
  detail::LineSource src_;
  std::string file_;
  ReadOptions options_;
  long header_line_ = 0;
  char delim_ = ',';
  std::size_t ncols_ = 0;
  std::array<int, detail::kSlotCount> slot_{};
  std::array<double, detail::kSlotCount> scale_{};
  std::vector<std::string> names_;
  std::string line_;
  std::string buf_;
  std::vector<std::string_view> fields_;
  std::vector<Row> rows_;
  std::unordered_map<std::int64_t, long> first_line_;  // id -> line, in the frame being collected
  Row pending_;
  bool have_pending_ = false;
  long returned_ = 0;
  std::optional<std::map<std::string, std::int32_t>> type_names_;
  bool type_numeric_ = false;
};

}  // namespace

std::unique_ptr<FrameReader> open_edem_csv(const fs::path& path, const ReadOptions& options) {
  return std::make_unique<EdemReader>(path, options);
}

}  // namespace fl::io
