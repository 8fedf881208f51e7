// numpy arrays in and out of the library's flat arrays, and the
// attribute tables, for the bindings.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "delmesh/core/mesh_attributes.h"

namespace delmesh::python {

namespace py = pybind11;

/// An (n, 3) float64 view of a Python object: the array's own buffer when it
/// is a C-contiguous float64 array, else a converted copy kept in `owner`.
struct VertexArray {
  py::array owner;
  std::span<const double> xyz;
  [[nodiscard]] std::size_t rows() const { return xyz.size() / 3; }
};

/// An (m, 3) view of faces as uint32: a C-contiguous int32 or uint32 array
/// read in place (negative entries refused first), any other integer array
/// narrowed once into `narrowed`.
struct FaceArray {
  py::array owner;
  std::vector<std::uint32_t> narrowed;
  std::span<const std::uint32_t> triangles;
};

/// UTF-8 text as a Python str (a list of them), the bytes that are not
/// UTF-8 handled by the codec error handler `errors`.
py::str decode_utf8(const std::string& s, const char* errors);
py::list decode_utf8(const std::vector<std::string>& list, const char* errors);

/// A file's text (an attribute name, a comment) as a Python str: bytes that
/// are not UTF-8 become surrogate escapes, as os.fsdecode makes them, and
/// attributes_from_raw turns them back into the same bytes.
py::str file_text(const std::string& s);
py::list file_texts(const std::vector<std::string>& list);

/// \throws InputError naming `name` for a wrong shape or a dtype that does
///   not convert (strings, objects, complex; faces: anything not integer).
VertexArray vertices_in(const py::handle& v, const char* name = "V");
FaceArray faces_in(const py::handle& f, const char* name = "F");

/// A numpy array over `values`' own buffer (moved to the heap and freed with
/// the array): no copy out.
template <class T>
py::array adopt(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), heap->data(), owner);
}

/// Faces out as int32 (n, 3), adopting the buffer (indices are below 2^31:
/// HalfedgeMesh's halfedge ids are).
py::array faces_out(std::vector<std::uint32_t>&& triangles);

/// MeshAttributes to the raw dict delmesh/__init__.py turns into
/// delmesh.Attributes, and back (see _attributes_to_raw there).
py::dict attributes_to_raw(const MeshAttributes& a);
MeshAttributes attributes_from_raw(const py::dict& raw, std::size_t vertices, std::size_t faces);

}  // namespace delmesh::python
