// The extension delmesh._delmesh; delmesh/__init__.py is its public face.

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "delmesh/core/errors.h"

PYBIND11_MODULE(_delmesh, m) {
  namespace py = pybind11;
  m.doc() = "Compiled part of delmesh; use the package delmesh.";
  // pybind11 tries the translators last registered first: the base class
  // goes first. TopologyError derives from InputError and maps to it.
  py::register_exception<delmesh::Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<delmesh::IoError>(m, "IoError", PyExc_OSError);
  py::register_exception<delmesh::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("version") = DELMESH_VERSION_STRING;
  delmesh::python::add_run(m);
  delmesh::python::add_operators(m);
  delmesh::python::add_io(m);
  delmesh::python::add_repair(m);
}
