// flowlayer Python module — numpy arrays without copies: C++ vectors moved into an array (the
// array owns them through a capsule), views of memory that a Python object owns (the array
// keeps that object alive), and the small conversions the bindings share.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fl::python {

namespace py = pybind11;

/// The vector moved into a 1-D array that owns it (no copy of the elements).
template <class T>
py::array_t<T> move_to_numpy(std::vector<T>&& v) {
  auto* owner = new std::vector<T>(std::move(v));
  py::capsule free(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owner->size())}, {static_cast<py::ssize_t>(sizeof(T))}, owner->data(),
                        free);
}

/// A view of `rows` x `cols` row-major doubles (cols 0: 1-D) owned by `owner`, kept alive by it.
py::array view_of(const double* data, py::ssize_t rows, py::ssize_t cols, const py::object& owner);

/// A 1-D numpy array of str.
py::array string_array(const std::vector<std::string>& values);

/// NaN for an unset value (the CLI's empty CSV field).
double or_nan(const std::optional<double>& v);

}  // namespace fl::python
