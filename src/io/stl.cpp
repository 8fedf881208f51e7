// STL, binary and ascii. STL stores each facet's corners separately, so
// corners at equal positions (bit-identical, or -0 against +0) are welded
// into one vertex, in order of first appearance.
//
// Binary or ascii: a binary file is 84 + 50 n bytes, n being the count at byte
// 80. That size check decides first, since binary files may start with
// "solid" too; otherwise a file that starts with "solid" is ascii.

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/ranges.h>
#include <fmt/format.h>

#include "io/io_detail.h"
#include "delmesh/core/growth.h"

namespace delmesh::io_detail {

namespace {

constexpr std::size_t binary_header_size = 84;
constexpr std::size_t binary_facet_size = 50;

// Maps positions, by bit pattern (one for -0 and +0), to vertex indices in order of first
// appearance: an open-addressing hash table of indices into `positions`.
class Welder {
public:
  Welder(std::vector<Vec3>& positions, std::size_t expected) : positions_(positions) {
    std::size_t capacity = 64;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, empty);
  }

  std::uint32_t insert(const Vec3& p) {
    const auto bits = key(p);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(bits) & mask;; i = (i + 1) & mask) {
      const std::uint32_t slot = slots_[i];
      if (slot == empty) {
        const auto index = static_cast<std::uint32_t>(positions_.size());
        positions_.push_back(p);
        slots_[i] = index;
        if (2 * positions_.size() > slots_.size()) grow();
        return index;
      }
      if (key(positions_[slot]) == bits) return slot;
    }
  }

private:
  static constexpr std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();
  using Key = std::array<std::uint64_t, 3>;

  // Equal coordinates are one point: -0 and +0 too (the first corner's
  // bits are kept), so that a closed surface does not open along them.
  static std::uint64_t weld_bits(double x) {
    return x == 0 ? 0 : std::bit_cast<std::uint64_t>(x);
  }
  static Key key(const Vec3& p) { return {weld_bits(p.x()), weld_bits(p.y()), weld_bits(p.z())}; }
  static std::size_t hash(const Key& k) {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const std::uint64_t v : k) {
      h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h *= 0xbf58476d1ce4e5b9ULL;
      h ^= h >> 31;
    }
    return static_cast<std::size_t>(h);
  }
  void grow() {
    std::vector<std::uint32_t> old(slots_.size() * 2, empty);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const std::uint32_t index : old) {
      if (index == empty) continue;
      std::size_t i = hash(key(positions_[index])) & mask;
      while (slots_[i] != empty) i = (i + 1) & mask;
      slots_[i] = index;
    }
  }

  std::vector<Vec3>& positions_;
  std::vector<std::uint32_t> slots_;
};

void add_weld_warning(ReadResult& result, const std::string& name) {
  const std::size_t corners = 3 * result.mesh.triangles.size();
  const std::size_t welded = corners - result.mesh.positions.size();
  if (welded > 0) {
    result.warnings.push_back(fmt::format(
        "{}: welded {} of {} STL corners at equal positions into {} vertices", name,
        welded, corners, result.mesh.positions.size()));
  }
}

ReadResult read_binary_stl(std::string_view data, const std::string& name, std::size_t facets) {
  ReadResult result;
  detail::reserve_huge(result.mesh.triangles, facets);
  detail::reserve_huge(result.mesh.positions, facets / 2 + 3);
  Welder welder(result.mesh.positions, facets / 2 + 3);
  const bool swap = !host_is_little_endian();
  const char* p = data.data() + binary_header_size;
  std::size_t with_attribute = 0;  // facets whose attribute bytes are not 0 (colour, often)
  for (std::size_t i = 0; i < facets; ++i, p += binary_facet_size) {
    with_attribute += load<std::uint16_t>(p + 48, swap) != 0;
    Triangle t{};
    for (std::size_t c = 0; c < 3; ++c) {
      Vec3 corner;
      for (std::size_t k = 0; k < 3; ++k) {
        const float v = load<float>(p + 12 + 12 * c + 4 * k, swap);
        if (!std::isfinite(v)) {
          throw_element_error(name, "facet", i,
                              fmt::format("non-finite coordinate {} in corner {}", v, c));
        }
        corner[static_cast<Eigen::Index>(k)] = static_cast<double>(v);
      }
      t[c] = welder.insert(corner);
    }
    result.mesh.triangles.push_back(t);
  }
  add_weld_warning(result, name);
  const std::string_view header = data.substr(0, 80);
  const bool color_header = header.find("COLOR=") != std::string_view::npos;
  if (with_attribute > 0 || color_header) {
    std::vector<std::string> parts;
    if (with_attribute > 0)
      parts.push_back(fmt::format("the attribute bytes of {} of {} facets", with_attribute, facets));
    if (color_header) parts.push_back("the header's COLOR=");
    result.warnings.push_back(fmt::format("{}: not kept: {} (colours, in some programs' files)",
                                          name, fmt::join(parts, " and ")));
  }
  return result;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

class AsciiStlReader {
public:
  AsciiStlReader(std::string_view data, const std::string& name)
      : in_(data, name), welder_(result_.mesh.positions, data.size() / 400 + 3) {}

  ReadResult read() {
    for (;;) {
      in_.skip_space();
      if (in_.at_end()) break;
      expect("solid");
      in_.next_line();  // the solid's name
      if (!read_solid()) {
        result_.warnings.push_back(
            fmt::format("{}: the ascii STL ends without 'endsolid'", in_.name()));
        break;
      }
    }
    add_weld_warning(result_, in_.name());
    return std::move(result_);
  }

private:
  // The next word; "truncated" at the end of the file.
  std::string_view word() {
    in_.skip_space();
    if (in_.at_end()) {
      in_.fail(fmt::format("truncated: file ends inside facet {} (counting from 0)",
                           result_.mesh.triangles.size()));
    }
    return in_.token();
  }

  void expect(std::string_view keyword) {
    const std::string_view w = word();
    if (!iequals(w, keyword)) in_.fail(fmt::format("expected '{}', found {}", keyword, quote(w)));
  }

  // Returns false if the file ends after a complete facet without `endsolid`.
  bool read_solid() {
    for (;;) {
      in_.skip_space();
      if (in_.at_end()) return false;
      const std::string_view w = in_.token();
      if (iequals(w, "endsolid")) {
        in_.next_line();  // the name again
        return true;
      }
      if (!iequals(w, "facet")) {
        in_.fail(fmt::format("expected 'facet' or 'endsolid', found {}", quote(w)));
      }
      read_facet();
    }
  }

  void read_facet() {
    const std::size_t facet_line = in_.line();
    expect("normal");
    for (int k = 0; k < 3; ++k) {
      in_.skip_space();
      (void)in_.read_double("a normal component");  // unused; may be nan in the wild
    }
    expect("outer");
    expect("loop");
    Triangle t{};
    std::size_t corners = 0;
    for (;;) {
      const std::string_view w = word();
      if (iequals(w, "endloop")) break;
      if (!iequals(w, "vertex")) in_.fail(fmt::format("expected 'vertex' or 'endloop', found {}", quote(w)));
      Vec3 corner;
      for (Eigen::Index k = 0; k < 3; ++k) {
        in_.skip_space();
        const char* start = in_.pos();
        corner[k] = in_.read_double("a coordinate");
        if (!std::isfinite(corner[k])) {
          in_.fail(fmt::format("non-finite coordinate {}",
                               quote({start, static_cast<std::size_t>(in_.pos() - start)})));
        }
      }
      const std::uint32_t v = welder_.insert(corner);
      if (corners < 3) t[corners] = v;
      ++corners;
    }
    if (corners > 3) {
      in_.fail(fmt::format("not a triangle mesh: facet at line {} has {} vertices", facet_line,
                           corners));
    }
    if (corners < 3) {
      in_.fail(fmt::format("facet at line {} has {} vertices; a facet needs 3", facet_line,
                           corners));
    }
    expect("endfacet");
    result_.mesh.triangles.push_back(t);
  }

  TextScanner in_;
  ReadResult result_;
  Welder welder_;
};

bool starts_with_solid(std::string_view data) {
  std::size_t i = 0;
  while (i < data.size() && is_space(data[i])) ++i;
  if (data.size() - i < 5 || !iequals(data.substr(i, 5), "solid")) return false;
  return data.size() - i == 5 || is_space(data[i + 5]);
}

}  // namespace

ReadResult read_stl(std::string_view data, const std::string& name) {
  std::uint64_t facets = 0;
  bool binary_size_matches = false;
  if (data.size() >= binary_header_size) {
    facets = load<std::uint32_t>(data.data() + 80, !host_is_little_endian());
    binary_size_matches = binary_header_size + binary_facet_size * facets == data.size();
  }
  if (binary_size_matches) return read_binary_stl(data, name, static_cast<std::size_t>(facets));
  const std::string binary_hint =
      data.size() >= binary_header_size
          ? fmt::format("as a binary STL, its header's {} triangles need {} bytes, but the file "
                        "has {}",
                        facets, binary_header_size + binary_facet_size * facets, data.size())
          : std::string();
  if (starts_with_solid(without_bom(data))) {
    try {
      return AsciiStlReader(data, name).read();
    } catch (const InputError& e) {
      // Only a file with NUL bytes looks like a misjudged binary one.
      if (binary_hint.empty() || data.find('\0') == std::string_view::npos) throw;
      throw InputError(fmt::format("{} (and {})", e.what(), binary_hint));
    }
  }
  if (binary_hint.empty()) {
    throw_file_error(name, fmt::format("not an STL file: {} bytes is too short for a binary STL "
                                       "and it does not start with 'solid'",
                                       data.size()));
  }
  throw_file_error(name, fmt::format("binary STL of the wrong size ({}): truncated, or trailing "
                                     "bytes",
                                     binary_hint));
}

// The welds of stl_welded_vertices, among the vertices marked in `used`.
StlWelds stl_welds(std::span<const Vec3> positions, const std::vector<char>& used) {
  struct Corner {
    std::array<std::uint32_t, 3> bits;
    std::uint32_t vertex;
  };
  std::vector<Corner> corners;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (!used[v]) continue;
    Corner c{{}, static_cast<std::uint32_t>(v)};
    for (Eigen::Index k = 0; k < 3; ++k) {
      const auto f = static_cast<float>(positions[v][k]);
      c.bits[k] = f == 0 ? 0 : std::bit_cast<std::uint32_t>(f);  // -0 and +0: one point
    }
    corners.push_back(c);
  }
  std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
    return a.bits != b.bits ? a.bits < b.bits : a.vertex < b.vertex;
  });
  StlWelds w;
  for (std::size_t i = 1; i < corners.size(); ++i) {
    if (corners[i].bits != corners[i - 1].bits) continue;
    if (w.merged++ == 0) {
      w.first = corners[i - 1].vertex;
      w.second = corners[i].vertex;
    }
  }
  return w;
}

namespace {

// STL has no vertex list: unreferenced vertices are lost, and a reader welds
// corners with bit-identical coordinates (ours does), so distinct vertices at
// one float point come back as one, and the mesh may no longer be manifold.
// O(V log V), for STL only.
std::vector<std::string> vertex_list_warnings(std::span<const Vec3> positions, FaceList triangles) {
  std::vector<std::string> warnings;
  std::vector<char> used(positions.size(), 0);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (const std::uint32_t v : triangles[i]) used[v] = 1;
  if (const auto unused = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
      unused > 0) {
    warnings.push_back(
        fmt::format("STL has no vertex list: {} unreferenced vertices are not written", unused));
  }
  const StlWelds welds = stl_welds(positions, used);
  const std::size_t merged = welds.merged;
  const std::uint32_t first = welds.first, second = welds.second;
  if (merged == 0) return warnings;
  warnings.push_back(fmt::format("STL has no vertex list and readers weld corners at the same point: {} "
                     "vertices will merge with another when this file is read back (e.g. "
                     "vertices {} and {}, both at ({}, {}, {}) in float); use OBJ, OFF or PLY "
                     "to keep them apart",
                     merged, first, second, static_cast<float>(positions[first].x()),
                     static_cast<float>(positions[first].y()),
                     static_cast<float>(positions[first].z())));
  return warnings;
}

}  // namespace

std::vector<std::string> write_stl(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const MeshAttributes* attributes) {
  if (triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(fmt::format("cannot write STL: {} triangles is more than it can count",
                                 triangles.size()));
  }
  std::array<char, 80> header{};
  header.fill(' ');
  const std::string_view title = "binary STL written by delmesh";  // must not start with "solid"
  std::copy(title.begin(), title.end(), header.begin());
  out.write({header.data(), header.size()});
  out.little_endian(static_cast<std::uint32_t>(triangles.size()));
  std::size_t changed = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle t = triangles[i];
    const Vec3& a = positions[t[0]];
    const Vec3& b = positions[t[1]];
    const Vec3& c = positions[t[2]];
    Vec3 normal = (b - a).cross(c - a);
    const double length = normal.norm();
    normal = length > 0 && std::isfinite(length) ? Vec3(normal / length) : Vec3::Zero();
    for (Eigen::Index k = 0; k < 3; ++k) out.little_endian(static_cast<float>(normal[k]));
    for (const std::uint32_t v : t) {
      for (Eigen::Index k = 0; k < 3; ++k) {
        const double x = positions[v][k];
        const auto f = static_cast<float>(x);
        if (std::isfinite(x) && !std::isfinite(f)) {
          throw InputError(fmt::format("cannot write STL: coordinate {} of vertex {} is outside "
                                       "the float range",
                                       x, v));
        }
        if (static_cast<double>(f) != x) ++changed;
        out.little_endian(f);
      }
    }
    out.little_endian(std::uint16_t{0});
  }
  std::vector<std::string> warnings;
  if (changed > 0) {
    warnings.push_back(fmt::format("STL stores single-precision coordinates; positions were "
                                   "rounded to float ({} corner coordinates changed)",
                                   changed));
  }
  for (std::string& w : vertex_list_warnings(positions, triangles)) warnings.push_back(std::move(w));
  if (attributes != nullptr) {
    DroppedAttributes dropped;
    dropped.all(*attributes);
    dropped.report("STL", warnings);
  }
  return warnings;
}

}  // namespace delmesh::io_detail
