// The parts of the module, one function per file that adds its functions.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "delmesh/delaunay/make_delaunay.h"

namespace delmesh::python {

namespace py = pybind11;

void add_run(py::module_& m);        // make_delaunay, check, intrinsic_delaunay (run.cpp)
void add_operators(py::module_& m);  // Laplacian, mass, Voronoi areas, distance (operators.cpp)
void add_io(py::module_& m);         // read, write, generate (io.cpp)
void add_repair(py::module_& m);     // repair (repair.cpp)

/// A message or warning as a Python str. It may hold a path as given, which
/// on Linux need not be UTF-8 (a Latin-1 file name): the bytes that are not
/// UTF-8 become \xNN escapes instead of a UnicodeDecodeError (what pybind11's
/// own conversion raises, after the work is done).
py::str text(const std::string& message);
py::list texts(const std::vector<std::string>& messages);

/// Thrown from an on_pass callback when Python has a signal pending
/// (Ctrl-C); the KeyboardInterrupt is then set in the interpreter.
struct Interrupted {};

/// A MakeDelaunayOptions::on_pass that takes the GIL for a moment and stops
/// the run (throws Interrupted) if PyErr_CheckSignals raises.
std::function<void(const PassProgress&)> interrupt_check();

/// Runs `work` without the GIL; an Interrupted from it becomes the pending
/// Python exception (KeyboardInterrupt).
template <class Work>
auto without_gil(Work&& work) {
  try {
    py::gil_scoped_release release;
    return work();
  } catch (const Interrupted&) {
    throw py::error_already_set();
  }
}

}  // namespace delmesh::python
