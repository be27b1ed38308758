// flowlayer Python module — numpy helpers (python/numpy_util.hpp).
#include "python/numpy_util.hpp"

#include <limits>

namespace fl::python {

py::array view_of(const double* data, py::ssize_t rows, py::ssize_t cols, const py::object& owner) {
  constexpr auto d = static_cast<py::ssize_t>(sizeof(double));
  if (cols == 0) return py::array_t<double>({rows}, {d}, data, owner);
  return py::array_t<double>({rows, cols}, {cols * d, d}, data, owner);
}

py::array string_array(const std::vector<std::string>& values) {
  py::list l;
  for (const auto& s : values) l.append(s);
  return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "str");
}

double or_nan(const std::optional<double>& v) { return v.value_or(std::numeric_limits<double>::quiet_NaN()); }

}  // namespace fl::python
