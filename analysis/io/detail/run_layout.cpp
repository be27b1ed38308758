#include "analysis/io/detail/run_layout.hpp"

#include "analysis/io/detail/global_heap.hpp"
#include "analysis/io/error.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace fl::io::detail {
namespace fs = std::filesystem;

namespace {
constexpr hsize_t kChunkRows = 32768;
}  // namespace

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

void write_fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": " + what + ": " + hdf5_error_text());
}

namespace {

// ---------------------------------------------------------------- writing helpers

void write_attr_raw(hid_t loc, const std::string& where, const char* name, hid_t ftype, hid_t mtype, const void* v,
                    const std::string& file) {
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  H5Id a(H5Acreate2(loc, name, ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mtype, v) < 0)
    write_fail(file, "cannot write attribute '" + where + "@" + name + "'");
}
}  // namespace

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
  H5Id t = utf8_string_type();
  const char* p = v.c_str();
  write_attr_raw(loc, where, name, t.get(), t.get(), static_cast<const void*>(&p), file);
}

namespace {

/// A scalar string dataset; `units` its units attribute (every dataset of a run file has one).
void write_string_dataset(hid_t loc, const std::string& where, const char* name, const std::string& v,
                          const char* units, const std::string& file) {
  H5Id t = utf8_string_type();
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

/// What a written frame holds, for the sidecar and resume.
FrameInfo frame_info(const analysis::Frame& frame) {
  FrameInfo info{frame.time, frame.step, static_cast<hsize_t>(frame.size()), frame.angular_velocity.has_value(),
                 !frame.material.empty()};
  info.force = frame.force.has_value();
  info.contacts = !frame.contacts.empty();
  if (frame.walls) {
    info.wall_vertices = static_cast<hsize_t>(frame.walls->vertices.rows());
    info.wall_triangles = static_cast<hsize_t>(frame.walls->triangles.rows());
  }
  return info;
}

}  // namespace

void write_run_attrs(hid_t file_id, const std::string& file) {
  write_attr(file_id, "", "format", std::string(kRunFormat), file);
  write_attr(file_id, "", "version", kRunVersion, file);
  write_attr(file_id, "", "software", std::string("flowlayer"), file);
}

void write_setup(hid_t file_id, const analysis::SetupMeta& setup, const std::string& file) {
  H5Id g(H5Gcreate2(file_id, "setup", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) write_fail(file, "cannot create group '/setup'");
  const std::string w = "/setup";
  write_attr(g.get(), w, "kind", setup.kind, file);
  write_attr(g.get(), w, "drum_radius", setup.drum_radius, file);
  write_attr(g.get(), w, "drum_center_x", setup.drum_center_x, file);
  write_attr(g.get(), w, "drum_center_z", setup.drum_center_z, file);
  write_attr(g.get(), w, "ledge_axis", setup.ledge_axis, file);
  write_attr(g.get(), w, "ledge_position", setup.ledge_position, file);
  write_attr(g.get(), w, "ledge_sign", setup.ledge_sign, file);
  write_attr(g.get(), w, "gravity", setup.gravity, file);
  write_string_dataset(g.get(), w, "setup_toml", setup.setup_text, "1", file);
}

FrameInfo write_frame_group(hid_t frames, long index, const analysis::Frame& frame, int level,
                            const std::string& file) {
  const std::string name = frame_name(index);
  const std::string gpath = "/frames/" + name;
  H5Id g(H5Gcreate2(frames, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) write_fail(file, "cannot create group '" + gpath + "'");
  const auto nn = static_cast<hsize_t>(frame.size());
  const auto put = [&](const ArraySpec& a, const void* data) { write_array(g.get(), gpath, a, data, nn, level, file); };
  write_attr(g.get(), gpath, "time", frame.time, file);
  write_attr(g.get(), gpath, "step", frame.step, file);
  put(kId, frame.id.data());
  put(kPosition, frame.position.data());
  put(kVelocity, frame.velocity.data());
  if (frame.angular_velocity) put(kAngularVelocity, frame.angular_velocity->data());
  put(kDiameter, frame.diameter.data());
  put(kMass, frame.mass.data());
  if (!frame.material.empty()) put(kMaterial, frame.material.data());
  if (frame.force) put(kForce, frame.force->data());
  if (!frame.contacts.empty()) put(kContacts, frame.contacts.data());
  if (frame.walls) write_walls(g.get(), gpath, *frame.walls, level, file);
  return frame_info(frame);
}

// ---------------------------------------------------------------- reading helpers

namespace {

bool is_numeric(hid_t type) {
  const H5T_class_t c = H5Tget_class(type);
  return c == H5T_INTEGER || c == H5T_FLOAT;
}

/// Open attribute `name` of `loc`; false if absent. Throws if it is not a single value.
bool open_attr(hid_t loc, const std::string& where, const char* name, const std::string& file, H5Id& a) {
  const htri_t ex = H5Aexists(loc, name);
  if (ex < 0) throw InputError(file, 0, where + "@" + name, "cannot be read: " + hdf5_error_text());
  if (ex == 0) return false;
  a = H5Id(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) throw InputError(file, 0, where + "@" + name, "cannot be opened: " + hdf5_error_text());
  H5Id space(H5Aget_space(a.get()), H5Sclose);
  check_single_value(space.get(), file, where + "@" + name);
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
    throw InputError(file, 0, where + "@" + name, "cannot be read: " + hdf5_error_text());
  }
  return true;
}

std::string read_string_value(hid_t obj, bool is_attr, const std::string& field, const std::string& file) {
  H5Id t(is_attr ? H5Aget_type(obj) : H5Dget_type(obj), H5Tclose);
  if (H5Tget_class(t.get()) != H5T_STRING) throw InputError(file, 0, field, "must be a string");
  if (!is_attr) {
    H5Id space(H5Dget_space(obj), H5Sclose);
    check_single_value(space.get(), file, field);
    check_stored(obj, file, field);
  }
  if (H5Tis_variable_str(t.get()) > 0) {
    H5Id mt = utf8_string_type();
    char* p = nullptr;
    const herr_t rc = is_attr ? H5Aread(obj, mt.get(), &p) : H5Dread(obj, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    if (rc < 0) throw InputError(file, 0, field, "cannot be read: " + hdf5_error_text());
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
  if (rc < 0) throw InputError(file, 0, field, "cannot be read: " + hdf5_error_text());
  std::string s(buf.data());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

}  // namespace

bool read_attr_string(hid_t loc, const std::string& where, const char* name, std::string& out,
                      const std::string& file) {
  H5Id a;
  if (!open_attr(loc, where, name, file, a)) return false;
  out = read_string_value(a.get(), true, where + "@" + name, file);
  return true;
}

namespace {

/// Open dataset gpath/name and check its shape: [n] (cols == 1) or [n, 3]; n == 0 means "learn it".
bool open_dataset(hid_t g, const std::string& gpath, const char* name, hsize_t cols, hsize_t& n, bool required,
                  const std::string& file, H5Id& d) {
  const std::string field = gpath + "/" + name;
  const htri_t ex = H5Lexists(g, name, H5P_DEFAULT);
  if (ex <= 0) {
    if (ex < 0) throw InputError(file, 0, field, "cannot be looked up: " + hdf5_error_text());
    if (required) throw InputError(file, 0, field, "dataset is missing");
    return false;
  }
  d = H5Id(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError(file, 0, field, "is not a readable dataset: " + hdf5_error_text());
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
  check_stored(d.get(), file, field);
  return true;
}

void read_dataset(const H5Id& d, hid_t mtype, void* buf, const std::string& field, const std::string& file) {
  if (H5Dread(d.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
    throw InputError(file, 0, field, "cannot be read (corrupt or truncated file?): " + hdf5_error_text());
  }
}

/// The optional walls/ subgroup of a frame: its vertex and triangle counts (checked shapes).
void read_wall_dims(hid_t frame, const std::string& gpath, const std::string& file, FrameInfo& info) {
  const htri_t ex = H5Lexists(frame, "walls", H5P_DEFAULT);
  if (ex <= 0) return;
  const std::string wpath = gpath + "/walls";
  H5Id w(H5Gopen2(frame, "walls", H5P_DEFAULT), H5Gclose);
  if (!w.valid()) throw InputError(file, 0, wpath, "is not a readable group: " + hdf5_error_text());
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

}  // namespace

/// Check frame `index` of /frames and, when `out` is given, read it. Returns its description.
FrameInfo read_frame(hid_t frames, long index, const std::string& file, analysis::Frame* out) {
  const std::string name = frame_name(index);
  const std::string gpath = "/frames/" + name;
  const htri_t ex = H5Lexists(frames, name.c_str(), H5P_DEFAULT);
  if (ex <= 0) throw InputError(file, 0, gpath, "frame group is missing (frames must be numbered 000000, 000001, ...)");
  H5Id g(H5Gopen2(frames, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(file, 0, gpath, "is not a readable group: " + hdf5_error_text());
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

OpenedRun open_run(const fs::path& path) {
  silence_hdf5();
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
  check_global_heaps(file);
  OpenedRun r;
  r.file = H5Id(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!r.file.valid()) {
    throw InputError(file, 0, "", "cannot open HDF5 file (truncated or corrupt?): " + hdf5_error_text());
  }
  std::string fmt_name;
  if (!read_attr_string(r.file.get(), "", "format", fmt_name, file)) {
    throw InputError(file, 0, "/@format", "attribute is missing: not a flowlayer run file");
  }
  if (fmt_name != kRunFormat) {
    throw InputError(file, 0, "/@format", std::string("is not '") + kRunFormat + "': not a flowlayer run file",
                     fmt_name);
  }
  std::int64_t version = 0;
  if (!read_attr_num(r.file.get(), "", "version", H5T_NATIVE_INT64, version, file)) {
    throw InputError(file, 0, "/@version", "attribute is missing");
  }
  if (version < 1 || version > kRunVersion) {
    throw InputError(file, 0, "/@version",
                     "unsupported run-file version (this build reads version " + std::to_string(kRunVersion) + ")",
                     std::to_string(version));
  }
  std::string dir_name;
  if (read_attr_string(r.file.get(), "", kFrameFiles, dir_name, file)) {  // an unfinished run's header
    if (dir_name.empty() || dir_name.find('/') != std::string::npos || dir_name == "." || dir_name == "..")
      throw InputError(file, 0, std::string("/@") + kFrameFiles, "must name a directory beside the file", dir_name);
    r.frame_dir = path.parent_path() / dir_name;
    return r;
  }
  if (H5Lexists(r.file.get(), "frames", H5P_DEFAULT) <= 0) throw InputError(file, 0, "/frames", "group is missing");
  r.frames = H5Id(H5Gopen2(r.file.get(), "frames", H5P_DEFAULT), H5Gclose);
  if (!r.frames.valid()) throw InputError(file, 0, "/frames", "is not a readable group: " + hdf5_error_text());
  H5G_info_t gi{};
  if (H5Gget_info(r.frames.get(), &gi) < 0) {
    throw InputError(file, 0, "/frames", "cannot be listed: " + hdf5_error_text());
  }
  r.count = static_cast<long>(gi.nlinks);
  return r;
}

analysis::SetupMeta read_setup(hid_t file_id, const std::string& file) {
  analysis::SetupMeta s;
  if (H5Lexists(file_id, "setup", H5P_DEFAULT) <= 0) throw InputError(file, 0, "/setup", "group is missing");
  H5Id g(H5Gopen2(file_id, "setup", H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(file, 0, "/setup", "is not a readable group: " + hdf5_error_text());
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
    if (!d.valid()) throw InputError(file, 0, "/setup/setup_toml", "cannot be opened: " + hdf5_error_text());
    s.setup_text = read_string_value(d.get(), false, "/setup/setup_toml", file);
  }
  return s;
}

}  // namespace fl::io::detail
