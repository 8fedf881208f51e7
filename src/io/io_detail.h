#pragma once
// Private to src/io: error helpers, the text scanner shared by the text
// readers, the buffered writer shared by the writers, and the per-format entry
// points that mesh_io.cpp dispatches to.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fast_float/fast_float.h>

#include "delmesh/core/errors.h"
#include "delmesh/core/halfedge_mesh.h"
#include "delmesh/io/mesh_io.h"

namespace delmesh::io_detail {

// ---------------------------------------------------------------------------
// Error messages

/// `s` shortened to 24 characters, with non-printable bytes as \xNN, in quotes,
/// so that a message stays one readable line whatever the file holds.
std::string quote(std::string_view s);

/// "<file>: <what>"
[[noreturn]] void throw_file_error(const std::string& name, std::string_view what);
/// "<file>:<line>: <what>"
[[noreturn]] void throw_line_error(const std::string& name, std::size_t line,
                                   std::string_view what);
/// "<file>: element <kind> <index>: <what>"
[[noreturn]] void throw_element_error(const std::string& name, std::string_view kind,
                                      std::uint64_t index, std::string_view what);

/// Throws "empty mesh" unless the mesh has faces.
void require_faces(const std::string& name, const IndexedMesh& mesh);

/// `data` without a leading UTF-8 byte order mark, which is not content.
inline std::string_view without_bom(std::string_view data) {
  return data.substr(0, 3) == "\xEF\xBB\xBF" ? data.substr(3) : data;
}

/// True for the bytes that separate tokens on a line (not '\n').
inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }

/// True when `text` is a number written in digits (1e400), not inf or nan:
/// read as a double and infinite, it is beyond the doubles' range rather
/// than a non-finite value the file holds.
inline bool written_in_digits(std::string_view text) {
  if (text.starts_with('-') || text.starts_with('+')) text.remove_prefix(1);
  return !text.empty() && ((text[0] >= '0' && text[0] <= '9') || text[0] == '.');
}

/// "non-finite", or for a number in digits "out-of-range (beyond double)":
/// the words before "coordinate 'TEXT'" in a reader's message.
inline const char* nonfinite_words(std::string_view text) {
  return written_in_digits(text) ? "out-of-range (beyond double)" : "non-finite";
}

// ---------------------------------------------------------------------------
// Text scanning

/// A cursor over a text file in memory that knows its line number. Numbers
/// are parsed in place (fast_float for doubles, std::from_chars for
/// integers); no per-line strings are made. Every method advances or fails, so
/// loops over it terminate.
class TextScanner {
public:
  TextScanner(std::string_view data, const std::string& name)
      : p_(without_bom(data).data()), end_(data.data() + data.size()), name_(name) {}

  bool at_end() const { return p_ == end_; }
  /// At '\n', '#' (a comment runs to the end of the line) or the end.
  bool at_eol() const { return p_ == end_ || *p_ == '\n' || *p_ == '#'; }
  std::size_t line() const { return line_; }
  const char* pos() const { return p_; }
  const std::string& name() const { return name_; }

  void skip_blanks() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
  }
  /// Skips the rest of the line, including its '\n'.
  void next_line() {
    const void* nl = p_ == end_ ? nullptr : std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
    if (nl == nullptr) {
      p_ = end_;
    } else {
      p_ = static_cast<const char*>(nl) + 1;
      ++line_;
    }
  }
  /// Skips blanks, comments and newlines: to the next token of the file.
  void skip_space_and_comments() {
    while (p_ != end_) {
      const char c = *p_;
      if (is_blank(c)) {
        ++p_;
      } else if (c == '\n') {
        ++p_;
        ++line_;
      } else if (c == '#') {
        next_line();
      } else {
        break;
      }
    }
  }
  /// Skips blanks and newlines (no comments: for PLY bodies).
  void skip_space() {
    while (p_ != end_ && is_space(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  /// Skips blank and comment lines; stops at the first byte of a line with
  /// content (after its leading blanks), or at the end.
  void skip_empty_lines() {
    for (;;) {
      skip_blanks();
      if (p_ == end_ || !at_eol()) return;
      next_line();
    }
  }

  /// The run of non-blank bytes at the cursor (empty at the end of a line).
  /// Control bytes fail: they mean binary data, not text.
  std::string_view token() {
    const char* start = p_;
    while (p_ != end_ && !is_space(*p_)) {
      const auto u = static_cast<unsigned char>(*p_);
      if (u < 0x20 || u == 0x7f) fail_control_byte(u);
      ++p_;
    }
    return {start, static_cast<std::size_t>(p_ - start)};
  }
  /// The token at the cursor without consuming it (for messages).
  std::string_view peek_token() const {
    const char* q = p_;
    while (q != end_ && !is_space(*q)) ++q;
    return {p_, static_cast<std::size_t>(q - p_)};
  }

  /// Parses a double at the cursor (after blanks); the number must end at a
  /// blank, a newline or the end. `what` names the value for the message.
  double read_double(std::string_view what) {
    skip_blanks();
    if (at_eol()) fail_missing(what);
    const char* first = p_;
    if (*first == '+' && first + 1 != end_ && first[1] != '-' && first[1] != '+') ++first;
    double value = 0.0;
    const auto r = fast_float::from_chars(first, end_, value);
    if (r.ec != std::errc() || (r.ptr != end_ && !is_space(*r.ptr) && *r.ptr != '#'))
      fail_bad_number(what);
    p_ = r.ptr;
    return value;
  }
  /// Same for an integer.
  std::int64_t read_int(std::string_view what) {
    skip_blanks();
    if (at_eol()) fail_missing(what);
    std::int64_t value = 0;
    const char* first = p_;
    if (*first == '+' && first + 1 != end_ && first[1] != '-' && first[1] != '+') ++first;
    const auto r = std::from_chars(first, end_, value);
    if (r.ec != std::errc() || (r.ptr != end_ && !is_space(*r.ptr) && *r.ptr != '#'))
      fail_bad_number(what);
    p_ = r.ptr;
    return value;
  }
  /// Raw access for format-specific sub-token parsing (OBJ's a/b/c).
  void set_pos(const char* p) { p_ = p; }
  const char* end() const { return end_; }

  [[noreturn]] void fail(std::string_view what) const { throw_line_error(name_, line_, what); }
  [[noreturn]] void fail_missing(std::string_view what) const;
  [[noreturn]] void fail_bad_number(std::string_view what) const;
  [[noreturn]] void fail_control_byte(unsigned char byte) const;

private:
  const char* p_;
  const char* end_;
  std::size_t line_ = 1;
  const std::string& name_;
};

// ---------------------------------------------------------------------------
// Binary helpers

inline bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

/// Loads a T from unaligned bytes, swapping them if `swap`.
template <class T>
T load(const char* p, bool swap) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

/// Capacity for n positions plus room for refinement to add a quarter more
/// without a copy (see HalfedgeMesh::from_triangles); unwritten capacity
/// costs address space, not memory.
inline std::size_t with_room(std::size_t n) { return n + n / 4; }

// ---------------------------------------------------------------------------
// Writing

/// The faces a writer writes: a triangle list, or a mesh's faces read in
/// place, so that writing a mesh needs no copy of its face list (peak memory).
class FaceList {
public:
  FaceList(std::span<const Triangle> list) : list_(list), size_(list.size()) {}  // NOLINT: implicit
  explicit FaceList(const HalfedgeMesh& mesh) : mesh_(&mesh), size_(mesh.num_faces()) {}
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] Triangle operator[](std::size_t f) const {
    if (mesh_ == nullptr) return list_[f];
    const auto v = mesh_->face_vertices(Face(static_cast<std::uint32_t>(f)));
    return {v[0].idx(), v[1].idx(), v[2].idx()};
  }

private:
  std::span<const Triangle> list_;
  const HalfedgeMesh* mesh_ = nullptr;
  std::size_t size_ = 0;
};

/// Receives the writer's chunks.
class ByteSink {
public:
  virtual ~ByteSink() = default;
  virtual void write(const char* data, std::size_t size) = 0;
};

/// Buffers output in 1 MiB chunks and formats numbers into it: shortest
/// round-trip text for floating point, little-endian bytes for binary.
class BufferedWriter {
public:
  explicit BufferedWriter(ByteSink& sink) : sink_(sink), buffer_(new char[capacity]) {}
  ~BufferedWriter() = default;
  BufferedWriter(const BufferedWriter&) = delete;
  BufferedWriter& operator=(const BufferedWriter&) = delete;

  void put(char c) {
    if (used_ == capacity) flush();
    buffer_[used_++] = c;
  }
  void write(std::string_view s) {
    if (s.size() > capacity - used_) {
      flush();
      if (s.size() > capacity) {
        sink_.write(s.data(), s.size());
        return;
      }
    }
    std::memcpy(buffer_.get() + used_, s.data(), s.size());
    used_ += s.size();
  }
  /// Shortest form that reads back to the same value (std::to_chars).
  template <class T>
  void number(T value) {
    reserve(max_number_chars);
    char* begin = buffer_.get() + used_;
    const auto r = std::to_chars(begin, begin + max_number_chars, value);
    used_ += static_cast<std::size_t>(r.ptr - begin);
  }
  /// "a b c\n": a vertex's coordinates or a triangle's indices in text formats.
  template <class T>
  void line3(T a, T b, T c) {
    number(a);
    put(' ');
    number(b);
    put(' ');
    number(c);
    put('\n');
  }
  /// The bytes of `value`, little endian.
  template <class T>
  void little_endian(T value) {
    reserve(sizeof(T));
    const T stored = load<T>(reinterpret_cast<const char*>(&value), !host_is_little_endian());
    std::memcpy(buffer_.get() + used_, &stored, sizeof(T));
    used_ += sizeof(T);
  }
  void flush() {
    if (used_ > 0) sink_.write(buffer_.get(), used_);
    used_ = 0;
  }

private:
  static constexpr std::size_t capacity = std::size_t{1} << 18;  // 256 KiB: bigger is no faster
  static constexpr std::size_t max_number_chars = 32;
  void reserve(std::size_t n) {
    if (capacity - used_ < n) flush();
  }
  ByteSink& sink_;
  std::unique_ptr<char[]> buffer_;  // not zero-filled: it is written before it is read
  std::size_t used_ = 0;
};

/// For writers of float formats: a warning if rounding any of `positions`
/// to float changes it (empty if none does). `format` names the format.
/// \throws InputError if a coordinate is outside the float range.
std::string float_rounding_warning(std::span<const Vec3> positions, std::string_view format);

// ---------------------------------------------------------------------------
// Per-format entry points (one .cpp each).

ReadResult read_obj(std::string_view data, const std::string& name, const ReadOptions& options);
ReadResult read_off(std::string_view data, const std::string& name, const ReadOptions& options);
ReadResult read_ply(std::string_view data, const std::string& name, const ReadOptions& options);
ReadResult read_stl(std::string_view data, const std::string& name);

// ---------------------------------------------------------------------------
// Polygons (ReadOptions::polygons)

/// Why a face of `n` vertices cannot be stored after `triangles` triangles
/// (PolygonFan holds 32-bit values), or empty when it can (always for a
/// triangle, which has no PolygonFan).
std::string fan_limit_problem(std::size_t triangles, std::size_t n);

/// Appends the fan of a face's corner values `c` (3 or more: vertices, or
/// the corners' table entries), (c0, c[k], c[k+1]) for k = 1 .. n-2, to
/// `out`: every per-face array of a polygon follows its fan this way.
inline void push_fan(std::span<const std::uint32_t> c,
                     std::vector<std::array<std::uint32_t, 3>>& out) {
  for (std::size_t k = 1; k + 1 < c.size(); ++k) out.push_back({c[0], c[k], c[k + 1]});
}

/// Appends face `v` (3 or more vertices) to `triangles` as its fan and, when
/// it has more than 3, its PolygonFan to `polygons`.
/// \pre fan_limit_problem(triangles.size(), v.size()) is empty.
inline void push_face(std::span<const std::uint32_t> v, std::vector<Triangle>& triangles,
                      std::vector<PolygonFan>& polygons) {
  if (v.size() > 3)
    polygons.push_back(
        {static_cast<std::uint32_t>(triangles.size()), static_cast<std::uint32_t>(v.size())});
  push_fan(v, triangles);
}

// Writers may assume every triangle index is < positions.size() and that
// `attributes`, if not null, is consistent with the mesh (check_attributes:
// both checked by the dispatcher), and return their warnings.
std::vector<std::string> write_obj(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const MeshAttributes* attributes);
std::vector<std::string> write_off(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const MeshAttributes* attributes);
std::vector<std::string> write_ply(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const WriteOptions& options);
std::vector<std::string> write_stl(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles, const MeshAttributes* attributes);

// ---------------------------------------------------------------------------
// Attributes

/// Null for a null or empty set (no comments either), so that writers test
/// one pointer.
inline const MeshAttributes* nonempty(const MeshAttributes* a) {
  return a != nullptr && (!a->empty() || !a->comments.empty()) ? a : nullptr;
}

/// \throws InputError unless every vertex attribute has `vertices` rows and
/// at least one channel, every corner attribute `faces` corners that name
/// existing entries, and face_material is empty or has `faces` entries, each
/// kNoMaterial or a material.
void check_attributes(const MeshAttributes& a, std::size_t vertices, std::size_t faces);

/// The comment the PLY writer puts first; not kept twice.
inline constexpr std::string_view kOurPlyComment = "comment written by delmesh";

/// The comments of `a` other than ours.
std::size_t file_comments(const MeshAttributes& a);

/// A PLY file's header comments (MeshAttributes::comments) as `# ` comment
/// lines, for the text formats that have them (OBJ, OFF): kept for the
/// reader of the file, if not for ours. `a` may be null.
void write_comment_lines(BufferedWriter& out, const MeshAttributes* a);

/// What a writer could not store, gathered into one warning.
class DroppedAttributes {
public:
  void add(std::string what) { list_.push_back(std::move(what)); }
  void vertex(const VertexAttribute& a) { add("vertex attribute '" + a.name + "'"); }
  void corner(const CornerAttribute& a) { add("corner attribute '" + a.name + "'"); }
  /// The face materials and material library names, if any.
  void materials(const MeshAttributes& a);
  /// The PLY header comments, if any.
  void comments(const MeshAttributes& a);
  /// Everything in `a`.
  void all(const MeshAttributes& a);
  /// "<format> cannot store ...; dropped: a, b" into `warnings`, if any.
  void report(std::string_view format, std::vector<std::string>& warnings) const;

private:
  std::vector<std::string> list_;
};

/// The first vertex attribute of `kind` whose width is in [lo, hi], or null.
const VertexAttribute* find_vertex_attribute(const MeshAttributes& a, AttributeKind kind,
                                             std::size_t lo, std::size_t hi);
/// The same for corner attributes.
const CornerAttribute* find_corner_attribute(const MeshAttributes& a, AttributeKind kind,
                                             std::size_t lo, std::size_t hi);

/// True for the integer ScalarTypes.
inline bool is_integer_type(ScalarType t) {
  return t != ScalarType::float32 && t != ScalarType::float64;
}

/// The largest value of an integer type (1 for the float types): what a
/// colour of that type is divided by to give 0..1.
inline double integer_max(ScalarType t) {
  switch (t) {
    case ScalarType::int8: return 127.0;
    case ScalarType::uint8: return 255.0;
    case ScalarType::int16: return 32767.0;
    case ScalarType::uint16: return 65535.0;
    case ScalarType::int32: return 2147483647.0;
    case ScalarType::uint32: return 4294967295.0;
    case ScalarType::float32:
    case ScalarType::float64: break;
  }
  return 1.0;
}

/// `value` as a writer of type `t` stores it: rounded to the nearest integer
/// and clamped to the type's range, or rounded to float (float32; a value
/// outside the float range is clamped to it). `changed` is incremented when
/// the result differs.
double to_stored(double value, ScalarType t, std::size_t& changed);

// stl_welded_vertices among the vertices marked in `used` (one per vertex).
StlWelds stl_welds(std::span<const Vec3> positions, const std::vector<char>& used);

}  // namespace delmesh::io_detail
