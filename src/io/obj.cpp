// Wavefront OBJ: `v` and `f` lines; everything else that OBJ defines is
// skipped, and a warning says which data was in the file (texture coordinates,
// normals, colours, materials, groups, lines and points).

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "io/io_detail.h"
#include "delmesh/core/growth.h"

namespace delmesh::io_detail {

namespace {

// Keywords of the OBJ spec (and common extensions) for free-form geometry and
// rendering attributes: skipped, and counted together in the warning.
bool is_ignored_keyword(std::string_view key) {
  static constexpr std::array<std::string_view, 26> ignored = {
      "mg",   "cstype", "deg",      "bmat",     "step",   "curv",       "curv2",
      "surf", "parm",   "trim",     "hole",     "scrv",   "sp",         "end",
      "con",  "bevel",  "c_interp", "d_interp", "lod",    "shadow_obj", "trace_obj",
      "ctech", "stech", "maplib",   "usemap",   "call"};
  for (const std::string_view k : ignored) {
    if (k == key) return true;
  }
  return false;
}

bool starts_number(const char* p, const char* end) {
  return p != end && ((*p >= '0' && *p <= '9') || *p == '-' || *p == '+');
}

// Parses an optional integer (a texture or normal index) at p; returns the
// position after it. Fails on a malformed one.
const char* skip_optional_index(const TextScanner& in, const char* p) {
  if (!starts_number(p, in.end())) return p;
  if (*p == '+') ++p;
  std::int64_t ignored = 0;
  const auto r = std::from_chars(p, in.end(), ignored);
  if (r.ec != std::errc()) in.fail_bad_number("a texture or normal index");
  return r.ptr;
}

// What an OBJ file carried that only positions and triangles survive: lines
// (or corners) per kind, for one warning.
struct DroppedObjData {
  std::size_t texcoords = 0, normals = 0, parameters = 0, vertex_extras = 0;
  std::size_t corner_texcoords = 0, corner_normals = 0;
  std::size_t materials = 0, groups = 0, smoothing = 0, lines_points = 0, other = 0;

  std::string warning(const std::string& name) const {
    std::string list;
    const auto add = [&](std::size_t n, std::string_view what) {
      if (n == 0) return;
      list += fmt::format("{}{}: {}", list.empty() ? "" : ", ", what, n);
    };
    add(texcoords, "texture coordinates (vt lines)");
    add(normals, "normals (vn lines)");
    add(parameters, "parameter-space vertices (vp lines)");
    add(vertex_extras, "v lines with a weight or colour after x y z");
    add(corner_texcoords, "face corners with a texture index");
    add(corner_normals, "face corners with a normal index");
    add(materials, "materials (mtllib, usemtl lines)");
    add(groups, "groups and objects (g, o lines)");
    add(smoothing, "smoothing groups (s lines)");
    add(lines_points, "polylines and points (l, p lines)");
    add(other, "free-form geometry and rendering attributes (other lines)");
    if (list.empty()) return {};
    return fmt::format(
        "{}: only positions and triangles are read; dropped: {} (an output has none of them)",
        name, list);
  }
};

class ObjReader {
public:
  ObjReader(std::string_view data, const std::string& name) : in_(data, name) {}

  ReadResult read() {
    // A first guess from the file size keeps reallocation rare.
    const std::size_t guess = static_cast<std::size_t>(in_.end() - in_.pos()) / 64;
    detail::reserve_huge(positions(), guess);
    detail::reserve_huge(triangles(), 2 * guess);
    while (!in_.at_end()) {
      in_.skip_blanks();
      if (!in_.at_eol()) {
        const std::string_view key = in_.token();
        if (key == "v") {
          read_vertex();
        } else if (key == "f") {
          read_face();
        } else if (count_dropped(key)) {
        } else if (is_ignored_keyword(key)) {
          ++dropped_.other;
        } else {
          if (unknown_lines_ == 0) {
            first_unknown_ = quote(key);
            first_unknown_line_ = in_.line();
          }
          ++unknown_lines_;
        }
      }
      in_.next_line();
    }
    if (max_index_ > static_cast<std::int64_t>(positions().size())) {
      throw_line_error(in_.name(), max_index_line_,
                       fmt::format("vertex index {} is out of range (OBJ counts from 1): the "
                                   "file has {} vertices",
                                   max_index_, positions().size()));
    }
    if (std::string w = dropped_.warning(in_.name()); !w.empty()) {
      result_.warnings.push_back(std::move(w));
    }
    if (unknown_lines_ > 0) {
      result_.warnings.push_back(fmt::format(
          "{}: skipped {} line(s) with unknown keywords (the first, line {}, starts with {})",
          in_.name(), unknown_lines_, first_unknown_line_, first_unknown_));
    }
    return std::move(result_);
  }

private:
  std::vector<Vec3>& positions() { return result_.mesh.positions; }
  std::vector<Triangle>& triangles() { return result_.mesh.triangles; }

  void read_vertex() {
    static constexpr std::array<std::string_view, 3> names = {
        "an x coordinate", "a y coordinate", "a z coordinate"};
    Vec3 p;
    for (int i = 0; i < 3; ++i) {
      in_.skip_blanks();
      const char* start = in_.pos();
      p[i] = in_.read_double(names[static_cast<std::size_t>(i)]);
      if (!std::isfinite(p[i])) {
        in_.fail(fmt::format("non-finite coordinate {} in vertex {} (counting from 1, as OBJ)",
                             quote({start, static_cast<std::size_t>(in_.pos() - start)}),
                             positions().size() + 1));
      }
    }
    // A weight or a colour may follow; they must still be numbers.
    bool extra = false;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      (void)in_.read_double("a number (vertex weight or colour)");
      extra = true;
    }
    dropped_.vertex_extras += extra;
    positions().push_back(p);
  }

  void read_face() {
    Triangle t{};
    std::size_t corners = 0;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      const std::uint32_t v = read_face_corner();
      if (corners < 3) t[corners] = v;
      ++corners;
    }
    if (corners > 3) {
      in_.fail(fmt::format("not a triangle mesh: face at line {} has {} vertices", in_.line(),
                           corners));
    }
    if (corners < 3) {
      in_.fail(fmt::format("face at line {} has {} vertices; a face needs 3", in_.line(), corners));
    }
    triangles().push_back(t);
  }

  // One `v`, `v/t`, `v//n` or `v/t/n` entry; returns the 0-based vertex.
  std::uint32_t read_face_corner() {
    const char* p = in_.pos();
    const char* const end = in_.end();
    if (!starts_number(p, end)) in_.fail_bad_number("a vertex index");
    if (*p == '+') ++p;
    std::int64_t index = 0;
    const auto r = std::from_chars(p, end, index);
    if (r.ec != std::errc()) in_.fail_bad_number("a vertex index");
    p = r.ptr;
    if (p != end && *p == '/') {
      const char* const t = p + 1;
      p = skip_optional_index(in_, t);
      dropped_.corner_texcoords += p != t;
      if (p != end && *p == '/') {
        const char* const n = p + 1;
        p = skip_optional_index(in_, n);
        dropped_.corner_normals += p != n;
      }
    }
    if (p != end && !is_space(*p) && *p != '#') in_.fail_bad_number("a face entry (v, v/t, v//n or v/t/n)");
    in_.set_pos(p);

    const auto count = static_cast<std::int64_t>(positions().size());
    if (index > 0) {
      if (index > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
        in_.fail(fmt::format("vertex index {} is out of range (OBJ counts from 1)", index));
      }
      if (index > max_index_) {
        max_index_ = index;
        max_index_line_ = in_.line();
      }
      return static_cast<std::uint32_t>(index - 1);
    }
    if (index == 0) in_.fail("vertex index 0 is invalid: OBJ indices start at 1");
    if (index < -count) {
      in_.fail(fmt::format("relative vertex index {} is out of range: only {} vertices so far",
                           index, count));
    }
    return static_cast<std::uint32_t>(count + index);
  }

  // Keywords whose data the reader does not keep: counted for the warning.
  bool count_dropped(std::string_view key) {
    std::size_t* counter = key == "vt"                         ? &dropped_.texcoords
                           : key == "vn"                       ? &dropped_.normals
                           : key == "vp"                       ? &dropped_.parameters
                           : key == "mtllib" || key == "usemtl" ? &dropped_.materials
                           : key == "g" || key == "o"          ? &dropped_.groups
                           : key == "s"                        ? &dropped_.smoothing
                           : key == "l" || key == "p"          ? &dropped_.lines_points
                                                               : nullptr;
    if (counter == nullptr) return false;
    ++*counter;
    return true;
  }

  TextScanner in_;
  ReadResult result_;
  DroppedObjData dropped_;
  std::int64_t max_index_ = 0;  // checked at the end: OBJ allows forward references
  std::size_t max_index_line_ = 0;
  std::size_t unknown_lines_ = 0;
  std::size_t first_unknown_line_ = 0;
  std::string first_unknown_;
};

}  // namespace

ReadResult read_obj(std::string_view data, const std::string& name) {
  return ObjReader(data, name).read();
}

std::vector<std::string> write_obj(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles) {
  for (const Vec3& p : positions) {
    out.write("v ");
    out.line3(p.x(), p.y(), p.z());
  }
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle t = triangles[f];
    out.write("f ");
    out.line3(t[0] + std::uint64_t{1}, t[1] + std::uint64_t{1}, t[2] + std::uint64_t{1});
  }
  return {};
}

}  // namespace delmesh::io_detail
