#include "analysis/io/detail/partial_run.hpp"

#include "analysis/io/crash_point.hpp"
#include "analysis/io/detail/durable.hpp"
#include "analysis/io/detail/global_heap.hpp"
#include "analysis/io/detail/provenance.hpp"
#include "analysis/io/error.hpp"

#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <system_error>

namespace fl::io::detail {

namespace fs = std::filesystem;

namespace {

/// The index of a frame file's name "NNNNNN.h5", or -1.
long frame_index(const std::string& name) {
  if (name.size() < 4 || name.substr(name.size() - 3) != ".h5") return -1;
  const std::string stem = name.substr(0, name.size() - 3);
  char* end = nullptr;
  const long i = std::strtol(stem.c_str(), &end, 10);
  return end != nullptr && *end == '\0' && i >= 0 && stem == frame_name(i) ? i : -1;
}

/// The header of `p`: the root attributes of a run file, identity, frame_files, then what `body`
/// writes (/setup, /provenance). Built in memory and written durably.
void write_header(const PartialRun& p, const std::string& run_id,
                  const std::function<void(hid_t, const std::string&)>& body) {
  const std::string file = p.header.string();
  const auto image = hdf5_image(file, [&](hid_t f) {
    write_run_attrs(f, file);
    if (!run_id.empty()) write_attr(f, "", kPartialId, run_id, file);
    write_attr(f, "", kFrameFiles, p.dir.filename().string(), file);
    body(f, file);
  });
  write_file_durably(p.header, p.dir / "header.partial", image);
}

/// The group `name` at the root of `src` copied into `dst` (nothing when `src` has none).
void copy_root_group(hid_t src, hid_t dst, const char* name, const std::string& file) {
  if (H5Lexists(src, name, H5P_DEFAULT) <= 0) return;
  if (H5Ocopy(src, name, dst, name, H5P_DEFAULT, H5P_DEFAULT) < 0)
    write_fail(file, std::string("cannot copy '/") + name + "'");
}

H5Id open_read_only(const fs::path& path) {
  silence_hdf5();
  check_global_heaps(path.string());
  H5Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid())
    throw InputError(path.string(), 0, "", "cannot open HDF5 file (truncated or corrupt?): " + hdf5_error_text());
  return f;
}

/// The frame file of `index` built in memory around a copy of frames/NAME of `src_frames`.
std::vector<unsigned char> copied_frame_image(hid_t src_frames, long index, const std::string& run_id,
                                              const std::string& file) {
  return hdf5_image(file, [&](hid_t f) {
    write_attr(f, "", "format", std::string(kFrameFormat), file);
    write_attr(f, "", "version", kRunVersion, file);
    if (!run_id.empty()) write_attr(f, "", kPartialId, run_id, file);
    H5Id frames(H5Gcreate2(f, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    const std::string name = frame_name(index);
    if (!frames.valid() || H5Ocopy(src_frames, name.c_str(), frames.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
      write_fail(file, "cannot copy frame '/frames/" + name + "'");
  });
}

}  // namespace

fs::path PartialRun::frame_file(long index) const { return dir / (frame_name(index) + ".h5"); }

PartialRun partial_run(const fs::path& final_path) {
  return {with_suffix(final_path, ".partial"), with_suffix(final_path, ".partial.d")};
}

void start_partial(const PartialRun& p, const analysis::SetupMeta& setup, const std::string& run_id,
                   const std::optional<Provenance>& provenance) {
  fs::remove(p.header);
  fs::remove_all(p.dir);
  fs::create_directories(p.dir);
  try {
    write_header(p, run_id, [&](hid_t f, const std::string& file) {
      write_setup(f, setup, file);
      if (provenance) write_provenance_group(f, kProvenanceGroup, *provenance, file);
    });
  } catch (...) {
    std::error_code ec;
    fs::remove_all(p.dir, ec);  // a run that could not start leaves nothing
    throw;
  }
}

FrameInfo write_frame_file(const PartialRun& p, long index, const analysis::Frame& frame, int level,
                           const std::string& run_id) {
  const fs::path target = p.frame_file(index);
  const std::string file = target.string();
  FrameInfo info;
  const auto image = hdf5_image(file, [&](hid_t f) {
    write_attr(f, "", "format", std::string(kFrameFormat), file);
    write_attr(f, "", "version", kRunVersion, file);
    if (!run_id.empty()) write_attr(f, "", kPartialId, run_id, file);
    H5Id frames(H5Gcreate2(f, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!frames.valid()) write_fail(file, "cannot create group '/frames'");
    info = write_frame_group(frames.get(), index, frame, level, file);
  });
  write_file_durably(target, with_suffix(target, ".partial"), image);
  return info;
}

FrameInfo read_frame_file(const PartialRun& p, long index, const std::string& run_id, analysis::Frame* out) {
  const fs::path path = p.frame_file(index);
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, 0, "", "frame file does not exist");
  const H5Id f = open_read_only(path);
  std::string format, id;
  if (!read_attr_string(f.get(), "", "format", format, file) || format != kFrameFormat)
    throw InputError(file, 0, "/@format", std::string("is not '") + kFrameFormat + "'", format);
  if (!run_id.empty() && (!read_attr_string(f.get(), "", kPartialId, id, file) || id != run_id))
    throw InputError(file, 0, std::string("/@") + kPartialId,
                     "belongs to another run: the frame is run " + id + "'s, the header is run " + run_id + "'s", id);
  const H5Id frames(H5Gopen2(f.get(), "frames", H5P_DEFAULT), H5Gclose);
  if (!frames.valid()) throw InputError(file, 0, "/frames", "is not a readable group: " + hdf5_error_text());
  return read_frame(frames.get(), index, file, out);
}

long count_frame_files(const PartialRun& p) {
  long n = 0;
  std::error_code ec;
  while (fs::is_regular_file(p.frame_file(n), ec)) ++n;
  return n;
}

std::vector<FrameInfo> keep_frame_files(const PartialRun& p, long keep, const std::string& run_id) {
  const long present = count_frame_files(p);
  if (keep > present)
    throw InputError(p.header.string(), 0, "/frames",
                     "has only " + std::to_string(present) + " frames (files in " + p.dir.string() + "), cannot keep " +
                         std::to_string(keep));
  std::vector<FrameInfo> kept;
  for (long i = 0; i < (keep < 0 ? present : keep); ++i) {
    try {
      kept.push_back(read_frame_file(p, i, run_id, nullptr));
    } catch (const InputError&) {
      if (keep >= 0) throw;
      break;  // keep everything: a damaged last frame is dropped
    }
  }
  std::vector<fs::path> stale;
  fs::create_directories(p.dir);  // a header whose (empty) directory was removed by hand
  for (const auto& e : fs::directory_iterator(p.dir)) {
    const long i = frame_index(e.path().filename().string());
    if (i < 0 || i >= static_cast<long>(kept.size())) stale.push_back(e.path());
  }
  for (const fs::path& s : stale) {
    fs::remove_all(s);
    crash_point("stale file of an unfinished run removed");
  }
  return kept;
}

void split_run_file(const fs::path& source, const PartialRun& p) {
  const OpenedRun r = open_run(source);
  const std::string file = source.string();
  std::string run_id;
  read_attr_string(r.file.get(), "", kPartialId, run_id, file);
  const analysis::SetupMeta setup = read_setup(r.file.get(), file);
  fs::remove_all(p.dir);
  fs::create_directories(p.dir);
  for (long i = 0; i < r.count; ++i) {
    const fs::path target = p.frame_file(i);
    std::vector<unsigned char> image;
    try {
      image = copied_frame_image(r.frames.get(), i, run_id, target.string());
    } catch (const std::runtime_error&) {
      break;  // a frame that cannot be copied (half written): it and the later ones are dropped
    }
    write_file_durably(target, with_suffix(target, ".partial"), image);
  }
  write_header(p, run_id, [&](hid_t f, const std::string& name) {
    write_setup(f, setup, name);
    copy_root_group(r.file.get(), f, kProvenanceGroup, name);
  });
}

void add_resume_provenance(const PartialRun& p, const Provenance& provenance) {
  const H5Id old = open_read_only(p.header);
  std::string run_id;
  read_attr_string(old.get(), "", kPartialId, run_id, p.header.string());
  write_header(p, run_id, [&](hid_t f, const std::string& file) {
    copy_root_group(old.get(), f, "setup", file);
    copy_root_group(old.get(), f, kProvenanceGroup, file);
    append_resume_provenance(f, provenance, file);
  });
}

std::vector<unsigned char> merge_frame_files(const PartialRun& p, long count, const std::string& name) {
  constexpr std::size_t kGrowth = std::size_t{16} << 20;
  return hdf5_image(
      name,
      [&](hid_t f) {
        write_run_attrs(f, name);
        {
          const H5Id header = open_read_only(p.header);
          if (H5Ocopy(header.get(), "setup", f, "setup", H5P_DEFAULT, H5P_DEFAULT) < 0)
            write_fail(name, "cannot copy '/setup' from " + p.header.string());
          copy_root_group(header.get(), f, kProvenanceGroup, name);
        }
        H5Id frames(H5Gcreate2(f, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        if (!frames.valid()) write_fail(name, "cannot create group '/frames'");
        for (long i = 0; i < count; ++i) {
          const H5Id src = open_read_only(p.frame_file(i));
          const std::string frame = frame_name(i), from = "frames/" + frame;
          if (H5Ocopy(src.get(), from.c_str(), frames.get(), frame.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
            write_fail(name, "cannot copy frame '/frames/" + frame + "' from " + p.frame_file(i).string());
        }
      },
      kGrowth);
}

void remove_partial(const PartialRun& p) {
  fs::remove(p.header);
  crash_point("header of an unfinished run removed");
  fs::remove_all(p.dir);
}

}  // namespace fl::io::detail
