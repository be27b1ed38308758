// flowlayer — internal RAII and error helpers over the HDF5 1.10 C API. Not a public API.
#pragma once

#include <hdf5.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace fl::io::detail {

/// Turn off HDF5's automatic error-stack printing (once per process); failures are reported
/// through exceptions that carry hdf5_error_text().
void silence_hdf5();
/// The most specific message on the current HDF5 error stack (then clears the stack).
std::string hdf5_error_text();
/// Checks before reading: fl::InputError(file, 0, field, ...) if the dataspace `space` holds
/// other than one value; the number of values of `space` (refused when it overflows); and for
/// a dataset, that the file really stores its values (not more than deflate can expand, never
/// nothing, never more than the file holds), so that an absurd shape is refused before memory
/// is allocated for it.
void check_single_value(hid_t space, const std::string& file, const std::string& field);
hsize_t checked_elements(hid_t space, const std::string& file, const std::string& field);
void check_stored(hid_t dataset, const std::string& file, const std::string& field);

/// The bytes of a new HDF5 file built in memory (the core driver, nothing written to disk):
/// `fill` writes its content into the open file. `name` names it in messages. Written to disk
/// with write_file_durably(), a file so made is never seen half written. std::runtime_error.
/// `growth`: the bytes the in-memory file grows by at a time.
std::vector<unsigned char> hdf5_image(const std::string& name, const std::function<void(hid_t)>& fill,
                                      std::size_t growth = std::size_t{1} << 20);

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id() = default;
  H5Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~H5Id() { reset(); }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  H5Id(H5Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  H5Id& operator=(H5Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  /// Close now; returns false if HDF5 reported a failure.
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && closer_ != nullptr) ok = closer_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// The file and memory type of every string flowlayer writes: variable length, UTF-8.
H5Id utf8_string_type();

}  // namespace fl::io::detail
