#include "analysis/io/state_file.hpp"

#include "analysis/io/detail/durable.hpp"
#include "analysis/io/detail/global_heap.hpp"
#include "analysis/io/detail/hdf5.hpp"
#include "analysis/io/detail/provenance.hpp"
#include "analysis/io/error.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace fl::io {
namespace fs = std::filesystem;
using detail::H5Id;

namespace {

[[noreturn]] void write_fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": " + what + ": " + detail::hdf5_error_text());
}

void put_attr(hid_t f, const std::string& name, hid_t ftype, hid_t mtype, const void* v, const std::string& file) {
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id a(H5Acreate2(f, name.c_str(), ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mtype, v) < 0) write_fail(file, "cannot write attribute '" + name + "'");
}

void put_array(hid_t f, const std::string& name, hid_t ftype, hid_t mtype, const void* data, std::size_t size,
               std::size_t cols, const std::string& file) {
  if (cols == 0 || size % cols != 0)
    throw std::invalid_argument(file + ": array '" + name + "' has " + std::to_string(size) +
                                " values, not a multiple of its " + std::to_string(cols) + " columns");
  const hsize_t dims[2] = {size / cols, cols};
  const int rank = cols > 1 ? 2 : 1;
  H5Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (dims[0] > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(dims[0], 65536), cols};
    H5Pset_chunk(dcpl.get(), rank, chunk);
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), 1);
  }
  H5Id d(H5Dcreate2(f, name.c_str(), ftype, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.valid() || (dims[0] > 0 && H5Dwrite(d.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    write_fail(file, "cannot write dataset '" + name + "'");
}

struct Reader {
  StateFile* out;
  std::string file;
};

herr_t read_attr(hid_t loc, const char* name, const H5A_info_t* /*info*/, void* data) {
  auto* r = static_cast<Reader*>(data);
  const std::string field = std::string("/@") + name;
  H5Id a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) throw InputError(r->file, 0, field, "cannot be opened: " + detail::hdf5_error_text());
  H5Id t(H5Aget_type(a.get()), H5Tclose);
  const H5T_class_t c = H5Tget_class(t.get());
  {
    H5Id space(H5Aget_space(a.get()), H5Sclose);
    detail::check_single_value(space.get(), r->file, field);
  }
  if (c == H5T_INTEGER) {
    std::int64_t v = 0;
    if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) throw InputError(r->file, 0, field, "cannot be read");
    if (std::string(name) == "version") {
      r->out->version = v;
    } else {
      r->out->i64[name] = v;
    }
  } else if (c == H5T_FLOAT) {
    double v = 0;
    if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) throw InputError(r->file, 0, field, "cannot be read");
    r->out->f64[name] = v;
  } else if (c == H5T_STRING && H5Tis_variable_str(t.get()) > 0) {
    H5Id mt = detail::utf8_string_type();
    char* p = nullptr;
    if (H5Aread(a.get(), mt.get(), &p) < 0) throw InputError(r->file, 0, field, "cannot be read");
    const std::string s = p != nullptr ? p : "";
    H5free_memory(p);
    if (std::string(name) == "format") {
      r->out->format = s;
    } else {
      r->out->text[name] = s;
    }
  } else {
    throw InputError(r->file, 0, field, "has an unsupported type (numbers and variable-length strings only)");
  }
  return 0;
}

herr_t read_link(hid_t loc, const char* name, const H5L_info_t* /*info*/, void* data) {
  auto* r = static_cast<Reader*>(data);
  if (std::string(name) == detail::kProvenanceGroup) return 0;  // read by read_provenance()
  const std::string field = std::string("/") + name;
  H5Id d(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError(r->file, 0, field, "is not a readable dataset: " + detail::hdf5_error_text());
  H5Id t(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t c = H5Tget_class(t.get());
  H5Id space(H5Dget_space(d.get()), H5Sclose);
  if (c == H5T_STRING) {
    if (H5Tis_variable_str(t.get()) <= 0) throw InputError(r->file, 0, field, "must be a variable-length string");
    detail::check_single_value(space.get(), r->file, field);
    H5Id mt = detail::utf8_string_type();
    char* p = nullptr;
    if (H5Dread(d.get(), mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
      throw InputError(r->file, 0, field, "cannot be read (truncated file?): " + detail::hdf5_error_text());
    r->out->text[name] = p != nullptr ? p : "";
    H5free_memory(p);
    return 0;
  }
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 1};
  if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
    throw InputError(r->file, 0, field, "must be an array of shape [n] or [n, cols]");
  const std::size_t rows = dims[0], cols = rank == 2 ? dims[1] : 1;
  (void)detail::checked_elements(space.get(), r->file, field);  // rows * cols does not overflow
  detail::check_stored(d.get(), r->file, field);
  const auto read = [&](hid_t mtype, void* buf) {
    if (rows * cols > 0 && H5Dread(d.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
      throw InputError(r->file, 0, field, "cannot be read (corrupt or truncated file?): " + detail::hdf5_error_text());
  };
  if (c == H5T_INTEGER) {
    StateFile::I64Array a{std::vector<std::int64_t>(rows * cols), cols};
    read(H5T_NATIVE_INT64, a.data.data());
    r->out->i64_arrays[name] = std::move(a);
  } else if (c == H5T_FLOAT) {
    StateFile::F64Array a{std::vector<double>(rows * cols), cols};
    read(H5T_NATIVE_DOUBLE, a.data.data());
    r->out->f64_arrays[name] = std::move(a);
  } else {
    throw InputError(r->file, 0, field, "has an unsupported type (numbers and strings only)");
  }
  return 0;
}

// HDF5 iteration callbacks must not throw through the C library: keep the first error.
struct Guarded {
  Reader reader;
  std::exception_ptr error;
};
herr_t guarded_attr(hid_t loc, const char* name, const H5A_info_t* info, void* data) {
  auto* g = static_cast<Guarded*>(data);
  try {
    return read_attr(loc, name, info, &g->reader);
  } catch (...) {
    g->error = std::current_exception();
    return -1;
  }
}
herr_t guarded_link(hid_t loc, const char* name, const H5L_info_t* info, void* data) {
  auto* g = static_cast<Guarded*>(data);
  try {
    return read_link(loc, name, info, &g->reader);
  } catch (...) {
    g->error = std::current_exception();
    return -1;
  }
}

}  // namespace

void write_state_file(const fs::path& path, const StateFile& s) {
  const std::string file = path.string();
  fs::path partial = path;
  partial += ".partial";
  const std::vector<unsigned char> image = detail::hdf5_image(file, [&](hid_t f) {
    H5Id st = detail::utf8_string_type();
    const char* fmt = s.format.c_str();
    put_attr(f, "format", st.get(), st.get(), static_cast<const void*>(&fmt), file);
    put_attr(f, "version", H5T_STD_I64LE, H5T_NATIVE_INT64, &s.version, file);
    for (const auto& [k, v] : s.f64) put_attr(f, k, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, file);
    for (const auto& [k, v] : s.i64) put_attr(f, k, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, file);
    for (const auto& [k, v] : s.text) {
      H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
      H5Id d(H5Dcreate2(f, k.c_str(), st.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      const char* p = v.c_str();
      if (!d.valid() || H5Dwrite(d.get(), st.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
        write_fail(file, "cannot write dataset '" + k + "'");
    }
    for (const auto& [k, a] : s.f64_arrays)
      put_array(f, k, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, a.data.data(), a.data.size(), a.cols, file);
    for (const auto& [k, a] : s.i64_arrays)
      put_array(f, k, H5T_STD_I64LE, H5T_NATIVE_INT64, a.data.data(), a.data.size(), a.cols, file);
    if (s.provenance) detail::write_provenance_group(f, detail::kProvenanceGroup, *s.provenance, file);
  });
  detail::write_file_durably(path, partial, image);
}

StateFile read_state_file(const fs::path& path, const std::string& format) {
  detail::silence_hdf5();
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, 0, "", "file does not exist");
  if (!std::ifstream(path, std::ios::binary)) throw InputError(file, 0, "", "cannot open file for reading");
  if (H5Fis_hdf5(file.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(file, 0, "", "is not an HDF5 file (or its header is truncated or corrupt)");
  }
  detail::check_global_heaps(file);
  H5Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid())
    throw InputError(file, 0, "", "cannot open HDF5 file (truncated or corrupt?): " + detail::hdf5_error_text());
  StateFile s;
  s.path = file;
  s.format.clear();
  Guarded g{Reader{&s, file}, nullptr};
  hsize_t idx = 0;
  if (H5Aiterate2(f.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, guarded_attr, &g) < 0) {
    if (g.error) std::rethrow_exception(g.error);
    throw InputError(file, 0, "/", "attributes cannot be read: " + detail::hdf5_error_text());
  }
  if (s.format != format) {
    throw InputError(file, 0, "/@format",
                     s.format.empty() ? "attribute is missing: not a " + format + " file" : "is not '" + format + "'",
                     s.format);
  }
  idx = 0;
  if (H5Literate(f.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, guarded_link, &g) < 0) {
    if (g.error) std::rethrow_exception(g.error);
    throw InputError(file, 0, "/", "datasets cannot be listed (truncated file?): " + detail::hdf5_error_text());
  }
  f.reset();
  s.provenance = read_provenance(path).run;
  return s;
}

namespace {
[[noreturn]] void missing(const StateFile& s, const std::string& field) {
  throw InputError(s.path, 0, field, "is missing");
}
}  // namespace

bool StateFile::has(const std::string& name) const {
  return f64.count(name) || i64.count(name) || text.count(name) || f64_arrays.count(name) || i64_arrays.count(name);
}
double StateFile::get_f64(const std::string& name) const {
  const auto it = f64.find(name);
  if (it == f64.end()) missing(*this, "/@" + name);
  return it->second;
}
std::int64_t StateFile::get_i64(const std::string& name) const {
  const auto it = i64.find(name);
  if (it == i64.end()) missing(*this, "/@" + name);
  return it->second;
}
const std::string& StateFile::get_text(const std::string& name) const {
  const auto it = text.find(name);
  if (it == text.end()) missing(*this, "/" + name);
  return it->second;
}

namespace {
template <class Map>
const auto& checked_array(const StateFile& s, const Map& m, const std::string& name, std::size_t cols,
                          std::size_t rows) {
  const auto it = m.find(name);
  if (it == m.end()) missing(s, "/" + name);
  const auto& a = it->second;
  if (a.cols != cols)
    throw InputError(s.path, 0, "/" + name,
                     "has " + std::to_string(a.cols) + " columns, expected " + std::to_string(cols));
  if (rows > 0 && a.data.size() != rows * cols)
    throw InputError(s.path, 0, "/" + name,
                     "has " + std::to_string(a.data.size() / cols) + " rows, expected " + std::to_string(rows));
  return a.data;
}
}  // namespace

const std::vector<double>& StateFile::get_f64_array(const std::string& name, std::size_t cols, std::size_t rows) const {
  return checked_array(*this, f64_arrays, name, cols, rows);
}
const std::vector<std::int64_t>& StateFile::get_i64_array(const std::string& name, std::size_t cols,
                                                          std::size_t rows) const {
  return checked_array(*this, i64_arrays, name, cols, rows);
}

}  // namespace fl::io
