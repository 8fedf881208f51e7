#pragma once
// Internal: the PLY reader's types: scalar types and their loads, the
// header's elements and properties, and the sink that checks a face list's
// indices (ply.cpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "io/io_detail.h"

namespace delmesh::io_detail::ply {

enum class Scalar : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

inline std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8: return 1;
    case Scalar::i16:
    case Scalar::u16: return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}

inline bool is_integer(Scalar s) { return s != Scalar::f32 && s != Scalar::f64; }

inline std::optional<Scalar> parse_scalar(std::string_view name) {
  struct Entry {
    std::string_view name;
    Scalar type;
  };
  static constexpr std::array<Entry, 16> table = {{{"char", Scalar::i8},    {"int8", Scalar::i8},
                                                   {"uchar", Scalar::u8},   {"uint8", Scalar::u8},
                                                   {"short", Scalar::i16},  {"int16", Scalar::i16},
                                                   {"ushort", Scalar::u16}, {"uint16", Scalar::u16},
                                                   {"int", Scalar::i32},    {"int32", Scalar::i32},
                                                   {"uint", Scalar::u32},   {"uint32", Scalar::u32},
                                                   {"float", Scalar::f32},  {"float32", Scalar::f32},
                                                   {"double", Scalar::f64}, {"float64", Scalar::f64}}};
  for (const Entry& e : table) {
    if (e.name == name) return e.type;
  }
  return std::nullopt;
}

inline double load_real(const char* p, Scalar type, bool swap) {
  switch (type) {
    case Scalar::i8: return load<std::int8_t>(p, swap);
    case Scalar::u8: return load<std::uint8_t>(p, swap);
    case Scalar::i16: return load<std::int16_t>(p, swap);
    case Scalar::u16: return load<std::uint16_t>(p, swap);
    case Scalar::i32: return load<std::int32_t>(p, swap);
    case Scalar::u32: return load<std::uint32_t>(p, swap);
    case Scalar::f32: return static_cast<double>(load<float>(p, swap));
    case Scalar::f64: return load<double>(p, swap);
  }
  return 0.0;
}

// Integer types only (the header check guarantees it for counts and indices).
inline std::int64_t load_integer(const char* p, Scalar type, bool swap) {
  switch (type) {
    case Scalar::i8: return load<std::int8_t>(p, swap);
    case Scalar::u8: return load<std::uint8_t>(p, swap);
    case Scalar::i16: return load<std::int16_t>(p, swap);
    case Scalar::u16: return load<std::uint16_t>(p, swap);
    case Scalar::i32: return load<std::int32_t>(p, swap);
    case Scalar::u32: return load<std::uint32_t>(p, swap);
    case Scalar::f32:
    case Scalar::f64: break;
  }
  return 0;
}

// What a property is used for.
enum class Role : std::uint8_t {
  skip, x, y, z, face_list, strip_list,
  vertex_attribute,  // a channel of a vertex attribute: Property::slot
  face_texcoord,     // the face list `texcoord`
};

/// The ScalarType a PLY type is kept as (the same order).
inline ScalarType to_scalar_type(Scalar s) {
  static_assert(static_cast<int>(Scalar::f64) == static_cast<int>(ScalarType::float64));
  return static_cast<ScalarType>(static_cast<std::uint8_t>(s));
}

struct Property {
  std::string name;
  bool is_list = false;
  Scalar type = Scalar::f32;        // the value type, or the list's item type
  Scalar count_type = Scalar::u8;   // lists only
  Role role = Role::skip;
  std::uint32_t slot = 0;  // vertex_attribute: where in the row of attribute values
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;           // of its header line
  std::size_t fixed_size = 0;     // bytes per item when it has no list (binary)
  bool has_list = false;
  std::size_t body_offset = 0;    // where its first item starts (binary)
};

enum class Encoding { ascii, binary_little_endian, binary_big_endian };

// Collects the triangles of one face-like element and checks their indices.
class TriangleSink {
public:
  TriangleSink(std::vector<Triangle>& triangles, std::uint64_t vertex_count)
      : triangles_(triangles), vertex_count_(vertex_count) {}

  // Returns an error message, or empty if the index is fine.
  bool valid(std::int64_t index) const {
    return index >= 0 && static_cast<std::uint64_t>(index) < vertex_count_;
  }
  std::string range_message(std::int64_t index) const {
    return fmt::format("vertex index {} is out of range: the file has {} vertices (counting "
                       "from 0)",
                       index,
                       vertex_count_);
  }
  void push(const Triangle& t) { triangles_.push_back(t); }

  // Triangle strips: triangle k of a strip s is (s[k], s[k+1], s[k+2]) for
  // even k and (s[k+1], s[k], s[k+2]) for odd k, which keeps the orientation
  // consistent; -1 starts a new strip. Triangles with a repeated vertex are
  // the joints of stitched strips and are dropped.
  void strip_restart() {
    strip_length_ = 0;
  }
  void strip_push(std::uint32_t v) {
    if (strip_length_ >= 2) {
      const std::size_t k = strip_length_ - 2;
      const std::uint32_t a = strip_[0];
      const std::uint32_t b = strip_[1];
      if (a != b && b != v && a != v) {
        push(k % 2 == 0 ? Triangle{a, b, v} : Triangle{b, a, v});
      }
      strip_[0] = b;
      strip_[1] = v;
    } else {
      strip_[strip_length_] = v;
    }
    ++strip_length_;
  }

private:
  std::vector<Triangle>& triangles_;
  std::uint64_t vertex_count_;
  std::array<std::uint32_t, 2> strip_{};
  std::size_t strip_length_ = 0;
};

}  // namespace delmesh::io_detail::ply
