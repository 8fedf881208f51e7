// Object File Format: an optional `[ST][C][N]OFF` keyword, counts, then one
// vertex and one face per line. The prefixes say what follows x y z on a
// vertex line, in this order: N a normal, C a colour (3 or 4 values), ST
// texture coordinates (Geomview's OFF). Other values after a line's values
// (per-face colours, or values a keyword does not announce) are skipped with
// a warning; comments and blank lines may appear anywhere.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <charconv>
#include <limits>

#include <fmt/format.h>

#include "io/io_detail.h"
#include "delmesh/core/growth.h"

namespace delmesh::io_detail {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

class OffReader {
public:
  OffReader(std::string_view data, const std::string& name, const ReadOptions& options)
      : in_(data, name), polygons_(options.polygons) {}

  ReadResult read() {
    read_header();
    const auto remaining = static_cast<std::size_t>(in_.end() - in_.pos());
    // Never trust a count for an allocation: a vertex takes at least 6 bytes.
    detail::reserve_huge(result_.mesh.positions, with_room(std::min(vertex_count_, remaining / 6)));
    detail::reserve_huge(result_.mesh.triangles, std::min(face_count_, remaining / 8));
    if (normals_ || colors_ || texcoords_) {
      // With the positions' room: make carries the values in place (carry.cpp).
      const std::size_t n = with_room(std::min(vertex_count_, remaining / 6));
      if (normals_) normal_values_.reserve(3 * n);
      if (colors_) color_values_.reserve(4 * n);
      if (texcoords_) texcoord_values_.reserve(2 * n);
    }
    for (std::size_t i = 0; i < vertex_count_; ++i) read_vertex(i);
    keep_attributes();
    for (std::size_t i = 0; i < face_count_; ++i) read_face(i);
    in_.skip_space_and_comments();
    if (!in_.at_end()) {
      in_.fail(fmt::format("unexpected data {} after the {} faces the header promises: the "
                           "header's counts are wrong?",
                           quote(in_.peek_token()), face_count_));
    }
    if (vertices_with_extras_ + faces_with_extras_ > 0) {
      result_.warnings.push_back(fmt::format(
          "{}: dropped: the values after what the keyword announces on {} vertex and {} face "
          "lines (colours, normals or texture coordinates; an output has none of them)",
          in_.name(), vertices_with_extras_, faces_with_extras_));
    }
    return std::move(result_);
  }

private:
  void read_header() {
    in_.skip_empty_lines();
    if (in_.at_end()) in_.fail("not an OFF file: only blanks and comments");
    const std::string_view first = in_.peek_token();
    const bool has_keyword = first.size() >= 3 && first.substr(first.size() - 3) == "OFF";
    if (has_keyword || !is_digit(*in_.pos())) {
      const std::string_view key = in_.token();
      // [ST][C][N][4][n]OFF: texture coordinates, colours and normals are
      // extra values on each vertex line; 4 and n change the dimension.
      if (key.size() < 3 || key.substr(key.size() - 3) != "OFF") {
        in_.fail(fmt::format("not an OFF file: expected 'OFF', found {}", quote(key)));
      }
      const std::string_view prefix = key.substr(0, key.size() - 3);
      if (prefix.find_first_of("4n") != std::string_view::npos) {
        in_.fail(fmt::format("{}: only 3D OFF files are supported", quote(key)));
      }
      if (prefix.find_first_not_of("STCN") != std::string_view::npos) {
        in_.fail(fmt::format("not an OFF file: unknown keyword {}", quote(key)));
      }
      texcoords_ = prefix.find("ST") != std::string_view::npos;
      colors_ = prefix.find('C') != std::string_view::npos;
      normals_ = prefix.find('N') != std::string_view::npos;
      in_.skip_blanks();
      if (in_.at_eol()) {
        in_.next_line();
        in_.skip_empty_lines();
        if (in_.at_end()) in_.fail("truncated: file ends before the vertex and face counts");
      }
    }
    vertex_count_ = read_count("the vertex count");
    face_count_ = read_count("the face count");
    in_.skip_blanks();
    if (!in_.at_eol()) (void)read_count("the edge count");  // any value: it is not used
    in_.skip_blanks();
    if (!in_.at_eol()) {
      in_.fail(fmt::format("unexpected {} after the counts", quote(in_.peek_token())));
    }
    if (vertex_count_ > std::numeric_limits<std::uint32_t>::max()) {
      in_.fail(fmt::format("vertex count {} is too large", vertex_count_));
    }
    in_.next_line();
  }

  std::size_t read_count(std::string_view what) {
    const std::int64_t n = in_.read_int(what);
    if (n < 0) in_.fail(fmt::format("{} is negative ({})", what, n));
    return static_cast<std::size_t>(n);
  }

  // Fails with "truncated" if the file ends before the next value of item i
  // (0-based; messages count from 1).
  void need_more(bool is_face, std::size_t i, bool started) {
    in_.skip_blanks();
    if (!in_.at_end()) return;
    const std::size_t total = is_face ? face_count_ : vertex_count_;
    const char* one = is_face ? "face" : "vertex";
    const char* many = is_face ? "faces" : "vertices";
    if (started) {
      in_.fail(fmt::format("truncated: header promises {} {}, file ends in {} {} (counting from 0)",
                           total, many, one, i));
    }
    in_.fail(fmt::format("truncated: header promises {} {}, file ends after {} {}", total, many,
                         i, i == 1 ? one : many));
  }

  // Returns whether there were any, for the warning.
  bool skip_extra_numbers() {
    bool any = false;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      (void)in_.read_double("a number (a colour or normal)");
      any = true;
    }
    return any;
  }

  void read_vertex(std::size_t i) {
    static constexpr std::array<std::string_view, 3> names = {
        "an x coordinate", "a y coordinate", "a z coordinate"};
    in_.skip_empty_lines();
    Vec3 p;
    for (std::size_t k = 0; k < 3; ++k) {
      need_more(false, i, k > 0);
      const char* start = in_.pos();
      p[static_cast<Eigen::Index>(k)] = in_.read_double(names[k]);
      if (!std::isfinite(p[static_cast<Eigen::Index>(k)])) {
        const std::string_view text(start, static_cast<std::size_t>(in_.pos() - start));
        in_.fail(fmt::format("{} coordinate {} in vertex {} (counting from 0)",
                             nonfinite_words(text), quote(text), i));
      }
    }
    if (normals_ || colors_ || texcoords_) {
      read_vertex_attributes(i);
    } else {
      vertices_with_extras_ += skip_extra_numbers();
    }
    result_.mesh.positions.push_back(p);
    in_.next_line();
  }

  // x y z [nx ny nz] [r g b [a]] [s t]: what the keyword's prefixes announce.
  void read_vertex_attributes(std::size_t i) {
    if (normals_) {
      for (const char* what : {"a normal's nx", "a normal's ny", "a normal's nz"})
        normal_values_.push_back(attribute_value(i, what));
    }
    // The values after the normal, read before they are assigned: a colour
    // has 3 or 4 of them, and ST takes the last 2.
    std::array<double, 7> rest{};
    std::array<bool, 7> integral{};
    std::size_t n = 0;
    for (in_.skip_blanks(); !in_.at_eol(); in_.skip_blanks()) {
      if (n >= rest.size()) {  // too many: counted for the message
        (void)in_.read_double("a number");
        ++n;
        continue;
      }
      const std::string_view token = in_.peek_token();
      integral[n] = token.find_first_of(".eEnNiI") == std::string_view::npos;
      rest[n++] = attribute_value(i, "a colour or texture coordinate");
    }
    const std::size_t st = texcoords_ ? 2 : 0;
    std::size_t c = 0;
    if (colors_) {
      c = n >= st ? n - st : 0;
      if (c != 3 && c != 4)
        in_.fail(fmt::format("vertex {} (counting from 0) has {} values after its position{}; a "
                             "colour needs 3 or 4{}",
                             i, n + (normals_ ? 3 : 0), normals_ ? " (normal included)" : "",
                             texcoords_ ? ", then 2 texture coordinates" : ""));
      if (color_width_ == 0) color_width_ = c;
      if (c != color_width_)
        in_.fail(fmt::format("vertex {} (counting from 0) has a colour of {} values, the vertices "
                             "before it {}",
                             i, c, color_width_));
      for (std::size_t k = 0; k < c; ++k) {
        color_values_.push_back(rest[k]);
        colors_integral_ = colors_integral_ && integral[k] && rest[k] >= 0 && rest[k] <= 255;
      }
    }
    if (texcoords_) {
      if (n < c + 2)
        in_.fail(fmt::format("vertex {} (counting from 0) lacks its 2 texture coordinates", i));
      texcoord_values_.push_back(rest[c]);
      texcoord_values_.push_back(rest[c + 1]);
    }
    vertices_with_extras_ += n > c + st;
  }

  // Any number: a non-finite one drops its attribute (keep_attributes), as
  // in the other readers, not the mesh.
  double attribute_value([[maybe_unused]] std::size_t i, std::string_view what) {
    return in_.read_double(what);
  }

  void keep_attributes() {
    MeshAttributes& a = result_.attributes;
    const auto add = [&](const char* name, AttributeKind kind, std::vector<std::string> channels,
                         ScalarType type, std::vector<double>& values) {
      const auto bad = std::find_if(values.begin(), values.end(),
                                    [](double x) { return !std::isfinite(x); });
      if (bad != values.end()) {
        result_.warnings.push_back(fmt::format(
            "{}: dropped vertex attribute '{}': vertex {} (counting from 0) has the non-finite "
            "value {}",
            in_.name(), name, (bad - values.begin()) / std::ssize(channels), *bad));
        return;
      }
      VertexAttribute v;
      v.name = name;
      v.kind = kind;
      v.channels = std::move(channels);
      v.type = type;
      v.values = std::move(values);
      a.vertex.push_back(std::move(v));
    };
    if (normals_) add("normal", AttributeKind::normal, {"nx", "ny", "nz"}, ScalarType::float64, normal_values_);
    if (colors_ && color_width_ != 0) {
      std::vector<std::string> channels = {"red", "green", "blue"};
      if (color_width_ == 4) channels.emplace_back("alpha");
      add("color", AttributeKind::color, std::move(channels),
          colors_integral_ ? ScalarType::uint8 : ScalarType::float64, color_values_);
    }
    if (texcoords_) add("texcoord", AttributeKind::texcoord, {"u", "v"}, ScalarType::float64, texcoord_values_);
  }

  void read_face(std::size_t i) {
    in_.skip_empty_lines();
    need_more(true, i, false);
    const std::int64_t k = in_.read_int("a face's vertex count");
    if (k > 3 && !polygons_) {
      in_.fail(fmt::format("not a triangle mesh: face at line {} has {} vertices", in_.line(), k));
    }
    if (k < 3) {
      in_.fail(fmt::format("face at line {} has {} vertices; a face needs 3", in_.line(), k));
    }
    if (k == 3) {
      Triangle t{};
      for (std::uint32_t& v : t) v = read_vertex_index(i);
      faces_with_extras_ += skip_extra_numbers();
      result_.mesh.triangles.push_back(t);
      in_.next_line();
      return;
    }
    const auto n = static_cast<std::size_t>(k);
    if (const std::string problem = fan_limit_problem(result_.mesh.triangles.size(), n);
        !problem.empty())
      in_.fail(problem);
    // Never trust a count for an allocation: an index takes at least 2 bytes.
    face_.clear();
    face_.reserve(std::min(n, static_cast<std::size_t>(in_.end() - in_.pos()) / 2 + 1));
    for (std::size_t c = 0; c < n; ++c) face_.push_back(read_vertex_index(i));
    faces_with_extras_ += skip_extra_numbers();
    push_face(face_, result_.mesh.triangles, result_.polygons);
    in_.next_line();
  }

  // The next vertex index of face i.
  std::uint32_t read_vertex_index(std::size_t i) {
    need_more(true, i, true);
    const std::int64_t index = in_.read_int("a vertex index");
    if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count_) {
      in_.fail(fmt::format("vertex index {} is out of range: the file has {} vertices (0..{}, "
                           "counting from 0)",
                           index, vertex_count_, static_cast<std::int64_t>(vertex_count_) - 1));
    }
    return static_cast<std::uint32_t>(index);
  }

  TextScanner in_;
  ReadResult result_;
  std::size_t vertex_count_ = 0;
  std::size_t face_count_ = 0;
  std::size_t vertices_with_extras_ = 0;
  std::size_t faces_with_extras_ = 0;
  bool normals_ = false, colors_ = false, texcoords_ = false;  // the keyword's N, C, ST
  std::vector<double> normal_values_, color_values_, texcoord_values_;
  std::size_t color_width_ = 0;
  bool colors_integral_ = true;
  bool polygons_ = false;              // ReadOptions::polygons
  std::vector<std::uint32_t> face_;    // one face's vertices (reused)
};

}  // namespace

ReadResult read_off(std::string_view data, const std::string& name, const ReadOptions& options) {
  return OffReader(data, name, options).read();
}

namespace {

// A colour value of a float type, written so that it reads back as a float
// colour (with a decimal point: "1" would read as an integer colour).
void float_color(BufferedWriter& out, double x) {
  std::array<char, 40> buffer{};
  const auto r = std::to_chars(buffer.data(), buffer.data() + 32, x);
  std::string_view text(buffer.data(), static_cast<std::size_t>(r.ptr - buffer.data()));
  out.write(text);
  if (text.find_first_of(".eEnNiI") == std::string_view::npos) out.write(".0");
}

}  // namespace

std::vector<std::string> write_off(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const MeshAttributes* attributes) {
  const VertexAttribute* normal = nullptr;
  const VertexAttribute* color = nullptr;
  const VertexAttribute* texcoord = nullptr;
  std::vector<std::string> warnings;
  if (attributes != nullptr) {
    const MeshAttributes& a = *attributes;
    normal = find_vertex_attribute(a, AttributeKind::normal, 3, 3);
    color = find_vertex_attribute(a, AttributeKind::color, 3, 4);
    texcoord = find_vertex_attribute(a, AttributeKind::texcoord, 2, 2);
    DroppedAttributes dropped;
    for (const VertexAttribute& v : a.vertex)
      if (&v != normal && &v != color && &v != texcoord) dropped.vertex(v);
    for (const CornerAttribute& c : a.corner) dropped.corner(c);
    dropped.materials(a);
    dropped.report("OFF", warnings);
  }
  if (texcoord != nullptr) out.write("ST");
  if (color != nullptr) out.write("C");
  if (normal != nullptr) out.write("N");
  out.write("OFF\n");
  write_comment_lines(out, attributes);
  out.number(positions.size());
  out.put(' ');
  out.number(triangles.size());
  out.write(" 0\n");
  if (normal == nullptr && color == nullptr && texcoord == nullptr) {
    for (const Vec3& p : positions) {
      out.line3(p.x(), p.y(), p.z());
    }
  } else {
    std::size_t changed = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Vec3& p = positions[i];
      out.number(p.x());
      out.put(' ');
      out.number(p.y());
      out.put(' ');
      out.number(p.z());
      for (const VertexAttribute* attribute : {normal, color, texcoord}) {
        if (attribute == nullptr) continue;
        const std::size_t w = attribute->width();
        for (std::size_t c = 0; c < w; ++c) {
          const double x = attribute->values[i * w + c];
          out.put(' ');
          if (attribute != color) {
            out.number(x);
          } else if (color->type == ScalarType::uint8) {
            out.number(static_cast<std::int64_t>(to_stored(x, ScalarType::uint8, changed)));
          } else {
            float_color(out, x / integer_max(color->type));  // other integer types as 0..1
          }
        }
      }
      out.put('\n');
    }
    if (changed > 0)
      warnings.push_back(fmt::format("OFF stores integer colours as 0..255: {} colour values "
                                     "were rounded or clamped",
                                     changed));
  }
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle t = triangles[f];
    out.write("3 ");
    out.line3(t[0], t[1], t[2]);
  }
  return warnings;
}

}  // namespace delmesh::io_detail
