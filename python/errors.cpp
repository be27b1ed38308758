// flowlayer Python module — C++ exceptions as Python exceptions with the same messages:
// fl::InputError -> flowlayer.InputError (a ValueError with the attributes file, line, field,
// value, message); std::invalid_argument -> ValueError and std::runtime_error -> RuntimeError
// are pybind11's own mapping.
#include "analysis/io/error.hpp"
#include "python/bindings.hpp"

namespace fl::python {

void bind_errors(py::module_& m) {
  static py::exception<InputError> type(m, "InputError", PyExc_ValueError);
  type.doc() =
      "Bad input: str(e) names the file, line, field and value (as the CLI prints it); e.file, e.line, "
      "e.field, e.value and e.message hold the parts.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = py::reinterpret_borrow<py::object>(type.ptr())(py::str(e.what()));
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("field") = e.field();
      err.attr("value") = e.value();
      err.attr("message") = e.message();
      PyErr_SetObject(type.ptr(), err.ptr());
    }
  });
}

}  // namespace fl::python
