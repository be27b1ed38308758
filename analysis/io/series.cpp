#include "analysis/io/series.hpp"

#include "analysis/io/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <system_error>

namespace fl::io {
namespace fs = std::filesystem;

namespace {

bool companion_or_hidden(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name.empty() || name.front() == '.') return true;
  for (const char* ext : {".xdmf", ".partial", ".ckpt"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) return true;
  }
  return false;
}

std::vector<fs::path> directory_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && !companion_or_hidden(e.path())) out.push_back(e.path());
  }
  if (ec) throw InputError(dir.string(), 0, "", "cannot list the directory: " + ec.message());
  if (out.empty()) throw InputError(dir.string(), 0, "", "the directory holds no snapshot files");
  std::sort(out.begin(), out.end());
  return out;
}

/// "t = 1.5 s" or "t = 1000 (step number)".
std::string when(double t, bool in_steps) {
  return in_steps ? fmt::format("t = {:.9g} (step number)", t) : fmt::format("t = {:.9g} s", t);
}

struct FirstFrame {
  double time = 0.0;
  bool in_steps = false;
  long count = -1;
  Format format = Format::Auto;
};

/// The first frame of `p`, read by `reader` (left open, positioned after that frame).
FirstFrame first_frame(const fs::path& p, const ReadOptions& options, std::unique_ptr<FrameReader>& reader,
                       analysis::Frame& f) {
  FirstFrame ff;
  ff.format = options.format == Format::Auto ? detect_format(p) : options.format;
  ReadOptions o = options;
  o.format = ff.format;
  reader = open_frames(p, o);
  if (!reader->next(f)) throw InputError(p.string(), 0, "", "holds no frames");
  ff.time = f.time;
  ff.in_steps = f.time_in_steps;
  ff.count = reader->frame_count();
  return ff;
}

[[noreturn]] void mixed_units(const fs::path& a, bool a_steps, const fs::path& b) {
  throw InputError(
      b.string(), 0, "time",
      fmt::format("its times are {} but those of {} are {}: give --dt (the time step) so that every "
                  "file's time is in seconds",
                  a_steps ? "in seconds" : "step numbers", a.string(), a_steps ? "step numbers" : "in seconds"));
}

}  // namespace

std::vector<fs::path> series_files(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const auto& a : args) {
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      for (auto& p : directory_files(a)) out.push_back(std::move(p));
    } else {
      if (!fs::exists(a, ec)) throw InputError(a, 0, "", "file does not exist");
      out.emplace_back(a);
    }
  }
  return out;
}

SeriesReader::SeriesReader(std::vector<fs::path> files, const ReadOptions& options) : options_(options) {
  if (files.empty()) throw InputError("", 0, "", "no snapshot files given");
  std::vector<FirstFrame> first;
  std::size_t held = 0;  // the file with the earliest first frame so far: its reader and frame are kept
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::unique_ptr<FrameReader> reader;
    analysis::Frame f;
    first.push_back(first_frame(files[k], options, reader, f));
    if (k == 0 || first[k].time < first[held].time) {
      held = k;
      held_reader_ = std::move(reader);
      held_frame_ = std::move(f);
    }
  }
  std::vector<std::size_t> order(files.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return first[a].time < first[b].time; });
  for (std::size_t k = 0; k < order.size(); ++k) {
    const FirstFrame& f = first[order[k]];
    if (k > 0) {
      const FirstFrame& prev = first[order[k - 1]];
      if (f.in_steps != prev.in_steps) mixed_units(files[order[k - 1]], prev.in_steps, files[order[k]]);
      if (f.time == prev.time) {
        throw InputError(
            files[order[k]].string(), 0, "time",
            fmt::format(
                "its first frame has the time of the first frame of {} ({}): the frames of a "
                "series need distinct times (two runs? analyse them apart; kpi drum takes each as a --repetition)",
                files[order[k - 1]].string(), when(f.time, f.in_steps)));
      }
    }
    files_.push_back(files[order[k]]);
    formats_.push_back(f.format);
    count_ = (count_ < 0 || f.count < 0) ? -1 : count_ + f.count;
  }
  // The first file in time order is the one held (its first time is the smallest, and equal
  // times were refused): its reader goes on after the frame already read.
  reader_ = std::move(held_reader_);
  have_held_ = true;
}

void SeriesReader::open(std::size_t k) {
  current_ = k;
  ReadOptions o = options_;
  o.format = formats_[k];
  reader_ = open_frames(files_[k], o);
}

bool SeriesReader::next(analysis::Frame& out) {
  if (have_held_) {
    have_held_ = false;
    out = std::move(held_frame_);
    held_frame_ = analysis::Frame{};
    any_ = true;
    last_time_ = out.time;
    last_in_steps_ = out.time_in_steps;
    return true;
  }
  out.time_in_steps = false;
  if (!reader_->next(out)) {
    if (current_ + 1 >= files_.size()) return false;
    open(current_ + 1);
    out.time_in_steps = false;
    if (!reader_->next(out)) throw InputError(files_[current_].string(), 0, "", "holds no frames");
    check_join(out);
  }
  any_ = true;
  last_time_ = out.time;
  last_in_steps_ = out.time_in_steps;
  return true;
}

void SeriesReader::check_join(const analysis::Frame& f) const {
  if (!any_) return;
  if (f.time_in_steps != last_in_steps_) mixed_units(files_[current_ - 1], last_in_steps_, files_[current_]);
  if (f.time > last_time_) return;
  throw InputError(
      files_[current_].string(), 0, "time",
      fmt::format("its first frame ({}) is not after the last frame of {} ({}): the files of a series "
                  "must not overlap in time (two runs? analyse them apart; kpi drum takes each as a --repetition)",
                  when(f.time, f.time_in_steps), files_[current_ - 1].string(), when(last_time_, last_in_steps_)));
}

const fs::path& SeriesReader::path() const { return files_[current_]; }

Format SeriesReader::format() const { return formats_[current_]; }

std::unique_ptr<SeriesReader> open_series(const std::vector<std::string>& args, const ReadOptions& options) {
  return std::make_unique<SeriesReader>(series_files(args), options);
}

std::vector<std::vector<std::string>> group_repetitions(const std::vector<std::string>& files,
                                                        const std::vector<std::vector<std::string>>& groups,
                                                        Format format) {
  std::vector<std::vector<std::string>> reps;
  std::vector<std::string> foreign;
  for (const auto& f : files) {
    std::error_code ec;
    const bool run_file = !fs::is_directory(f, ec) && detect_format(f) == Format::RunFile;
    if (run_file && (format == Format::Auto || format == Format::RunFile)) {
      reps.push_back({f});
    } else {
      foreign.push_back(f);
    }
  }
  if (!foreign.empty()) reps.push_back(foreign);
  for (const auto& g : groups) reps.push_back(g);
  if (reps.empty()) throw InputError("command line", 0, "FILE", "give the runs: FILE... and/or --repetition FILES...");
  return reps;
}

std::string series_name(const std::vector<std::string>& args, const SeriesReader& r) {
  if (args.size() == 1) return args.front();
  return fmt::format("{} .. {} ({} files)", r.files().front().string(), r.files().back().string(), r.files().size());
}

}  // namespace fl::io
