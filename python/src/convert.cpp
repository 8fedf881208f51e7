#include "convert.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <pybind11/stl.h>

#include "delmesh/core/errors.h"

namespace delmesh::python {

// Attribute names, channels, comments and material names are a file's bytes,
// not always UTF-8 (a Latin-1 PLY comment, "comment cr\xe9\xe9 par"): they
// come to Python with those bytes as surrogate escapes, as os.fsdecode gives
// file names, and go back to a file byte for byte. pybind11's own conversion
// raised UnicodeDecodeError, so that such a file could not be read at all.
py::str decode_utf8(const std::string& s, const char* errors) {
  PyObject* t = PyUnicode_DecodeUTF8(s.data(), static_cast<py::ssize_t>(s.size()), errors);
  if (t == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(t);
}

py::list decode_utf8(const std::vector<std::string>& list, const char* errors) {
  py::list out;
  for (const std::string& s : list) out.append(decode_utf8(s, errors));
  return out;
}

py::str file_text(const std::string& s) {
  return decode_utf8(s, "surrogateescape");
}
py::list file_texts(const std::vector<std::string>& list) {
  return decode_utf8(list, "surrogateescape");
}

namespace {

std::string file_bytes(const py::handle& text) {
  if (!PyUnicode_Check(text.ptr())) return text.cast<std::string>();  // its usual error
  const py::bytes b = py::reinterpret_steal<py::bytes>(
      PyUnicode_AsEncodedString(text.ptr(), "utf-8", "surrogateescape"));
  if (!b) {
    // Only a surrogate that is not an escaped byte (U+DC80 to U+DCFF) fails:
    // the caller's bad input, not a UnicodeEncodeError.
    PyErr_Clear();
    throw InputError(fmt::format(
        "{} holds a lone surrogate, which no file can hold (of the surrogates, only the escaped "
        "bytes U+DC80 to U+DCFF, as os.fsdecode makes them, are written)",
        py::repr(text).cast<std::string>()));
  }
  return b;
}

std::vector<std::string> file_bytes_list(const py::handle& list) {
  std::vector<std::string> out;
  for (const py::handle item : py::iter(list)) out.push_back(file_bytes(item));
  return out;
}

std::string shape_str(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += fmt::format("{}{}", i ? ", " : "", a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// What numpy cannot make an array of (ragged rows, say) gives a null handle
// from ensure, not an exception.
py::array as_array(const py::handle& obj, const char* name) {
  try {
    if (py::array a = py::array::ensure(obj)) return a;
  } catch (...) {
  }
  throw InputError(fmt::format("{} is not an array", name));
}

void check_shape(const py::array& a, const char* name, const char* rows) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(fmt::format("{} has shape {}; expected ({}, 3)", name, shape_str(a), rows));
}

std::string dtype_str(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

}  // namespace

VertexArray vertices_in(const py::handle& v, const char* name) {
  py::array a = as_array(v, name);
  check_shape(a, name, "n");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError(fmt::format("{} has dtype {}; expected float64 (or a real type that converts)",
                                 name, dtype_str(a)));
  using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
  py::array d = Doubles::check_(a) ? a : py::array(Doubles::ensure(a));
  if (!d) throw InputError(fmt::format("{} does not convert to float64", name));
  const auto* data = static_cast<const double*>(d.data());
  return {d, {data, static_cast<std::size_t>(d.size())}};
}

FaceArray faces_in(const py::handle& f, const char* name) {
  py::array a = as_array(f, name);
  check_shape(a, name, "m");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(fmt::format("{} has dtype {}; expected an integer type (int32 or int64)", name,
                                 dtype_str(a)));
  FaceArray out;
  const auto n = static_cast<std::size_t>(a.size());
  const bool contiguous = (a.flags() & py::array::c_style) != 0;
  // Byte-swapped data (a big-endian file read by plyfile or meshio) goes
  // through the conversion below: read in place it gives other indices.
  const char order = a.dtype().byteorder();
  const bool native = order == '=' || order == '|' ||
                      order == (std::endian::native == std::endian::little ? '<' : '>');
  if (contiguous && native && a.itemsize() == 4) {
    // int32 or uint32 in place; a negative int32 reads as a huge uint32, so
    // refuse it here with its own value.
    const auto* data = static_cast<const std::uint32_t*>(a.data());
    if (kind == 'i') {
      const auto* s = static_cast<const std::int32_t*>(a.data());
      const auto* bad = std::find_if(s, s + n, [](std::int32_t x) { return x < 0; });
      if (bad != s + n)
        throw InputError(fmt::format("{}: face {} has the negative vertex index {}", name,
                                     (bad - s) / 3, *bad));
    }
    out.owner = a;
    out.triangles = {data, n};
    return out;
  }
  using Int64 = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
  const py::array w = Int64::ensure(a);
  if (!w) throw InputError(fmt::format("{} does not convert to int64", name));
  const auto* s = static_cast<const std::int64_t*>(w.data());
  out.narrowed.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] < 0 || s[i] > static_cast<std::int64_t>(UINT32_MAX))
      throw InputError(fmt::format("{}: face {} has the vertex index {}, out of range", name, i / 3,
                                   s[i]));
    out.narrowed[i] = static_cast<std::uint32_t>(s[i]);
  }
  out.triangles = out.narrowed;
  return out;
}

py::array faces_out(std::vector<std::uint32_t>&& triangles) {
  const auto m = static_cast<py::ssize_t>(triangles.size() / 3);
  auto* heap = new std::vector<std::uint32_t>(std::move(triangles));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<std::uint32_t>*>(p); });
  return py::array_t<std::int32_t>({m, py::ssize_t{3}},
                                   reinterpret_cast<const std::int32_t*>(heap->data()), owner);
}

// --- attributes ------------------------------------------------------------

namespace {

const char* kind_name(AttributeKind k) {
  switch (k) {
    case AttributeKind::normal: return "normal";
    case AttributeKind::color: return "color";
    case AttributeKind::texcoord: return "texcoord";
    case AttributeKind::generic: break;
  }
  return "generic";
}

// `what` names the attribute in the message ("attribute q", "corner attribute uv").
AttributeKind kind_from(const std::string& s, const std::string& what) {
  if (s == "normal") return AttributeKind::normal;
  if (s == "color") return AttributeKind::color;
  if (s == "texcoord") return AttributeKind::texcoord;
  if (s == "generic") return AttributeKind::generic;
  throw InputError(fmt::format("{}: kind '{}'; expected generic, normal, color or texcoord", what, s));
}

constexpr std::pair<ScalarType, const char*> kTypes[] = {
    {ScalarType::int8, "int8"},       {ScalarType::uint8, "uint8"},
    {ScalarType::int16, "int16"},     {ScalarType::uint16, "uint16"},
    {ScalarType::int32, "int32"},     {ScalarType::uint32, "uint32"},
    {ScalarType::float32, "float32"}, {ScalarType::float64, "float64"}};

const char* type_name(ScalarType t) {
  for (const auto& [type, name] : kTypes)
    if (type == t) return name;
  return "float64";
}

ScalarType type_from(const std::string& s, const std::string& what) {
  for (const auto& [type, name] : kTypes)
    if (s == name) return type;
  std::vector<std::string> names;
  for (const auto& [type, name] : kTypes) names.emplace_back(name);
  throw InputError(fmt::format("{}: type '{}'; expected {} or {} (the scalar types delmesh writes)",
                               what, s, fmt::join(names.begin(), names.end() - 1, ", "),
                               names.back()));
}

py::dict meta(const std::string& kind, const std::vector<std::string>& channels, ScalarType type) {
  py::dict d;
  d["kind"] = kind;
  d["channels"] = file_texts(channels);
  d["type"] = type_name(type);
  return d;
}

// A (rows, width) float64 copy of a Python array, checked.
std::vector<double> table(const py::handle& obj, std::size_t rows, std::size_t width,
                          const std::string& what) {
  using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Doubles a = Doubles::ensure(obj);
  if (!a) throw InputError(fmt::format("{}: not a float array", what));
  const bool ok = (a.ndim() == 2 && static_cast<std::size_t>(a.shape(0)) == rows &&
                   static_cast<std::size_t>(a.shape(1)) == width) ||
                  (a.ndim() == 1 && width == 1 && static_cast<std::size_t>(a.shape(0)) == rows);
  if (!ok)
    throw InputError(fmt::format("{}: shape {}; expected ({}, {})", what,
                                 shape_str(a), rows, width));
  // The readers refuse non-finite attribute values, so a NaN let in here would
  // be carried into a file that cannot be read back.
  const double* const d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(d[i]))
      throw InputError(fmt::format("{}: row {} (counting from 0) has the non-finite value {}",
                                   what, static_cast<std::size_t>(i) / std::max<std::size_t>(width, 1), d[i]));
  return {a.data(), a.data() + a.size()};
}

}  // namespace

py::dict attributes_to_raw(const MeshAttributes& a) {
  py::dict vertex, info, corner;
  for (const VertexAttribute& v : a.vertex) {
    const std::size_t w = v.width();
    const auto rows = static_cast<py::ssize_t>(w ? v.values.size() / w : 0);
    vertex[file_text(v.name)] =
        py::array_t<double>({rows, static_cast<py::ssize_t>(w)}, v.values.data());
    info[file_text(v.name)] = meta(kind_name(v.kind), v.channels, v.type);
  }
  for (const CornerAttribute& c : a.corner) {
    py::dict d = meta(kind_name(c.kind), c.channels, c.type);
    d["values"] = py::array_t<double>(
        {static_cast<py::ssize_t>(c.entries()), static_cast<py::ssize_t>(c.width())},
        c.values.data());
    d["corners"] = py::array_t<std::uint32_t>(
        {static_cast<py::ssize_t>(c.corners.size()), py::ssize_t{3}},
        reinterpret_cast<const std::uint32_t*>(c.corners.data()));
    corner[file_text(c.name)] = d;
  }
  py::dict raw;
  raw["vertex"] = vertex;
  raw["info"] = info;
  raw["corner"] = corner;
  raw["materials"] = file_texts(a.materials);
  raw["face_material"] = py::array_t<std::uint32_t>(
      static_cast<py::ssize_t>(a.face_material.size()), a.face_material.data());
  raw["material_libraries"] = file_texts(a.material_libraries);
  raw["comments"] = file_texts(a.comments);
  return raw;
}

MeshAttributes attributes_from_raw(const py::dict& raw, std::size_t vertices, std::size_t faces) {
  MeshAttributes a;
  const py::dict info = raw.contains("info") ? py::dict(raw["info"]) : py::dict();
  if (raw.contains("vertex")) {
    for (const auto& [key, value] : py::dict(raw["vertex"])) {
      const std::string name = file_bytes(key);
      if (!info.contains(key)) throw InputError(fmt::format("attribute {}: no kind", name));
      const py::dict m = info[key];
      VertexAttribute v;
      v.name = name;
      v.kind = kind_from(m["kind"].cast<std::string>(), "attribute " + name);
      v.channels = file_bytes_list(m["channels"]);
      v.type = type_from(m["type"].cast<std::string>(), "attribute " + name);
      v.values = table(value, vertices, v.width(), "attribute " + name);
      a.vertex.push_back(std::move(v));
    }
  }
  if (raw.contains("corner")) {
    for (const auto& [key, value] : py::dict(raw["corner"])) {
      const std::string name = file_bytes(key);
      const py::dict d = py::reinterpret_borrow<py::dict>(value);
      CornerAttribute c;
      c.name = name;
      c.kind = kind_from(d["kind"].cast<std::string>(), "corner attribute " + name);
      c.channels = file_bytes_list(d["channels"]);
      c.type = type_from(d["type"].cast<std::string>(), "corner attribute " + name);
      const py::array values = py::array::ensure(d["values"]);
      if (!values || values.ndim() != 2)
        throw InputError(fmt::format("corner attribute {}: values must be 2-D", name));
      c.values = table(values, static_cast<std::size_t>(values.shape(0)), c.width(),
                       "corner attribute " + name);
      const FaceArray corners = faces_in(d["corners"], ("corner attribute " + name).c_str());
      if (corners.triangles.size() != 3 * faces)
        throw InputError(fmt::format("corner attribute {}: {} faces for {}", name,
                                     corners.triangles.size() / 3, faces));
      c.corners.resize(faces);
      std::memcpy(c.corners.data(), corners.triangles.data(), corners.triangles.size_bytes());
      const std::size_t entries = c.entries();
      for (const std::uint32_t j : corners.triangles)
        if (j >= entries)
          throw InputError(fmt::format("corner attribute {}: entry {} out of range ({} entries)",
                                       name, j, entries));
      a.corner.push_back(std::move(c));
    }
  }
  if (raw.contains("materials")) a.materials = file_bytes_list(raw["materials"]);
  if (raw.contains("face_material")) {
    const py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast> fm =
        py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>::ensure(
            raw["face_material"]);
    if (fm.size() > 0 && static_cast<std::size_t>(fm.size()) != faces)
      throw InputError(fmt::format("face_material: {} entries for {} faces", fm.size(), faces));
    a.face_material.assign(fm.data(), fm.data() + fm.size());
  }
  if (raw.contains("material_libraries"))
    a.material_libraries = file_bytes_list(raw["material_libraries"]);
  if (raw.contains("comments")) a.comments = file_bytes_list(raw["comments"]);
  return a;
}

}  // namespace delmesh::python
