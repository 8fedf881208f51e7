// Object File Format: an optional `OFF` keyword, counts, then one vertex and
// one face per line. Colours or normals after the values on a line (COFF,
// NOFF, per-face colours) are skipped; comments and blank lines may appear
// anywhere.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "io/io_detail.h"
#include "delmesh/core/growth.h"

namespace delmesh::io_detail {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

class OffReader {
public:
  OffReader(std::string_view data, const std::string& name) : in_(data, name) {}

  ReadResult read() {
    read_header();
    const auto remaining = static_cast<std::size_t>(in_.end() - in_.pos());
    // Never trust a count for an allocation: a vertex takes at least 6 bytes.
    detail::reserve_huge(result_.mesh.positions, with_room(std::min(vertex_count_, remaining / 6)));
    detail::reserve_huge(result_.mesh.triangles, std::min(face_count_, remaining / 8));
    for (std::size_t i = 0; i < vertex_count_; ++i) read_vertex(i);
    for (std::size_t i = 0; i < face_count_; ++i) read_face(i);
    in_.skip_space_and_comments();
    if (!in_.at_end()) {
      in_.fail(fmt::format("unexpected data {} after the {} faces the header promises: the "
                           "header's counts are wrong?",
                           quote(in_.peek_token()), face_count_));
    }
    if (vertices_with_extras_ + faces_with_extras_ > 0) {
      result_.warnings.push_back(fmt::format(
          "{}: only positions and triangles are read; dropped: the values after them on {} "
          "vertex and {} face lines (colours, normals or texture coordinates; an output has "
          "none of them)",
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
        in_.fail(fmt::format("non-finite coordinate {} in vertex {} (counting from 0)",
                             quote({start, static_cast<std::size_t>(in_.pos() - start)}), i));
      }
    }
    vertices_with_extras_ += skip_extra_numbers();
    result_.mesh.positions.push_back(p);
    in_.next_line();
  }

  void read_face(std::size_t i) {
    in_.skip_empty_lines();
    need_more(true, i, false);
    const std::int64_t k = in_.read_int("a face's vertex count");
    if (k > 3) {
      in_.fail(fmt::format("not a triangle mesh: face at line {} has {} vertices", in_.line(), k));
    }
    if (k < 3) {
      in_.fail(fmt::format("face at line {} has {} vertices; a face needs 3", in_.line(), k));
    }
    Triangle t{};
    for (std::uint32_t& v : t) {
      need_more(true, i, true);
      const std::int64_t index = in_.read_int("a vertex index");
      if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count_) {
        in_.fail(fmt::format("vertex index {} is out of range: the file has {} vertices (0..{}, "
                             "counting from 0)",
                             index, vertex_count_, static_cast<std::int64_t>(vertex_count_) - 1));
      }
      v = static_cast<std::uint32_t>(index);
    }
    faces_with_extras_ += skip_extra_numbers();
    result_.mesh.triangles.push_back(t);
    in_.next_line();
  }

  TextScanner in_;
  ReadResult result_;
  std::size_t vertex_count_ = 0;
  std::size_t face_count_ = 0;
  std::size_t vertices_with_extras_ = 0;
  std::size_t faces_with_extras_ = 0;
};

}  // namespace

ReadResult read_off(std::string_view data, const std::string& name) {
  return OffReader(data, name).read();
}

std::vector<std::string> write_off(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles) {
  out.write("OFF\n");
  out.number(positions.size());
  out.put(' ');
  out.number(triangles.size());
  out.write(" 0\n");
  for (const Vec3& p : positions) {
    out.line3(p.x(), p.y(), p.z());
  }
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle t = triangles[f];
    out.write("3 ");
    out.line3(t[0], t[1], t[2]);
  }
  return {};
}

}  // namespace delmesh::io_detail
