#include "analysis/io/runfile.hpp"

#include "analysis/io/detail/hdf5.hpp"
#include "analysis/io/detail/provenance.hpp"
#include "analysis/io/detail/text.hpp"
#include "analysis/io/detail/xdmf.hpp"
#include "analysis/io/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace fl::io {
namespace fs = std::filesystem;
using detail::H5Id;

namespace {

constexpr const char* kFormatName = "flowlayer-run";
constexpr const char* kPartialId = "partial_id";
constexpr int kVersion = 1;
constexpr hsize_t kChunkRows = 32768;

using FrameInfo = detail::FrameRecord;

std::string frame_name(long i) {
  char b[32];
  std::snprintf(b, sizeof b, "%06ld", i);
  return b;
}

fs::path with_suffix(const fs::path& p, const char* suffix) {
  fs::path r = p;
  r += suffix;
  return r;
}

[[noreturn]] void write_fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": " + what + ": " + detail::hdf5_error_text());
}

H5Id vlen_string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return {t, H5Tclose};
}

// ---------------------------------------------------------------- writing helpers

void write_attr_raw(hid_t loc, const std::string& where, const char* name, hid_t ftype, hid_t mtype, const void* v,
                    const std::string& file) {
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  H5Id a(H5Acreate2(loc, name, ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mtype, v) < 0)
    write_fail(file, "cannot write attribute '" + where + "@" + name + "'");
}
void write_attr(hid_t loc, const std::string& where, const char* name, double v, const std::string& file) {
  write_attr_raw(loc, where, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, file);
}
void write_attr(hid_t loc, const std::string& where, const char* name, std::int64_t v, const std::string& file) {
  write_attr_raw(loc, where, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, file);
}
void write_attr(hid_t loc, const std::string& where, const char* name, int v, const std::string& file) {
  const std::int32_t w = v;
  write_attr_raw(loc, where, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &w, file);
}
void write_attr(hid_t loc, const std::string& where, const char* name, const std::string& v, const std::string& file) {
  H5Id t = vlen_string_type();
  const char* p = v.c_str();
  write_attr_raw(loc, where, name, t.get(), t.get(), static_cast<const void*>(&p), file);
}

/// A scalar string dataset; `units` its units attribute (every dataset of a run file has one).
void write_string_dataset(hid_t loc, const std::string& where, const char* name, const std::string& v,
                          const char* units, const std::string& file) {
  H5Id t = vlen_string_type();
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id d(H5Dcreate2(loc, name, t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  const char* p = v.c_str();
  if (!d.valid() || H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0) {
    write_fail(file, "cannot write dataset '" + where + "/" + name + "'");
  }
  write_attr(d.get(), where + "/" + name, "units", std::string(units), file);
}

/// One per-particle dataset, [n] or [n, cols], with its SI `units` attribute.
struct ArraySpec {
  enum class Type { I64, I32, F64 };
  const char* name;
  const char* units;
  Type type;
  hsize_t cols;
};

/// The file and memory types of a dataset.
std::pair<hid_t, hid_t> h5_types(ArraySpec::Type t) {
  switch (t) {
    case ArraySpec::Type::I64:
      return {H5T_STD_I64LE, H5T_NATIVE_INT64};
    case ArraySpec::Type::I32:
      return {H5T_STD_I32LE, H5T_NATIVE_INT32};
    case ArraySpec::Type::F64:
      break;
  }
  return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE};
}

void write_array(hid_t group, const std::string& gpath, const ArraySpec& a, const void* data, hsize_t n, int level,
                 const std::string& file) {
  const char* name = a.name;
  const hsize_t cols = a.cols;
  const int rank = cols > 1 ? 2 : 1;
  const hsize_t dims[2] = {n, cols};
  H5Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (level > 0) {
    const hsize_t chunk[2] = {std::min(n, kChunkRows), cols};
    H5Pset_chunk(dcpl.get(), rank, chunk);
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), static_cast<unsigned>(level));
  }
  const auto [ftype, mtype] = h5_types(a.type);
  H5Id d(H5Dcreate2(group, name, ftype, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.valid() || H5Dwrite(d.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    write_fail(file, "cannot write dataset '" + gpath + "/" + name + "'");
  }
  write_attr(d.get(), gpath + "/" + name, "units", std::string(a.units), file);
}

// The datasets of a frame: name, SI units ("1": a number without dimension), types, columns.
using Type = ArraySpec::Type;
constexpr ArraySpec kId{"id", "1", Type::I64, 1};
constexpr ArraySpec kPosition{"position", "m", Type::F64, 3};
constexpr ArraySpec kVelocity{"velocity", "m/s", Type::F64, 3};
constexpr ArraySpec kAngularVelocity{"angular_velocity", "rad/s", Type::F64, 3};
constexpr ArraySpec kDiameter{"diameter", "m", Type::F64, 1};
constexpr ArraySpec kMass{"mass", "kg", Type::F64, 1};
constexpr ArraySpec kMaterial{"material", "1", Type::I32, 1};
constexpr ArraySpec kForce{"force", "N", Type::F64, 3};
constexpr ArraySpec kContacts{"contacts", "1", Type::I32, 1};
constexpr ArraySpec kWallVertices{"vertices", "m", Type::F64, 3};
constexpr ArraySpec kWallTriangles{"triangles", "1", Type::I32, 3};
constexpr ArraySpec kWallIndex{"wall", "1", Type::I32, 1};

/// GPATH/walls: vertices [V,3] f64, triangles [T,3] int32, wall [T] int32 (checked first).
void write_walls(hid_t frame, const std::string& gpath, const analysis::WallMesh& w, int level,
                 const std::string& file) {
  const auto nv = static_cast<hsize_t>(w.vertices.rows()), nt = static_cast<hsize_t>(w.triangles.rows());
  if (nv == 0 || nt == 0 || w.wall.size() != nt)
    throw std::invalid_argument(file + ": " + gpath +
                                "/walls: a wall mesh needs vertices, triangles and one wall "
                                "index per triangle");
  if (w.triangles.minCoeff() < 0 || static_cast<hsize_t>(w.triangles.maxCoeff()) >= nv)
    throw std::invalid_argument(file + ": " + gpath + "/walls: a triangle names a vertex that does not exist");
  const std::string wpath = gpath + "/walls";
  H5Id g(H5Gcreate2(frame, "walls", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) write_fail(file, "cannot create group '" + wpath + "'");
  write_array(g.get(), wpath, kWallVertices, w.vertices.data(), nv, level, file);
  write_array(g.get(), wpath, kWallTriangles, w.triangles.data(), nt, level, file);
  write_array(g.get(), wpath, kWallIndex, w.wall.data(), nt, level, file);
}

// ---------------------------------------------------------------- reading helpers

bool is_numeric(hid_t type) {
  const H5T_class_t c = H5Tget_class(type);
  return c == H5T_INTEGER || c == H5T_FLOAT;
}

/// Open attribute `name` of `loc`; false if absent. Throws if it is not a single value.
bool open_attr(hid_t loc, const std::string& where, const char* name, const std::string& file, H5Id& a) {
  const htri_t ex = H5Aexists(loc, name);
  if (ex < 0) throw InputError(file, 0, where + "@" + name, "cannot be read: " + detail::hdf5_error_text());
  if (ex == 0) return false;
  a = H5Id(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) throw InputError(file, 0, where + "@" + name, "cannot be opened: " + detail::hdf5_error_text());
  H5Id space(H5Aget_space(a.get()), H5Sclose);
  detail::check_single_value(space.get(), file, where + "@" + name);
  return true;
}

template <class T>
bool read_attr_num(hid_t loc, const std::string& where, const char* name, hid_t mtype, T& out,
                   const std::string& file) {
  H5Id a;
  if (!open_attr(loc, where, name, file, a)) return false;
  H5Id t(H5Aget_type(a.get()), H5Tclose);
  if (!is_numeric(t.get())) throw InputError(file, 0, where + "@" + name, "must be a number");
  if (H5Aread(a.get(), mtype, &out) < 0) {
    throw InputError(file, 0, where + "@" + name, "cannot be read: " + detail::hdf5_error_text());
  }
  return true;
}

std::string read_string_value(hid_t obj, bool is_attr, const std::string& field, const std::string& file) {
  H5Id t(is_attr ? H5Aget_type(obj) : H5Dget_type(obj), H5Tclose);
  if (H5Tget_class(t.get()) != H5T_STRING) throw InputError(file, 0, field, "must be a string");
  if (!is_attr) {
    H5Id space(H5Dget_space(obj), H5Sclose);
    detail::check_single_value(space.get(), file, field);
    detail::check_stored(obj, file, field);
  }
  if (H5Tis_variable_str(t.get()) > 0) {
    H5Id mt = vlen_string_type();
    char* p = nullptr;
    const herr_t rc = is_attr ? H5Aread(obj, mt.get(), &p) : H5Dread(obj, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    if (rc < 0) throw InputError(file, 0, field, "cannot be read: " + detail::hdf5_error_text());
    std::string s = p != nullptr ? std::string(p) : std::string();
    H5free_memory(p);
    return s;
  }
  const std::size_t size = H5Tget_size(t.get());
  std::vector<char> buf(size + 1, '\0');
  H5Id mt(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mt.get(), size + 1);
  const herr_t rc =
      is_attr ? H5Aread(obj, mt.get(), buf.data()) : H5Dread(obj, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  if (rc < 0) throw InputError(file, 0, field, "cannot be read: " + detail::hdf5_error_text());
  std::string s(buf.data());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

bool read_attr_string(hid_t loc, const std::string& where, const char* name, std::string& out,
                      const std::string& file) {
  H5Id a;
  if (!open_attr(loc, where, name, file, a)) return false;
  out = read_string_value(a.get(), true, where + "@" + name, file);
  return true;
}

/// Open dataset gpath/name and check its shape: [n] (cols == 1) or [n, 3]; n == 0 means "learn it".
bool open_dataset(hid_t g, const std::string& gpath, const char* name, hsize_t cols, hsize_t& n, bool required,
                  const std::string& file, H5Id& d) {
  const std::string field = gpath + "/" + name;
  const htri_t ex = H5Lexists(g, name, H5P_DEFAULT);
  if (ex <= 0) {
    if (ex < 0) throw InputError(file, 0, field, "cannot be looked up: " + detail::hdf5_error_text());
    if (required) throw InputError(file, 0, field, "dataset is missing");
    return false;
  }
  d = H5Id(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError(file, 0, field, "is not a readable dataset: " + detail::hdf5_error_text());
  H5Id t(H5Dget_type(d.get()), H5Tclose);
  if (!is_numeric(t.get())) throw InputError(file, 0, field, "must hold numbers");
  H5Id space(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  const int want_rank = cols > 1 ? 2 : 1;
  hsize_t dims[2] = {0, 0};
  if (rank != want_rank || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
      (want_rank == 2 && dims[1] != cols)) {
    throw InputError(file, 0, field,
                     want_rank == 2 ? "must have shape [N,3]" : "must have shape [N] (one value per particle)");
  }
  if (n == 0) {
    n = dims[0];
  } else if (dims[0] != n) {
    throw InputError(file, 0, field,
                     "has " + std::to_string(dims[0]) + " rows, 'id' has " + std::to_string(n) + " particles");
  }
  detail::check_stored(d.get(), file, field);
  return true;
}

void read_dataset(const H5Id& d, hid_t mtype, void* buf, const std::string& field, const std::string& file) {
  if (H5Dread(d.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
    throw InputError(file, 0, field, "cannot be read (corrupt or truncated file?): " + detail::hdf5_error_text());
  }
}

/// The optional walls/ subgroup of a frame: its vertex and triangle counts (checked shapes).
void read_wall_dims(hid_t frame, const std::string& gpath, const std::string& file, FrameInfo& info) {
  const htri_t ex = H5Lexists(frame, "walls", H5P_DEFAULT);
  if (ex <= 0) return;
  const std::string wpath = gpath + "/walls";
  H5Id w(H5Gopen2(frame, "walls", H5P_DEFAULT), H5Gclose);
  if (!w.valid()) throw InputError(file, 0, wpath, "is not a readable group: " + detail::hdf5_error_text());
  H5Id v, t, k;
  open_dataset(w.get(), wpath, "vertices", 3, info.wall_vertices, true, file, v);
  open_dataset(w.get(), wpath, "triangles", 3, info.wall_triangles, true, file, t);
  open_dataset(w.get(), wpath, "wall", 1, info.wall_triangles, true, file, k);
}

/// The optional force [N,3] and contacts [N] (simulate --frame-fields).
void read_extra_fields(const H5Id& d_force, const H5Id& d_contacts, const std::string& gpath, const std::string& file,
                       const FrameInfo& info, analysis::Frame& f) {
  const auto rows = static_cast<Eigen::Index>(info.n);
  f.force.reset();
  f.contacts.clear();
  if (info.force) {
    f.force.emplace(rows, 3);
    read_dataset(d_force, H5T_NATIVE_DOUBLE, f.force->data(), gpath + "/force", file);
  }
  if (info.contacts) {
    f.contacts.resize(static_cast<std::size_t>(info.n));
    read_dataset(d_contacts, H5T_NATIVE_INT32, f.contacts.data(), gpath + "/contacts", file);
  }
}

void read_walls(hid_t frame, const std::string& gpath, const std::string& file, const FrameInfo& info,
                analysis::Frame& f) {
  f.walls.reset();
  if (info.wall_triangles == 0) return;
  const std::string wpath = gpath + "/walls";
  H5Id w(H5Gopen2(frame, "walls", H5P_DEFAULT), H5Gclose);
  hsize_t nv = info.wall_vertices, nt = info.wall_triangles;
  H5Id v, t, k;
  open_dataset(w.get(), wpath, "vertices", 3, nv, true, file, v);
  open_dataset(w.get(), wpath, "triangles", 3, nt, true, file, t);
  open_dataset(w.get(), wpath, "wall", 1, nt, true, file, k);
  analysis::WallMesh& m = f.walls.emplace();
  m.vertices.resize(static_cast<Eigen::Index>(nv), 3);
  m.triangles.resize(static_cast<Eigen::Index>(nt), 3);
  m.wall.resize(nt);
  read_dataset(v, H5T_NATIVE_DOUBLE, m.vertices.data(), wpath + "/vertices", file);
  read_dataset(t, H5T_NATIVE_INT32, m.triangles.data(), wpath + "/triangles", file);
  read_dataset(k, H5T_NATIVE_INT32, m.wall.data(), wpath + "/wall", file);
  if (m.triangles.minCoeff() < 0 || static_cast<hsize_t>(m.triangles.maxCoeff()) >= nv)
    throw InputError(file, 0, wpath + "/triangles", "names a vertex that does not exist");
}

/// Check frame `index` of /frames and, when `out` is given, read it. Returns its description.
FrameInfo read_frame(hid_t frames, long index, const std::string& file, analysis::Frame* out) {
  const std::string name = frame_name(index);
  const std::string gpath = "/frames/" + name;
  const htri_t ex = H5Lexists(frames, name.c_str(), H5P_DEFAULT);
  if (ex <= 0) throw InputError(file, 0, gpath, "frame group is missing (frames must be numbered 000000, 000001, ...)");
  H5Id g(H5Gopen2(frames, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(file, 0, gpath, "is not a readable group: " + detail::hdf5_error_text());
  FrameInfo info;
  if (!read_attr_num(g.get(), gpath, "time", H5T_NATIVE_DOUBLE, info.time, file)) {
    throw InputError(file, 0, gpath + "@time", "attribute is missing");
  }
  std::int64_t step = -1;
  if (read_attr_num(g.get(), gpath, "step", H5T_NATIVE_INT64, step, file)) info.step = step;

  hsize_t n = 0;
  H5Id d_id, d_pos, d_vel, d_omega, d_diam, d_mass, d_mat, d_force, d_contacts;
  open_dataset(g.get(), gpath, "id", 1, n, true, file, d_id);
  if (n == 0) throw InputError(file, 0, gpath + "/id", "frame has no particles (run files never hold empty frames)");
  open_dataset(g.get(), gpath, "position", 3, n, true, file, d_pos);
  open_dataset(g.get(), gpath, "velocity", 3, n, true, file, d_vel);
  open_dataset(g.get(), gpath, "diameter", 1, n, true, file, d_diam);
  open_dataset(g.get(), gpath, "mass", 1, n, true, file, d_mass);
  info.omega = open_dataset(g.get(), gpath, "angular_velocity", 3, n, false, file, d_omega);
  info.material = open_dataset(g.get(), gpath, "material", 1, n, false, file, d_mat);
  info.force = open_dataset(g.get(), gpath, "force", 3, n, false, file, d_force);
  info.contacts = open_dataset(g.get(), gpath, "contacts", 1, n, false, file, d_contacts);
  info.n = n;
  read_wall_dims(g.get(), gpath, file, info);
  if (out == nullptr) return info;

  analysis::Frame& f = *out;
  f.resize(static_cast<std::size_t>(n), info.omega);
  read_dataset(d_id, H5T_NATIVE_INT64, f.id.data(), gpath + "/id", file);
  read_dataset(d_pos, H5T_NATIVE_DOUBLE, f.position.data(), gpath + "/position", file);
  read_dataset(d_vel, H5T_NATIVE_DOUBLE, f.velocity.data(), gpath + "/velocity", file);
  read_dataset(d_diam, H5T_NATIVE_DOUBLE, f.diameter.data(), gpath + "/diameter", file);
  read_dataset(d_mass, H5T_NATIVE_DOUBLE, f.mass.data(), gpath + "/mass", file);
  if (info.omega)
    read_dataset(d_omega, H5T_NATIVE_DOUBLE, f.angular_velocity->data(), gpath + "/angular_velocity", file);
  if (info.material) {
    read_dataset(d_mat, H5T_NATIVE_INT32, f.material.data(), gpath + "/material", file);
  } else {
    f.material.clear();
  }
  read_extra_fields(d_force, d_contacts, gpath, file, info, f);
  read_walls(g.get(), gpath, file, info, f);
  f.time = info.time;
  f.time_in_steps = false;
  f.step = info.step;
  return info;
}

struct OpenedRun {
  H5Id file;
  H5Id frames;
  long count = 0;
};

/// Open a run file, check its identity, open /frames and count the frames.
OpenedRun open_run(const fs::path& path, bool writable) {
  detail::silence_hdf5();
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, 0, "", "file does not exist");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(file, 0, "", "cannot open file for reading");
  }
  const htri_t is = H5Fis_hdf5(file.c_str());
  if (is <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(file, 0, "", "is not an HDF5 file (or its header is truncated or corrupt)");
  }
  OpenedRun r;
  r.file = H5Id(H5Fopen(file.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!r.file.valid()) {
    throw InputError(file, 0, "", "cannot open HDF5 file (truncated or corrupt?): " + detail::hdf5_error_text());
  }
  std::string fmt_name;
  if (!read_attr_string(r.file.get(), "", "format", fmt_name, file)) {
    throw InputError(file, 0, "/@format", "attribute is missing: not a flowlayer run file");
  }
  if (fmt_name != kFormatName) {
    throw InputError(file, 0, "/@format", std::string("is not '") + kFormatName + "': not a flowlayer run file",
                     fmt_name);
  }
  std::int64_t version = 0;
  if (!read_attr_num(r.file.get(), "", "version", H5T_NATIVE_INT64, version, file)) {
    throw InputError(file, 0, "/@version", "attribute is missing");
  }
  if (version < 1 || version > kVersion) {
    throw InputError(file, 0, "/@version",
                     "unsupported run-file version (this build reads version " + std::to_string(kVersion) + ")",
                     std::to_string(version));
  }
  if (H5Lexists(r.file.get(), "frames", H5P_DEFAULT) <= 0) throw InputError(file, 0, "/frames", "group is missing");
  r.frames = H5Id(H5Gopen2(r.file.get(), "frames", H5P_DEFAULT), H5Gclose);
  if (!r.frames.valid()) throw InputError(file, 0, "/frames", "is not a readable group: " + detail::hdf5_error_text());
  H5G_info_t gi{};
  if (H5Gget_info(r.frames.get(), &gi) < 0) {
    throw InputError(file, 0, "/frames", "cannot be listed: " + detail::hdf5_error_text());
  }
  r.count = static_cast<long>(gi.nlinks);
  return r;
}

analysis::SetupMeta read_setup(hid_t file_id, const std::string& file) {
  analysis::SetupMeta s;
  if (H5Lexists(file_id, "setup", H5P_DEFAULT) <= 0) throw InputError(file, 0, "/setup", "group is missing");
  H5Id g(H5Gopen2(file_id, "setup", H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(file, 0, "/setup", "is not a readable group: " + detail::hdf5_error_text());
  const std::string w = "/setup";
  std::int32_t i32 = 0;
  read_attr_string(g.get(), w, "kind", s.kind, file);
  read_attr_num(g.get(), w, "drum_radius", H5T_NATIVE_DOUBLE, s.drum_radius, file);
  read_attr_num(g.get(), w, "drum_center_x", H5T_NATIVE_DOUBLE, s.drum_center_x, file);
  read_attr_num(g.get(), w, "drum_center_z", H5T_NATIVE_DOUBLE, s.drum_center_z, file);
  if (read_attr_num(g.get(), w, "ledge_axis", H5T_NATIVE_INT32, i32, file)) s.ledge_axis = i32;
  read_attr_num(g.get(), w, "ledge_position", H5T_NATIVE_DOUBLE, s.ledge_position, file);
  if (read_attr_num(g.get(), w, "ledge_sign", H5T_NATIVE_INT32, i32, file)) s.ledge_sign = i32;
  read_attr_num(g.get(), w, "gravity", H5T_NATIVE_DOUBLE, s.gravity, file);
  if (H5Lexists(g.get(), "setup_toml", H5P_DEFAULT) > 0) {
    H5Id d(H5Dopen2(g.get(), "setup_toml", H5P_DEFAULT), H5Dclose);
    if (!d.valid()) throw InputError(file, 0, "/setup/setup_toml", "cannot be opened: " + detail::hdf5_error_text());
    s.setup_text = read_string_value(d.get(), false, "/setup/setup_toml", file);
  }
  return s;
}

// ---------------------------------------------------------------- reader

class RunFileReader final : public FrameReader {
 public:
  RunFileReader(const fs::path& path, const ReadOptions& options) : path_(path), file_(path.string()) {
    OpenedRun r = open_run(path, false);
    file_id_ = std::move(r.file);
    frames_ = std::move(r.frames);
    count_ = r.count;
    setup_ = options.setup ? *options.setup : read_setup(file_id_.get(), file_);
  }
  bool next(analysis::Frame& out) override {
    if (next_ >= count_) return false;
    const long index = next_++;
    read_frame(frames_.get(), index, file_, &out);
    out.setup = setup_;
    try {
      out.validate(file_);
    } catch (const InputError& e) {
      throw InputError(file_, 0, "/frames/" + frame_name(index) + "/" + e.field(), e.message(), e.value());
    }
    return true;
  }
  [[nodiscard]] const fs::path& path() const override { return path_; }
  [[nodiscard]] long frame_count() const override { return count_; }

 private:
  fs::path path_;
  std::string file_;
  H5Id file_id_;
  H5Id frames_;
  long count_ = 0;
  long next_ = 0;
  analysis::SetupMeta setup_;
};

}  // namespace

// ---------------------------------------------------------------- writer

namespace {

/// resume(): the partial file must be the run's own (options.run_id) and hold its setup.
void check_identity(const OpenedRun& r, const std::string& file, const RunFileOptions& options) {
  if (!options.run_id.empty()) {
    std::string id;
    const std::string field = std::string("/@") + kPartialId;
    if (!read_attr_string(r.file.get(), "", kPartialId, id, file)) {
      throw InputError(file, 0, field,
                       "is missing: this file was not written by run " + options.run_id + " (the checkpoint's run)");
    }
    if (id != options.run_id) {
      throw InputError(
          file, 0, field,
          "belongs to another run: the file is run " + id + "'s, the checkpoint is run " + options.run_id + "'s", id);
    }
  }
  if (options.expect_setup_text) {
    const analysis::SetupMeta stored = read_setup(r.file.get(), file);
    if (stored.setup_text != *options.expect_setup_text) {
      throw InputError(file, 0, "/setup/setup_toml", "differs from the setup of the run being resumed");
    }
  }
}

}  // namespace

struct RunFileWriter::Impl {
  fs::path path;
  fs::path partial;
  std::string file;  // the partial file's name, for messages
  RunFileOptions options;
  H5Id file_id;
  H5Id frames;
  std::vector<FrameInfo> records;
  bool closed = false;
};

RunFileWriter::RunFileWriter(const fs::path& path, const analysis::SetupMeta& setup)
    : RunFileWriter(path, setup, RunFileOptions{}) {}

RunFileWriter::RunFileWriter(const fs::path& path, const analysis::SetupMeta& setup, const RunFileOptions& options)
    : impl_(std::make_unique<Impl>()) {
  detail::silence_hdf5();
  if (options.compression < 0 || options.compression > 9) {
    throw std::invalid_argument("RunFileOptions::compression must be 0..9, got " + std::to_string(options.compression));
  }
  Impl& m = *impl_;
  m.path = path;
  m.partial = with_suffix(path, ".partial");
  m.file = m.partial.string();
  m.options = options;
  m.file_id = H5Id(H5Fcreate(m.file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!m.file_id.valid()) write_fail(m.file, "cannot create the run file");
  const hid_t f = m.file_id.get();
  write_attr(f, "", "format", std::string(kFormatName), m.file);
  write_attr(f, "", "version", kVersion, m.file);
  write_attr(f, "", "software", std::string("flowlayer"), m.file);
  if (!options.run_id.empty()) write_attr(f, "", kPartialId, options.run_id, m.file);
  if (options.provenance) detail::write_provenance_group(f, detail::kProvenanceGroup, *options.provenance, m.file);
  {
    H5Id g(H5Gcreate2(f, "setup", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) write_fail(m.file, "cannot create group '/setup'");
    const std::string w = "/setup";
    write_attr(g.get(), w, "kind", setup.kind, m.file);
    write_attr(g.get(), w, "drum_radius", setup.drum_radius, m.file);
    write_attr(g.get(), w, "drum_center_x", setup.drum_center_x, m.file);
    write_attr(g.get(), w, "drum_center_z", setup.drum_center_z, m.file);
    write_attr(g.get(), w, "ledge_axis", setup.ledge_axis, m.file);
    write_attr(g.get(), w, "ledge_position", setup.ledge_position, m.file);
    write_attr(g.get(), w, "ledge_sign", setup.ledge_sign, m.file);
    write_attr(g.get(), w, "gravity", setup.gravity, m.file);
    write_string_dataset(g.get(), w, "setup_toml", setup.setup_text, "1", m.file);
  }
  m.frames = H5Id(H5Gcreate2(f, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!m.frames.valid()) write_fail(m.file, "cannot create group '/frames'");
  if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0) write_fail(m.file, "cannot flush");
}

RunFileWriter::RunFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RunFileWriter::~RunFileWriter() {
  if (impl_ && !impl_->closed) {
    // Keep the partial file consistent on disk; the final path is left untouched.
    impl_->frames.reset();
    impl_->file_id.reset();
  }
}

RunFileWriter::RunFileWriter(RunFileWriter&&) noexcept = default;
RunFileWriter& RunFileWriter::operator=(RunFileWriter&&) noexcept = default;

long RunFileWriter::frames_written() const { return static_cast<long>(impl_->records.size()); }
const fs::path& RunFileWriter::path() const { return impl_->path; }

void RunFileWriter::append(const analysis::Frame& frame) {
  Impl& m = *impl_;
  if (m.closed) throw std::logic_error(m.path.string() + ": append() after close()");
  const std::size_t n = frame.size();
  if (n == 0) {
    throw std::invalid_argument(m.path.string() + ": frame at time " + std::to_string(frame.time) +
                                " has no particles; run files hold no empty frames");
  }
  frame.validate(m.path.string());
  const long index = static_cast<long>(m.records.size());
  const std::string name = frame_name(index);
  const std::string gpath = "/frames/" + name;
  H5Id g(H5Gcreate2(m.frames.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) write_fail(m.file, "cannot create group '" + gpath + "'");
  try {
    const auto nn = static_cast<hsize_t>(n);
    const int level = m.options.compression;
    write_attr(g.get(), gpath, "time", frame.time, m.file);
    write_attr(g.get(), gpath, "step", frame.step, m.file);
    const auto put = [&](const ArraySpec& a, const void* data) {
      write_array(g.get(), gpath, a, data, nn, level, m.file);
    };
    put(kId, frame.id.data());
    put(kPosition, frame.position.data());
    put(kVelocity, frame.velocity.data());
    if (frame.angular_velocity) put(kAngularVelocity, frame.angular_velocity->data());
    put(kDiameter, frame.diameter.data());
    put(kMass, frame.mass.data());
    if (!frame.material.empty()) put(kMaterial, frame.material.data());
    if (frame.force) put(kForce, frame.force->data());
    if (!frame.contacts.empty()) put(kContacts, frame.contacts.data());
    if (frame.walls) write_walls(g.get(), gpath, *frame.walls, level, m.file);
    g.reset();
    if (H5Fflush(m.file_id.get(), H5F_SCOPE_LOCAL) < 0) write_fail(m.file, "cannot flush after " + gpath);
  } catch (...) {
    g.reset();
    H5Ldelete(m.frames.get(), name.c_str(), H5P_DEFAULT);  // do not leave a half-written frame behind
    H5Eclear2(H5E_DEFAULT);
    throw;
  }
  FrameInfo info{frame.time, frame.step, static_cast<hsize_t>(n), frame.angular_velocity.has_value(),
                 !frame.material.empty()};
  info.force = frame.force.has_value();
  info.contacts = !frame.contacts.empty();
  if (frame.walls) {
    info.wall_vertices = static_cast<hsize_t>(frame.walls->vertices.rows());
    info.wall_triangles = static_cast<hsize_t>(frame.walls->triangles.rows());
  }
  m.records.push_back(info);
}

void RunFileWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.frames.reset();
  if (H5Aexists(m.file_id.get(), kPartialId) > 0 && H5Adelete(m.file_id.get(), kPartialId) < 0) {
    write_fail(m.file, std::string("cannot remove the attribute '/@") + kPartialId + "'");
  }
  if (H5Fflush(m.file_id.get(), H5F_SCOPE_LOCAL) < 0) write_fail(m.file, "cannot flush");
  if (!m.file_id.reset()) write_fail(m.file, "cannot close");
  const fs::path xdmf = xdmf_sidecar_path(m.path);
  const fs::path xdmf_partial = with_suffix(xdmf, ".partial");
  detail::write_xdmf(xdmf_partial, m.path.filename().string(), m.records);
  std::error_code ec;
  fs::rename(m.partial, m.path, ec);
  if (ec) throw std::runtime_error(m.file + ": cannot rename onto " + m.path.string() + ": " + ec.message());
  fs::rename(xdmf_partial, xdmf, ec);
  if (ec)
    throw std::runtime_error(xdmf_partial.string() + ": cannot rename onto " + xdmf.string() + ": " + ec.message());
  m.closed = true;
}

RunFileWriter RunFileWriter::resume(const fs::path& path, long keep_frames, const RunFileOptions& options) {
  detail::silence_hdf5();
  auto m = std::make_unique<Impl>();
  fs::path final_path = path;
  if (final_path.extension() == ".partial") final_path.replace_extension();
  m->path = final_path;
  m->partial = with_suffix(final_path, ".partial");
  m->file = m->partial.string();
  m->options = options;
  std::error_code ec;
  if (!options.run_id.empty() && !fs::exists(m->partial, ec)) {
    throw InputError(m->file, 0, std::string("/@") + kPartialId,
                     "does not exist: the frames of run " + options.run_id +
                         " are gone (a complete run file carries no run identity to resume)");
  }
  if (!fs::exists(m->partial, ec)) {
    if (!fs::exists(final_path, ec)) {
      throw InputError(final_path.string(), 0, "", "no run file to resume (neither it nor its .partial exists)");
    }
    fs::copy_file(final_path, m->partial, fs::copy_options::overwrite_existing, ec);
    if (ec) throw std::runtime_error(final_path.string() + ": cannot copy to " + m->file + ": " + ec.message());
  }
  OpenedRun r = open_run(m->partial, true);
  check_identity(r, m->file, options);
  if (keep_frames < 0) keep_frames = r.count;
  if (keep_frames > r.count) {
    throw InputError(m->file, 0, "/frames",
                     "has only " + std::to_string(r.count) + " frames, cannot keep " + std::to_string(keep_frames));
  }
  for (long i = 0; i < keep_frames; ++i) m->records.push_back(read_frame(r.frames.get(), i, m->file, nullptr));
  // Delete every later frame group (and anything else that is not a kept frame).
  std::vector<std::string> names;
  H5Literate(
      r.frames.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  for (const std::string& name : names) {
    char* end = nullptr;
    const long idx = std::strtol(name.c_str(), &end, 10);
    if (end != nullptr && *end == '\0' && idx >= 0 && idx < keep_frames && name == frame_name(idx)) continue;
    if (H5Ldelete(r.frames.get(), name.c_str(), H5P_DEFAULT) < 0) {
      write_fail(m->file, "cannot delete '/frames/" + name + "'");
    }
  }
  if (options.provenance) detail::append_resume_provenance(r.file.get(), *options.provenance, m->file);
  if (H5Fflush(r.file.get(), H5F_SCOPE_LOCAL) < 0) write_fail(m->file, "cannot flush");
  m->file_id = std::move(r.file);
  m->frames = std::move(r.frames);
  return RunFileWriter(std::move(m));
}

std::unique_ptr<FrameReader> open_run_file(const fs::path& path, const ReadOptions& options) {
  return std::make_unique<RunFileReader>(path, options);
}

fs::path xdmf_sidecar_path(const fs::path& run_file) { return with_suffix(run_file, ".xdmf"); }

}  // namespace fl::io
