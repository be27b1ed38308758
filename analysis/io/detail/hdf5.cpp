#include "analysis/io/detail/hdf5.hpp"

#include "analysis/io/error.hpp"

#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <system_error>

namespace fl::io::detail {

void silence_hdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

namespace {
herr_t collect_error(unsigned n, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (e->desc != nullptr && e->desc[0] != '\0') {
    // Walking downward, the last entry is the most specific one; keep the first and the last.
    if (n == 0) {
      *out = e->desc;
    } else {
      const std::string first = out->substr(0, out->find(" | "));
      *out = first + " | " + e->desc;
    }
  }
  return 0;
}

std::string dims_text(const hsize_t* dims, int rank) {
  std::string s;
  for (int k = 0; k < rank; ++k) s += (k > 0 ? " x " : "") + std::to_string(dims[k]);
  return s;
}
}  // namespace

std::string hdf5_error_text() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &s);
  H5Eclear2(H5E_DEFAULT);
  return s.empty() ? std::string("HDF5 call failed") : "HDF5: " + s;
}

std::vector<unsigned char> hdf5_image(const std::string& name, const std::function<void(hid_t)>& fill,
                                      std::size_t growth) {
  silence_hdf5();
  H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fapl_core(fapl.get(), growth, 0) < 0)
    throw std::runtime_error(name + ": cannot set up an in-memory HDF5 file: " + hdf5_error_text());
  H5Id file(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file.valid()) throw std::runtime_error(name + ": cannot create an in-memory HDF5 file: " + hdf5_error_text());
  fill(file.get());
  if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0)
    throw std::runtime_error(name + ": cannot flush: " + hdf5_error_text());
  const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
  if (size <= 0) throw std::runtime_error(name + ": cannot take the file's image: " + hdf5_error_text());
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file.get(), bytes.data(), bytes.size()) != size)
    throw std::runtime_error(name + ": cannot take the file's image: " + hdf5_error_text());
  if (!file.reset()) throw std::runtime_error(name + ": cannot close: " + hdf5_error_text());
  return bytes;
}

void check_single_value(hid_t space, const std::string& file, const std::string& field) {
  if (H5Sget_simple_extent_npoints(space) != 1) throw InputError(file, 0, field, "must hold a single value");
}

hsize_t checked_elements(hid_t space, const std::string& file, const std::string& field) {
  hsize_t dims[H5S_MAX_RANK] = {};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank < 0) throw InputError(file, 0, field, "has an unreadable shape: " + hdf5_error_text());
  hsize_t n = 1;
  for (int k = 0; k < rank; ++k) {
    if (dims[k] != 0 && n > std::numeric_limits<hsize_t>::max() / dims[k]) {
      throw InputError(file, 0, field, "has more values than can be addressed", dims_text(dims, rank));
    }
    n *= dims[k];
  }
  return n;
}

void check_stored(hid_t dataset, const std::string& file, const std::string& field) {
  H5Id space(H5Dget_space(dataset), H5Sclose);
  H5Id type(H5Dget_type(dataset), H5Tclose);
  const hsize_t n = checked_elements(space.get(), file, field);
  if (n == 0) return;
  const std::size_t size = H5Tget_size(type.get());
  hsize_t dims[H5S_MAX_RANK] = {};
  const int rank = H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  const std::string shape = dims_text(dims, rank);
  if (size == 0 || n > std::numeric_limits<hsize_t>::max() / size) {
    throw InputError(file, 0, field, "has more bytes than can be addressed", shape);
  }
  const hsize_t bytes = n * size;
  const hsize_t stored = H5Dget_storage_size(dataset);
  std::error_code ec;
  const auto file_bytes = static_cast<hsize_t>(std::filesystem::file_size(file, ec));
  // Deflate expands at most 1032-fold; what is not stored would be read as fill values.
  constexpr hsize_t kDeflateMaxRatio = 1032;
  if (stored == 0 || (!ec && stored > file_bytes) || bytes / kDeflateMaxRatio > stored) {
    throw InputError(file, 0, field,
                     "claims " + std::to_string(bytes) + " bytes of values but the file stores " +
                         std::to_string(stored) + " bytes for it (corrupt or truncated file?)",
                     shape);
  }
}

H5Id utf8_string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return {t, H5Tclose};
}

}  // namespace fl::io::detail
