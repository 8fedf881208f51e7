// The extension delmesh._delmesh; delmesh/__init__.py is its public face.

#include <exception>

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "convert.h"
#include "delmesh/core/errors.h"

namespace delmesh::python {

py::str text(const std::string& message) {
  return decode_utf8(message, "backslashreplace");
}

py::list texts(const std::vector<std::string>& messages) {
  return decode_utf8(messages, "backslashreplace");
}

}  // namespace delmesh::python

namespace {

// The Python types of the errors, set once when the module is made (the
// module keeps them alive).
PyObject* error_type = nullptr;
PyObject* io_error_type = nullptr;
PyObject* input_error_type = nullptr;

// The message through text(): pybind11's own translators decode it strictly
// and, on a path that is not UTF-8, raised the error with an empty message.
void translate_errors(std::exception_ptr p) {
  const auto raise = [](PyObject* type, const std::exception& e) {
    PyErr_SetObject(type, delmesh::python::text(e.what()).ptr());
  };
  try {
    if (p) std::rethrow_exception(p);
  } catch (const delmesh::InputError& e) {  // TopologyError included
    raise(input_error_type, e);
  } catch (const delmesh::IoError& e) {
    raise(io_error_type, e);
  } catch (const delmesh::Error& e) {
    raise(error_type, e);
  }
}

}  // namespace

PYBIND11_MODULE(_delmesh, m) {
  namespace py = pybind11;
  m.doc() = "Compiled part of delmesh; use the package delmesh.";
  // pybind11 tries the translators last registered first: the base class
  // goes first. TopologyError derives from InputError and maps to it.
  error_type = py::register_exception<delmesh::Error>(m, "Error", PyExc_RuntimeError).ptr();
  io_error_type = py::register_exception<delmesh::IoError>(m, "IoError", PyExc_OSError).ptr();
  input_error_type =
      py::register_exception<delmesh::InputError>(m, "InputError", PyExc_ValueError).ptr();
  py::register_exception_translator(&translate_errors);  // tried before the three above
  m.attr("version") = DELMESH_VERSION_STRING;
  delmesh::python::add_run(m);
  delmesh::python::add_operators(m);
  delmesh::python::add_io(m);
  delmesh::python::add_repair(m);
}
