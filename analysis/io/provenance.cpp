#include "analysis/io/provenance.hpp"

#include "analysis/io/detail/global_heap.hpp"
#include "analysis/io/detail/hdf5.hpp"
#include "analysis/io/detail/provenance.hpp"
#include "analysis/io/error.hpp"

#include <cstdint>
#include <stdexcept>
#include <system_error>

namespace fl::io {

namespace fs = std::filesystem;
using detail::H5Id;

namespace {

constexpr const char* kResumePrefix = "resume_";

// ---------------------------------------------------------------- writing

struct Writer {
  hid_t group;
  std::string where, file;

  void raw(const char* name, hid_t ftype, hid_t mtype, const void* v) const {
    H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
    H5Id a(H5Acreate2(group, name, ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid() || H5Awrite(a.get(), mtype, v) < 0)
      throw std::runtime_error(file + ": cannot write attribute '" + where + "@" + name +
                               "': " + detail::hdf5_error_text());
  }
  void put(const char* name, const std::string& v) const {
    const H5Id t = detail::utf8_string_type();
    const char* p = v.c_str();
    raw(name, t.get(), t.get(), static_cast<const void*>(&p));
  }
  void put(const char* name, int v) const {
    const std::int32_t w = v;
    raw(name, H5T_STD_I32LE, H5T_NATIVE_INT32, &w);
  }
  void put(const char* name, double v) const { raw(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v); }
};

void write_fields(const Writer& w, const Provenance& p) {
  w.put("flowlayer_version", p.version);
  w.put("flowlayer_commit", p.commit);
  w.put("command", p.command);
  w.put("threads", p.threads);
  w.put("simd_kernel", p.simd_kernel);
  w.put("simd_lanes", p.simd_lanes);
  w.put("native_build", p.native_build ? 1 : 0);
  w.put("compile_flags", p.compile_flags);
  w.put("avx2_kernel_flags", p.avx2_kernel_flags);
  w.put("compiler", p.compiler);
  w.put("dt", p.dt);
  w.put("host", p.host);
  w.put("date_utc", p.date_utc);
}

// ---------------------------------------------------------------- reading

struct Reader {
  hid_t group;
  std::string where, file;

  [[nodiscard]] H5Id open(const char* name) const {
    const std::string field = where + "@" + name;
    if (H5Aexists(group, name) <= 0) throw InputError(file, 0, field, "attribute is missing");
    H5Id a(H5Aopen(group, name, H5P_DEFAULT), H5Aclose);
    H5Id space(H5Aget_space(a.get()), H5Sclose);
    if (!a.valid() || !space.valid())
      throw InputError(file, 0, field, "cannot be opened: " + detail::hdf5_error_text());
    detail::check_single_value(space.get(), file, field);
    return a;
  }
  [[nodiscard]] H5T_class_t type_class(const H5Id& a) const {
    const H5Id t(H5Aget_type(a.get()), H5Tclose);
    return H5Tget_class(t.get());
  }
  void get(const char* name, std::string& out) const {
    const H5Id a = open(name);
    const H5Id t(H5Aget_type(a.get()), H5Tclose);
    if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) <= 0)
      throw InputError(file, 0, where + "@" + name, "must be a variable-length string");
    const H5Id mt = detail::utf8_string_type();
    char* p = nullptr;
    if (H5Aread(a.get(), mt.get(), &p) < 0)
      throw InputError(file, 0, where + "@" + name, "cannot be read: " + detail::hdf5_error_text());
    out = p != nullptr ? p : "";
    H5free_memory(p);
  }
  template <class T>
  void get_number(const char* name, hid_t mtype, H5T_class_t want, T& out) const {
    const H5Id a = open(name);
    if (type_class(a) != want)
      throw InputError(file, 0, where + "@" + name, want == H5T_FLOAT ? "must be a float" : "must be an integer");
    if (H5Aread(a.get(), mtype, &out) < 0)
      throw InputError(file, 0, where + "@" + name, "cannot be read: " + detail::hdf5_error_text());
  }
  void get(const char* name, int& out) const {
    std::int32_t v = 0;
    get_number(name, H5T_NATIVE_INT32, H5T_INTEGER, v);
    out = v;
  }
  void get(const char* name, double& out) const { get_number(name, H5T_NATIVE_DOUBLE, H5T_FLOAT, out); }
};

Provenance read_fields(const Reader& r) {
  Provenance p;
  int native = 0;
  r.get("flowlayer_version", p.version);
  r.get("flowlayer_commit", p.commit);
  r.get("command", p.command);
  r.get("threads", p.threads);
  r.get("simd_kernel", p.simd_kernel);
  r.get("simd_lanes", p.simd_lanes);
  r.get("native_build", native);
  r.get("compile_flags", p.compile_flags);
  r.get("avx2_kernel_flags", p.avx2_kernel_flags);
  r.get("compiler", p.compiler);
  r.get("dt", p.dt);
  r.get("host", p.host);
  r.get("date_utc", p.date_utc);
  p.native_build = native != 0;
  return p;
}

bool has_group(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0 && H5Oexists_by_name(loc, name.c_str(), H5P_DEFAULT) > 0;
}

H5Id open_group(hid_t loc, const std::string& name, const std::string& where, const std::string& file) {
  H5Id g(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) throw InputError(file, 0, where, "is not a readable group: " + detail::hdf5_error_text());
  return g;
}

std::string resume_name(std::size_t k) { return kResumePrefix + std::to_string(k); }

void write_group(hid_t loc, const std::string& name, const std::string& where, const Provenance& p,
                 const std::string& file) {
  H5Id g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid())
    throw std::runtime_error(file + ": cannot create group '" + where + "': " + detail::hdf5_error_text());
  write_fields(Writer{g.get(), where, file}, p);
}

}  // namespace

namespace detail {

void write_provenance_group(hid_t loc, const std::string& name, const Provenance& p, const std::string& file) {
  write_group(loc, name, "/" + name, p, file);
}

void append_resume_provenance(hid_t file_id, const Provenance& p, const std::string& file) {
  if (!has_group(file_id, kProvenanceGroup)) {
    H5Id g(H5Gcreate2(file_id, kProvenanceGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw std::runtime_error(file + ": cannot create group '/provenance': " + hdf5_error_text());
  }
  const H5Id g = open_group(file_id, kProvenanceGroup, "/provenance", file);
  std::size_t k = 1;
  while (has_group(g.get(), resume_name(k))) ++k;
  write_group(g.get(), resume_name(k), "/provenance/" + resume_name(k), p, file);
}

}  // namespace detail

FileProvenance read_provenance(const fs::path& path) {
  detail::silence_hdf5();
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, 0, "", "file does not exist");
  if (H5Fis_hdf5(file.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(file, 0, "", "is not an HDF5 file");
  }
  detail::check_global_heaps(file);
  const H5Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw InputError(file, 0, "", "cannot open HDF5 file: " + detail::hdf5_error_text());
  FileProvenance out;
  if (!has_group(f.get(), detail::kProvenanceGroup)) return out;
  const H5Id g = open_group(f.get(), detail::kProvenanceGroup, "/provenance", file);
  if (H5Aexists(g.get(), "flowlayer_version") > 0) out.run = read_fields(Reader{g.get(), "/provenance", file});
  for (std::size_t k = 1; has_group(g.get(), resume_name(k)); ++k) {
    const std::string where = "/provenance/" + resume_name(k);
    const H5Id r = open_group(g.get(), resume_name(k), where, file);
    out.resumes.push_back(read_fields(Reader{r.get(), where, file}));
  }
  return out;
}

}  // namespace fl::io
