// Wavefront OBJ: `v` and `f` lines, with texture coordinates and normals
// (`vt`, `vn` and the face entries' indices), vertex colours (`v x y z r g b`),
// `mtllib` and `usemtl`, any of them continued over lines ending with '\'.
// Everything else that OBJ defines is skipped, and a warning says which data
// was in the file (groups, smoothing, lines and points, free-form geometry).

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>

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

// Parses an optional integer (a texture or normal index) at p into `index`
// (left 0, which OBJ never uses, when there is none); returns the position
// after it. Fails on a malformed one.
const char* parse_optional_index(const TextScanner& in, const char* p, std::int64_t& index) {
  if (!starts_number(p, in.end())) return p;
  if (*p == '+') ++p;
  const auto r = std::from_chars(p, in.end(), index);
  if (r.ec != std::errc()) in.fail_bad_number("a texture or normal index");
  if (index == 0) in.fail("texture or normal index 0 is invalid: OBJ indices start at 1");
  return r.ptr;
}

// A vt or vn table and the per-face indices into it, as the reader collects
// them: a face's corners either all name an entry or none does.
struct CornerTable {
  std::vector<double> values;  // `stride` per line
  std::size_t lines = 0;
  std::size_t width = 0;       // the most values on a line
  std::vector<std::array<std::uint32_t, 3>> corners;  // of the triangles that have them
  std::size_t faces_with = 0;  // faces as in the file (a polygon is one)
  std::size_t faces_without = 0;
  std::size_t first_without_line = 0;
  std::int64_t max_index = 0;  // checked at the end, as vertex indices
  std::size_t max_index_line = 0;
  std::string nonfinite;  // the first non-finite value, in words: drops the table

  // Resolves a 1-based or negative relative index; fails for one out of range
  // (positive ones: at the end, as OBJ allows them before their line).
  std::uint32_t resolve(const TextScanner& in, std::int64_t index, std::string_view what) {
    const auto count = static_cast<std::int64_t>(lines);
    if (index > 0) {
      if (index > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()))
        in.fail(fmt::format("{} index {} is out of range (OBJ counts from 1)", what, index));
      if (index > max_index) {
        max_index = index;
        max_index_line = in.line();
      }
      return static_cast<std::uint32_t>(index - 1);
    }
    if (index < -count)
      in.fail(fmt::format("relative {} index {} is out of range: only {} so far", what, index,
                          count));
    return static_cast<std::uint32_t>(count + index);
  }
};

// What an OBJ file carried that the reader does not keep: lines per kind,
// for one warning.
struct DroppedObjData {
  std::size_t texcoords = 0, normals = 0, parameters = 0, vertex_extras = 0;
  std::size_t groups = 0, smoothing = 0, lines_points = 0, other = 0;

  std::string warning(const std::string& name) const {
    std::string list;
    const auto add = [&](std::size_t n, std::string_view what) {
      if (n == 0) return;
      list += fmt::format("{}{}: {}", list.empty() ? "" : ", ", what, n);
    };
    add(texcoords, "texture coordinates (vt lines)");
    add(normals, "normals (vn lines)");
    add(parameters, "parameter-space vertices (vp lines)");
    add(vertex_extras, "v lines with values after x y z (not 1, 3 or 4 on every v line)");
    add(groups, "groups and objects (g, o lines)");
    add(smoothing, "smoothing groups (s lines)");
    add(lines_points, "polylines and points (l, p lines)");
    add(other, "free-form geometry and rendering attributes (other lines)");
    if (list.empty()) return {};
    return fmt::format("{}: not read, dropped: {} (an output has none of them)", name, list);
  }
};

class ObjReader {
public:
  ObjReader(std::string_view data, const std::string& name, const ReadOptions& options)
      : in_(data, name), polygons_(options.polygons) {}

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
        } else if (key == "vt") {
          read_table_line(texcoords_, 1, 3, "a texture coordinate");
        } else if (key == "vn") {
          read_table_line(normals_, 3, 3, "a normal coordinate");
        } else if (key == "mtllib") {
          read_mtllib();
        } else if (key == "usemtl") {
          read_usemtl();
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
    finish_corner(texcoords_, "texcoord", AttributeKind::texcoord, {"u", "v", "w"}, "texture");
    finish_corner(normals_, "normal", AttributeKind::normal, {"nx", "ny", "nz"}, "normal");
    finish_vertex_extras();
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
  MeshAttributes& attributes() { return result_.attributes; }

  void read_vertex() {
    static constexpr std::array<std::string_view, 3> names = {
        "an x coordinate", "a y coordinate", "a z coordinate"};
    Vec3 p;
    for (int i = 0; i < 3; ++i) {
      in_.skip_blanks();
      const char* start = in_.pos();
      p[i] = in_.read_double(names[static_cast<std::size_t>(i)]);
      if (!std::isfinite(p[i])) {
        const std::string_view text(start, static_cast<std::size_t>(in_.pos() - start));
        in_.fail(fmt::format("{} coordinate {} in vertex {} (counting from 1, as OBJ)",
                             nonfinite_words(text), quote(text), positions().size() + 1));
      }
    }
    // A weight (1 value) or a colour (3 or 4) may follow; they must still be
    // numbers, and are kept when every v line has the same count.
    std::size_t extras = 0;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      const char* start = in_.pos();
      const double x = in_.read_double("a number (vertex weight or colour)");
      // A non-finite value spoils the colours (or weights), not the mesh:
      // they are dropped with a warning (finish_vertex_extras).
      if (!std::isfinite(x) && extras_nonfinite_.empty())
        extras_nonfinite_ = fmt::format(
            "the value {} after the coordinates of vertex {} (counting from 1, as OBJ) is not "
            "finite",
            quote({start, static_cast<std::size_t>(in_.pos() - start)}), positions().size() + 1);
      if (extras < 4) extra_values_.push_back(x);
      ++extras;
    }
    if (extras > 0) {
      ++dropped_.vertex_extras;
      if (dropped_.vertex_extras == 1) extras_width_ = extras;
      if (extras != extras_width_ || extras > 4) extras_consistent_ = false;
    }
    positions().push_back(p);
  }

  void read_face() {
    // A triangle stays in these arrays (the common case, and the only one
    // without ReadOptions::polygons); a polygon's corners go to the vectors.
    Triangle t{};
    std::array<std::int64_t, 3> tex{}, nor{};
    std::size_t corners = 0;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      std::int64_t ti = 0, ni = 0;
      const std::uint32_t v = read_face_corner(ti, ni);
      if (corners < 3) {
        t[corners] = v;
        tex[corners] = ti;
        nor[corners] = ni;
      } else if (polygons_) {
        if (corners == 3) {
          face_vertices_.assign(t.begin(), t.end());
          face_tex_.assign(tex.begin(), tex.end());
          face_nor_.assign(nor.begin(), nor.end());
        }
        face_vertices_.push_back(v);
        face_tex_.push_back(ti);
        face_nor_.push_back(ni);
      }
      ++corners;
    }
    if (corners > 3 && !polygons_) {
      in_.fail(fmt::format("not a triangle mesh: face at line {} has {} vertices", in_.line(),
                           corners));
    }
    if (corners < 3) {
      in_.fail(fmt::format("face at line {} has {} vertices; a face needs 3", in_.line(), corners));
    }
    const bool polygon = corners > 3;
    if (polygon) {
      const std::string problem = fan_limit_problem(triangles().size(), corners);
      if (!problem.empty()) in_.fail(problem);
    }
    face_corners(texcoords_, polygon ? std::span<const std::int64_t>(face_tex_) : tex, "texture");
    face_corners(normals_, polygon ? std::span<const std::int64_t>(face_nor_) : nor, "normal");
    if (!attributes().face_material.empty() || material_ != kNoMaterial)
      attributes().face_material.insert(attributes().face_material.end(), corners - 2, material_);
    if (polygon) {
      push_face(face_vertices_, triangles(), result_.polygons);
    } else {
      triangles().push_back(t);
    }
  }

  // One `v`, `v/t`, `v//n` or `v/t/n` entry; returns the 0-based vertex, and
  // the texture and normal indices as written (0 if absent).
  std::uint32_t read_face_corner(std::int64_t& tex, std::int64_t& nor) {
    const char* p = in_.pos();
    const char* const end = in_.end();
    if (!starts_number(p, end)) in_.fail_bad_number("a vertex index");
    if (*p == '+') ++p;
    std::int64_t index = 0;
    const auto r = std::from_chars(p, end, index);
    if (r.ec != std::errc()) in_.fail_bad_number("a vertex index");
    p = r.ptr;
    if (p != end && *p == '/') {
      p = parse_optional_index(in_, p + 1, tex);
      if (p != end && *p == '/') p = parse_optional_index(in_, p + 1, nor);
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

  // A face's texture or normal indices: for every corner or none; a
  // polygon's go to its fan triangles as its vertices do.
  void face_corners(CornerTable& table, std::span<const std::int64_t> index,
                    std::string_view what) {
    const auto given = static_cast<std::size_t>(
        std::count_if(index.begin(), index.end(), [](std::int64_t i) { return i != 0; }));
    if (given == 0) {
      if (table.faces_without++ == 0) table.first_without_line = in_.line();
      return;
    }
    if (given != index.size())
      in_.fail(fmt::format("face at line {} gives a {} index for some corners only", in_.line(),
                           what));
    ++table.faces_with;
    if (index.size() == 3) {
      std::array<std::uint32_t, 3> c{};
      for (std::size_t k = 0; k < 3; ++k) c[k] = table.resolve(in_, index[k], what);
      table.corners.push_back(c);
      return;
    }
    face_entries_.clear();
    for (const std::int64_t i : index) face_entries_.push_back(table.resolve(in_, i, what));
    push_fan(face_entries_, table.corners);
  }

  void read_table_line(CornerTable& table, std::size_t lo, std::size_t hi, std::string_view what) {
    std::size_t n = 0;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      if (n == hi) in_.fail(fmt::format("more than {} values where {} was expected", hi, what));
      const char* start = in_.pos();
      const double x = in_.read_double(what);
      if (!std::isfinite(x) && table.nonfinite.empty()) {
        const std::string_view text(start, static_cast<std::size_t>(in_.pos() - start));
        table.nonfinite =
            written_in_digits(text)
                ? fmt::format("line {} has the value {}, beyond the range of the doubles",
                              in_.line(), quote(text))
                : fmt::format("line {} has the non-finite value {}", in_.line(), quote(text));
      }
      table.values.push_back(x);
      ++n;
    }
    if (n < lo) (void)in_.read_double(what);  // fails: the line ends early
    table.width = std::max(table.width, n);
    for (; n < 3; ++n) table.values.push_back(0.0);  // OBJ's default for v and w
    ++table.lines;
  }

  void read_mtllib() {
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      const std::string_view name = in_.token();
      check_name_end(name, "material library name");
      attributes().material_libraries.emplace_back(name);
    }
  }

  // A name ending with a backslash (one before a comment or another name: at
  // the line's end the line would have gone on) could not be written back.
  void check_name_end(std::string_view name, std::string_view what) const {
    if (name.ends_with('\\'))
      in_.fail(fmt::format("{} {} ends with a backslash, which OBJ reads as the line going on",
                           what, quote(name)));
  }

  void read_usemtl() {
    in_.skip_blanks();
    const char* start = in_.pos();
    while (!in_.at_eol()) {
      (void)in_.token();
      in_.skip_blanks();
    }
    std::string_view name(start, static_cast<std::size_t>(in_.pos() - start));
    while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    // Lone '\r's stay in a file with NUL bytes; a name holding one could not
    // be written back on a line of its own.
    if (name.find('\r') != std::string_view::npos)
      in_.fail(fmt::format("material name {} holds a carriage return", quote(name)));
    check_name_end(name, "material name");
    if (name.empty()) {
      material_ = kNoMaterial;  // a bare `usemtl` (as we write it): no material
      return;
    }
    MeshAttributes& a = attributes();
    if (a.face_material.empty() && material_ == kNoMaterial)
      a.face_material.assign(triangles().size(), kNoMaterial);
    const auto [it, added] =
        material_index_.try_emplace(std::string(name), static_cast<std::uint32_t>(a.materials.size()));
    if (added) a.materials.emplace_back(name);
    material_ = it->second;
  }

  void finish_corner(CornerTable& table, const char* name, AttributeKind kind,
                     std::array<const char*, 3> channels, std::string_view what) {
    std::size_t& dropped_lines = kind == AttributeKind::texcoord ? dropped_.texcoords : dropped_.normals;
    dropped_lines = table.lines;  // until kept
    if (table.corners.empty()) return;
    if (table.max_index > static_cast<std::int64_t>(table.lines)) {
      throw_line_error(in_.name(), table.max_index_line,
                       fmt::format("{} index {} is out of range (OBJ counts from 1): the file has "
                                   "{} of them",
                                   what, table.max_index, table.lines));
    }
    if (!table.nonfinite.empty()) {
      result_.warnings.push_back(fmt::format("{}: dropped the {} coordinates: {}", in_.name(),
                                             what, table.nonfinite));
      return;
    }
    const std::size_t faces = triangles().size();
    if (table.corners.size() != faces) {
      result_.warnings.push_back(fmt::format(
          "{}: dropped the {} indices: {} faces give them but {} do not (the first, line {})",
          in_.name(), what, table.faces_with, table.faces_without, table.first_without_line));
      return;
    }
    CornerAttribute c;
    c.name = name;
    c.kind = kind;
    c.channels.assign(channels.begin(), channels.begin() + static_cast<std::ptrdiff_t>(table.width));
    c.type = ScalarType::float64;
    c.values.reserve(table.lines * table.width);
    for (std::size_t j = 0; j < table.lines; ++j)
      for (std::size_t k = 0; k < table.width; ++k) c.values.push_back(table.values[3 * j + k]);
    c.corners = std::move(table.corners);
    attributes().corner.push_back(std::move(c));
    dropped_lines = 0;
  }

  void finish_vertex_extras() {
    const std::size_t n = positions().size();
    if (dropped_.vertex_extras == 0) return;
    if (dropped_.vertex_extras != n || !extras_consistent_ ||
        (extras_width_ != 1 && extras_width_ != 3 && extras_width_ != 4))
      return;  // counted in the warning
    if (!extras_nonfinite_.empty()) {
      result_.warnings.push_back(fmt::format("{}: dropped the vertex {}: {}", in_.name(),
                                             extras_width_ == 1 ? "weights" : "colours",
                                             extras_nonfinite_));
      dropped_.vertex_extras = 0;
      return;
    }
    VertexAttribute a;
    if (extras_width_ == 1) {
      a.name = "weight";
      a.channels = {"w"};
    } else {
      a.name = "color";
      a.kind = AttributeKind::color;
      a.channels = {"red", "green", "blue"};
      if (extras_width_ == 4) a.channels.emplace_back("alpha");
    }
    a.values = std::move(extra_values_);
    attributes().vertex.push_back(std::move(a));
    dropped_.vertex_extras = 0;
  }

  // Keywords whose data the reader does not keep: counted for the warning.
  bool count_dropped(std::string_view key) {
    std::size_t* counter = key == "vp"                         ? &dropped_.parameters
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
  std::string extras_nonfinite_;  // the first non-finite colour or weight, in words
  std::int64_t max_index_ = 0;  // checked at the end: OBJ allows forward references
  std::size_t max_index_line_ = 0;
  std::size_t unknown_lines_ = 0;
  std::size_t first_unknown_line_ = 0;
  std::string first_unknown_;
  CornerTable texcoords_, normals_;
  std::vector<double> extra_values_;
  std::size_t extras_width_ = 0;
  bool extras_consistent_ = true;
  std::uint32_t material_ = kNoMaterial;
  std::unordered_map<std::string, std::uint32_t> material_index_;
  bool polygons_ = false;  // ReadOptions::polygons
  // One face's corners as read (reused: no allocation per face).
  std::vector<std::uint32_t> face_vertices_, face_entries_;
  std::vector<std::int64_t> face_tex_, face_nor_;
};

// Whether the '\' at `i` ends its line (blanks aside: the line end's '\r'
// too) outside a comment, whose text is free (a Windows path may end in '\').
bool continues_line(std::string_view data, std::size_t i) {
  std::size_t j = i + 1;
  while (j < data.size() && is_blank(data[j])) ++j;
  if (j < data.size() && data[j] != '\n') return false;
  const std::size_t newline = data.rfind('\n', i);
  const std::size_t start = newline == std::string_view::npos ? 0 : newline + 1;
  return data.substr(start, i - start).find('#') == std::string_view::npos;
}

// OBJ's long lines: a line ending with '\' goes on on the next one. Returns a
// copy in which each such '\' and the line end after it are blanks, and those
// line ends come back after the joined line, so that the lines after it keep
// their numbers (a message names the line the statement starts on); nothing
// when no line goes on.
std::optional<std::string> with_continued_lines_joined(std::string_view data) {
  std::size_t i = data.find('\\');
  while (i != std::string_view::npos && !continues_line(data, i)) i = data.find('\\', i + 1);
  if (i == std::string_view::npos) return std::nullopt;
  std::string out;
  out.reserve(data.size());
  out.append(data.substr(0, i));
  std::size_t taken = 0;  // line ends taken out of the statement being joined
  for (; i < data.size(); ++i) {
    const char c = data[i];
    if (c == '\\' && continues_line(data, i)) {
      for (; i < data.size() && data[i] != '\n'; ++i) out += ' ';
      if (i < data.size()) {
        out += ' ';
        ++taken;
      }
      continue;
    }
    out += c;
    if (c == '\n') {
      out.append(taken, '\n');
      taken = 0;
    }
  }
  return out;
}

}  // namespace

ReadResult read_obj(std::string_view data, const std::string& name, const ReadOptions& options) {
  if (const std::optional<std::string> joined = with_continued_lines_joined(data))
    return ObjReader(*joined, name, options).read();
  return ObjReader(data, name, options).read();
}

namespace {

// The values a vt or vn line gives: a corner attribute's table, or a vertex
// attribute (one entry per vertex, index = vertex index).
struct ObjTable {
  const std::vector<double>* values = nullptr;
  std::size_t width = 0;
  const CornerAttribute* corner = nullptr;  // null: per vertex
  explicit operator bool() const { return values != nullptr; }
  std::uint32_t entry(std::size_t f, std::size_t k, const Triangle& t) const {
    return corner != nullptr ? corner->corners[f][k] : t[k];
  }
};

ObjTable obj_table(const MeshAttributes& a, AttributeKind kind, std::size_t lo, std::size_t hi) {
  if (const CornerAttribute* c = find_corner_attribute(a, kind, lo, hi)) return {&c->values, c->width(), c};
  if (const VertexAttribute* v = find_vertex_attribute(a, kind, lo, hi)) return {&v->values, v->width(), nullptr};
  return {};
}

void write_table(BufferedWriter& out, std::string_view key, const ObjTable& table) {
  if (!table) return;
  const std::vector<double>& v = *table.values;
  for (std::size_t i = 0; i + table.width <= v.size(); i += table.width) {
    out.write(key);
    for (std::size_t c = 0; c < table.width; ++c) {
      out.put(' ');
      out.number(v[i + c]);
    }
    out.put('\n');
  }
}

std::vector<std::string> write_obj_with_attributes(BufferedWriter& out,
                                                   std::span<const Vec3> positions,
                                                   FaceList triangles, const MeshAttributes& a) {
  const ObjTable vt = obj_table(a, AttributeKind::texcoord, 1, 3);
  const ObjTable vn = obj_table(a, AttributeKind::normal, 3, 3);
  const VertexAttribute* color = find_vertex_attribute(a, AttributeKind::color, 3, 4);
  const VertexAttribute* weight = nullptr;
  if (color == nullptr) {
    for (const VertexAttribute& v : a.vertex)
      if (v.kind == AttributeKind::generic && v.name == "weight" && v.width() == 1) weight = &v;
  }
  const VertexAttribute* extra = color != nullptr ? color : weight;
  DroppedAttributes dropped;
  for (const VertexAttribute& v : a.vertex)
    if (&v != extra && (vt.corner != nullptr || &v.values != vt.values) &&
        (vn.corner != nullptr || &v.values != vn.values))
      dropped.vertex(v);
  for (const CornerAttribute& c : a.corner)
    if (&c != vt.corner && &c != vn.corner) dropped.corner(c);

  write_comment_lines(out, &a);
  for (const std::string& lib : a.material_libraries) {
    out.write("mtllib ");
    out.write(lib);
    out.put('\n');
  }
  const double scale = color != nullptr ? integer_max(color->type) : 1.0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3& p = positions[i];
    out.write("v ");
    if (extra == nullptr) {
      out.line3(p.x(), p.y(), p.z());
      continue;
    }
    out.number(p.x());
    out.put(' ');
    out.number(p.y());
    out.put(' ');
    out.number(p.z());
    for (std::size_t c = 0; c < extra->width(); ++c) {
      out.put(' ');
      out.number(extra->values[i * extra->width() + c] / scale);
    }
    out.put('\n');
  }
  write_table(out, "vt", vt);
  write_table(out, "vn", vn);
  std::uint32_t material = kNoMaterial;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    if (!a.face_material.empty() && a.face_material[f] != material) {
      material = a.face_material[f];
      out.write("usemtl");
      if (material != kNoMaterial) {
        out.put(' ');
        out.write(a.materials[material]);
      }
      out.put('\n');
    }
    const Triangle t = triangles[f];
    out.put('f');
    for (std::size_t k = 0; k < 3; ++k) {
      out.put(' ');
      out.number(t[k] + std::uint64_t{1});
      if (vt || vn) out.put('/');
      if (vt) out.number(vt.entry(f, k, t) + std::uint64_t{1});
      if (vn) {
        out.put('/');
        out.number(vn.entry(f, k, t) + std::uint64_t{1});
      }
    }
    out.put('\n');
  }
  std::vector<std::string> warnings;
  dropped.report("OBJ", warnings);
  return warnings;
}

}  // namespace

std::vector<std::string> write_obj(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const MeshAttributes* attributes) {
  if (attributes != nullptr) return write_obj_with_attributes(out, positions, triangles, *attributes);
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
