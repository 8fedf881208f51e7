#include "delmesh/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "delmesh/io/atomic_file.h"
#include "io/io_detail.h"
#include "delmesh/core/growth.h"

namespace delmesh {

namespace io_detail {

std::string quote(std::string_view s) {
  constexpr std::size_t max_shown = 24;
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < max_shown; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (u < 0x20 || u >= 0x7f || u == '\'' || u == '\\') {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += static_cast<char>(u);
    }
  }
  if (s.size() > max_shown) out += "...";
  out += "'";
  return out;
}

void throw_file_error(const std::string& name, std::string_view what) {
  throw InputError(fmt::format("{}: {}", name, what));
}

void throw_line_error(const std::string& name, std::size_t line, std::string_view what) {
  throw InputError(fmt::format("{}:{}: {}", name, line, what));
}

void throw_element_error(const std::string& name, std::string_view kind, std::uint64_t index,
                         std::string_view what) {
  throw InputError(
      fmt::format("{}: element {} {}: {} (elements counting from 0)", name, kind, index, what));
}

void require_faces(const std::string& name, const IndexedMesh& mesh) {
  if (mesh.triangles.empty()) {
    throw_file_error(name, fmt::format("empty mesh: no faces ({} vertices)", mesh.positions.size()));
  }
}

void TextScanner::fail_missing(std::string_view what) const {
  if (p_ == end_) fail(fmt::format("truncated: file ends where {} was expected", what));
  fail(fmt::format("line ends where {} was expected", what));
}

void TextScanner::fail_bad_number(std::string_view what) const {
  fail(fmt::format("expected {}, found {}", what, quote(peek_token())));
}

void TextScanner::fail_control_byte(unsigned char byte) const {
  fail(fmt::format("unexpected byte 0x{:02x}: binary data in a text file?", byte));
}

std::string float_rounding_warning(std::span<const Vec3> positions, std::string_view format) {
  std::size_t changed = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = positions[i][k];
      const auto f = static_cast<float>(x);
      if (std::isfinite(x) && !std::isfinite(f)) {
        throw InputError(fmt::format("cannot write {}: coordinate {} of vertex {} is outside the "
                                     "float range",
                                     format, x, i));
      }
      if (static_cast<double>(f) != x) ++changed;
    }
  }
  if (changed == 0) return {};
  return fmt::format("{} stores single-precision coordinates; positions were rounded to float "
                     "({} coordinates changed)",
                     format, changed);
}

void check_attributes(const MeshAttributes& a, std::size_t vertices, std::size_t faces) {
  for (const VertexAttribute& v : a.vertex) {
    if (v.width() == 0 || v.values.size() != vertices * v.width())
      throw InputError(fmt::format("cannot write vertex attribute '{}': {} values for {} vertices "
                                   "of {} channels",
                                   v.name, v.values.size(), vertices, v.width()));
  }
  for (const CornerAttribute& c : a.corner) {
    if (c.width() == 0 || c.values.size() % c.width() != 0 || c.corners.size() != faces)
      throw InputError(fmt::format("cannot write corner attribute '{}': {} values of {} channels "
                                   "and {} faces' corners for {} faces",
                                   c.name, c.values.size(), c.width(), c.corners.size(), faces));
    const std::size_t n = c.entries();
    for (std::size_t f = 0; f < faces; ++f)
      for (const std::uint32_t e : c.corners[f])
        if (e >= n)
          throw InputError(fmt::format("cannot write corner attribute '{}': face {} uses entry {} "
                                       "of {}",
                                       c.name, f, e, n));
  }
  // A name is written on a line of its own (OBJ mtllib, usemtl): no line ends.
  const auto check_name = [](const std::string& name, std::string_view what) {
    if (name.find_first_of(std::string_view("\n\r\0", 3)) != std::string::npos)
      throw InputError(fmt::format("cannot write {} {}: it holds a line end or NUL byte", what,
                                   quote(name)));
  };
  // Nor a backslash at its end (blanks aside): OBJ would go on on the next line.
  const auto check_obj_name = [&](const std::string& name, std::string_view what) {
    check_name(name, what);
    const std::size_t last = name.find_last_not_of(" \t\f\v");
    if (last != std::string::npos && name[last] == '\\')
      throw InputError(fmt::format("cannot write {} {}: it ends with a backslash, which OBJ "
                                   "reads as the line going on",
                                   what, quote(name)));
  };
  for (const std::string& m : a.materials) check_obj_name(m, "material name");
  for (const std::string& m : a.material_libraries) check_obj_name(m, "material library name");
  for (const std::string& c : a.comments) check_name(c, "PLY comment");
  if (!a.face_material.empty()) {
    if (a.face_material.size() != faces)
      throw InputError(fmt::format("cannot write materials: {} face materials for {} faces",
                                   a.face_material.size(), faces));
    for (std::size_t f = 0; f < faces; ++f)
      if (a.face_material[f] != kNoMaterial && a.face_material[f] >= a.materials.size())
        throw InputError(fmt::format("cannot write materials: face {} uses material {} of {}", f,
                                     a.face_material[f], a.materials.size()));
  }
}

void DroppedAttributes::materials(const MeshAttributes& a) {
  if (!a.face_material.empty()) add(fmt::format("face materials ({} names)", a.materials.size()));
  if (!a.material_libraries.empty())
    add(fmt::format("material libraries ({})", a.material_libraries.size()));
}

void write_comment_lines(BufferedWriter& out, const MeshAttributes* a) {
  if (a == nullptr) return;
  for (const std::string& c : a->comments) {
    if (c == kOurPlyComment) continue;
    out.write("# ");
    out.write(c);
    out.put('\n');
  }
}

// Ours ("written by delmesh") is no comment of the file's.
std::size_t file_comments(const MeshAttributes& a) {
  return static_cast<std::size_t>(std::count_if(a.comments.begin(), a.comments.end(),
                                                [](const std::string& c) { return c != kOurPlyComment; }));
}

void DroppedAttributes::comments(const MeshAttributes& a) {
  if (const std::size_t n = file_comments(a); n > 0) add(fmt::format("PLY header comments ({})", n));
}

void DroppedAttributes::all(const MeshAttributes& a) {
  for (const VertexAttribute& v : a.vertex) vertex(v);
  for (const CornerAttribute& c : a.corner) corner(c);
  materials(a);
  comments(a);
}

void DroppedAttributes::report(std::string_view format, std::vector<std::string>& warnings) const {
  if (list_.empty()) return;
  warnings.push_back(fmt::format("{} cannot store these attributes; dropped: {}", format,
                                 fmt::join(list_, ", ")));
}

const VertexAttribute* find_vertex_attribute(const MeshAttributes& a, AttributeKind kind,
                                             std::size_t lo, std::size_t hi) {
  for (const VertexAttribute& v : a.vertex)
    if (v.kind == kind && v.width() >= lo && v.width() <= hi) return &v;
  return nullptr;
}

const CornerAttribute* find_corner_attribute(const MeshAttributes& a, AttributeKind kind,
                                             std::size_t lo, std::size_t hi) {
  for (const CornerAttribute& c : a.corner)
    if (c.kind == kind && c.width() >= lo && c.width() <= hi) return &c;
  return nullptr;
}

namespace {
template <class T>
double clamp_round(double value) {
  const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  if (std::isnan(value)) return 0.0;
  return std::clamp(std::nearbyint(value), lo, hi);
}
}  // namespace

double to_stored(double value, ScalarType t, std::size_t& changed) {
  double r = value;
  switch (t) {
    case ScalarType::int8: r = clamp_round<std::int8_t>(value); break;
    case ScalarType::uint8: r = clamp_round<std::uint8_t>(value); break;
    case ScalarType::int16: r = clamp_round<std::int16_t>(value); break;
    case ScalarType::uint16: r = clamp_round<std::uint16_t>(value); break;
    case ScalarType::int32: r = clamp_round<std::int32_t>(value); break;
    case ScalarType::uint32: r = clamp_round<std::uint32_t>(value); break;
    case ScalarType::float32: {
      const double m = static_cast<double>(std::numeric_limits<float>::max());
      r = std::isfinite(value) ? static_cast<double>(static_cast<float>(std::clamp(value, -m, m)))
                               : value;
      break;
    }
    case ScalarType::float64: break;
  }
  // NaN never equals itself: count it changed only when it became a number.
  if (r != value && !(std::isnan(r) && std::isnan(value))) ++changed;
  return r;
}

std::string fan_limit_problem(std::size_t triangles, std::size_t n) {
  constexpr std::size_t max = std::numeric_limits<std::uint32_t>::max();
  if (n <= 3) return {};  // not a polygon: no PolygonFan
  if (n > max || triangles > max - (n - 2))
    return fmt::format("a face of {} vertices after {} triangles is more than a polygon list can "
                       "hold (2^32 - 1 triangles)",
                       n, triangles);
  return {};
}

}  // namespace io_detail

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Reads the whole file into one string (one allocation, one read).
std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(fmt::format("{}: cannot read: is a directory", path.string()));
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) {
    const int error = errno;
    throw IoError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(error)));
  }
  std::string data;
  const auto size = std::filesystem::file_size(path, ec);
  // One byte more than the size, so that the read that meets EOF still fits
  // and the buffer is never regrown (a regrowth would copy the whole file).
  if (!ec) {
    data.reserve(static_cast<std::size_t>(size) + 1);
    detail::advise_huge_pages(data.data(), data.capacity());
  }
  // Read in chunks until EOF rather than trusting the size: files can change
  // under us, and some (pipes, /proc) report none.
  constexpr std::size_t chunk = std::size_t{1} << 20;
  for (;;) {
    const std::size_t old = data.size();
    const std::size_t want = std::max(chunk, data.capacity() - old);
    data.resize(old + want);
    const std::size_t got = std::fread(data.data() + old, 1, want, file.get());
    data.resize(old + got);
    if (got < want) break;
  }
  if (std::ferror(file.get()) != 0) {
    const int error = errno;
    throw IoError(fmt::format("{}: read failed: {}", path.string(), std::strerror(error)));
  }
  return data;
}

void check_indices(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
  const std::size_t n = positions.size();
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (const std::uint32_t v : triangles[f]) {
      if (v >= n) {
        throw InputError(fmt::format("cannot write mesh: triangle {} uses vertex {}, but there "
                                     "are only {} vertices",
                                     f, v, n));
      }
    }
  }
}

void check_positions(const HalfedgeMesh& mesh, std::span<const Vec3> positions,
                     const std::string& name) {
  if (positions.size() != mesh.num_vertices())
    throw InputError(fmt::format("cannot write {}: {} positions for {} vertices", name,
                                 positions.size(), mesh.num_vertices()));
}

// Before the first byte: what no reader would take back (a non-finite
// coordinate), and attributes that do not fit.
void check_before_writing(const WriteOptions& options, std::span<const Vec3> positions,
                          std::size_t faces) {
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      throw InputError(fmt::format("cannot write vertex {} (counting from 0): its coordinates "
                                   "({}, {}, {}) are not all finite",
                                   i, positions[i].x(), positions[i].y(), positions[i].z()));
  if (const MeshAttributes* a = io_detail::nonempty(options.attributes))
    io_detail::check_attributes(*a, positions.size(), faces);
}

class OstreamSink final : public io_detail::ByteSink {
public:
  explicit OstreamSink(std::ostream& out) : out_(out) {}
  void write(const char* data, std::size_t size) override {
    out_.write(data, static_cast<std::streamsize>(size));
  }

private:
  std::ostream& out_;
};

class StringSink final : public io_detail::ByteSink {
public:
  explicit StringSink(std::string& out) : out_(out) {}
  void write(const char* data, std::size_t size) override { out_.append(data, size); }

private:
  std::string& out_;
};

std::vector<std::string> write_to(io_detail::BufferedWriter& out, MeshFormat format,
                                  std::span<const Vec3> positions,
                                  io_detail::FaceList triangles,
                                  const WriteOptions& options) {
  std::vector<std::string> warnings;
  const MeshAttributes* attributes = io_detail::nonempty(options.attributes);
  switch (format) {
    case MeshFormat::obj: warnings = io_detail::write_obj(out, positions, triangles, attributes); break;
    case MeshFormat::off: warnings = io_detail::write_off(out, positions, triangles, attributes); break;
    case MeshFormat::ply: warnings = io_detail::write_ply(out, positions, triangles, options); break;
    case MeshFormat::stl: warnings = io_detail::write_stl(out, positions, triangles, attributes); break;
  }
  out.flush();
  return warnings;
}

// Classic Mac OS text ends its lines with '\r' alone, and the scanners split
// lines at '\n' only (a '\r' before it is a blank): such a file, or one that
// mixes such line ends with others, would read as longer lines ("expected a
// number, found 'v'"). A run of '\r' before a '\n' is that one line end (a
// CRLF file converted to CRLF again ends its lines "\r\r\n"); only a run
// ending elsewhere is lone, each '\r' a line end. Returns a copy with every
// lone '\r' made '\n', or nothing when there is none. Only text is
// converted: a PLY header, and its body only when the header says ascii; a
// file with NUL bytes (binary STL) never.
std::size_t end_of_cr_run(std::string_view text, std::size_t i) {
  while (i < text.size() && text[i] == '\r') ++i;
  return i;
}

bool has_lone_cr(std::string_view text) {
  for (std::size_t i = text.find('\r'); i != std::string_view::npos; i = text.find('\r', i)) {
    i = end_of_cr_run(text, i);
    if (i == text.size() || text[i] != '\n') return true;
  }
  return false;
}

std::string lone_cr_to_lf(std::string_view text) {
  std::string copy(text);
  for (std::size_t i = copy.find('\r'); i != std::string::npos; i = copy.find('\r', i)) {
    const std::size_t run = i;
    i = end_of_cr_run(copy, i);
    if (i == copy.size() || copy[i] != '\n') std::fill(copy.begin() + run, copy.begin() + i, '\n');
  }
  return copy;
}

// The length of the line end at `at`: '\n', a run of '\r' and the '\n' after
// it, or one lone '\r'.
std::size_t line_end_size(std::string_view text, std::size_t at) {
  const std::size_t run = end_of_cr_run(text, at);
  if (run < text.size() && text[run] == '\n') return run + 1 - at;
  return run > at ? 1 : 0;
}

std::optional<std::string> with_lf_line_ends(std::string_view data, MeshFormat format) {
  if (format != MeshFormat::ply) {
    if (!has_lone_cr(data) || data.find('\0') != std::string_view::npos) return std::nullopt;
    return lone_cr_to_lf(data);
  }
  const std::string_view body = io_detail::without_bom(data);
  if (body.substr(0, 3) != "ply") return std::nullopt;
  // The header is read line by line, as the reader reads it: a comment that
  // says "format ascii" or "end_header" must not make a binary body text.
  // It ends at the line end after "end_header", in the style of the first
  // line: one that ends with '\n' ("\r\r\n" as well) runs to the first '\n',
  // a lone '\r' is one byte: a binary body may start with either.
  std::optional<bool> lf_style;
  std::optional<std::size_t> end;
  bool ascii = false, binary = false;
  for (std::size_t at = 0; at < body.size();) {
    std::size_t stop = body.find_first_of("\r\n", at);
    if (stop == std::string_view::npos) stop = body.size();
    if (!lf_style) lf_style = body.substr(stop, line_end_size(body, stop)).ends_with('\n');
    std::string_view line = body.substr(at, stop - at);
    // Blanks as the reader has them ('\f' and '\v' too).
    while (!line.empty() && io_detail::is_blank(line.back())) line.remove_suffix(1);
    while (!line.empty() && io_detail::is_blank(line.front())) line.remove_prefix(1);
    if (line == "end_header") {
      end = stop;
      break;
    }
    if (line.substr(0, 6) == "format" && line.size() > 6 && io_detail::is_blank(line[6])) {
      std::string_view value = line.substr(6);
      while (!value.empty() && io_detail::is_blank(value.front())) value.remove_prefix(1);
      ascii = value.substr(0, 5) == "ascii" && (value.size() == 5 || io_detail::is_blank(value[5]));
      binary = !ascii;
    }
    at = stop + std::max<std::size_t>(line_end_size(body, stop), 1);
  }
  // No end_header (the reader will say so): a binary body is never touched.
  if (!end) return !binary && has_lone_cr(body) ? std::optional(lone_cr_to_lf(body)) : std::nullopt;
  const std::size_t header_size =
      *end + (*lf_style ? line_end_size(body, *end) : std::min<std::size_t>(body.size() - *end, 1));
  const std::string_view header = body.substr(0, header_size);
  const std::string_view rest = body.substr(header_size);
  const bool header_cr = has_lone_cr(header), body_cr = ascii && has_lone_cr(rest);
  if (!header_cr && !body_cr) return std::nullopt;
  std::string copy = lone_cr_to_lf(header);
  copy += body_cr ? lone_cr_to_lf(rest) : std::string(rest);
  return copy;
}

// The writing itself, after the caller's checks.
std::vector<std::string> write_to_stream(std::ostream& stream, MeshFormat format,
                                         std::span<const Vec3> positions,
                                         io_detail::FaceList triangles,
                                         const WriteOptions& options) {
  OstreamSink sink(stream);
  io_detail::BufferedWriter out(sink);
  return write_to(out, format, positions, triangles, options);
}

}  // namespace

MeshFormat format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  throw InputError(fmt::format("{}: unknown mesh format {}: expected .obj, .off, .ply or .stl",
                               path.string(), ext.empty() ? "(no extension)" : "'" + ext + "'"));
}

const char* to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return "obj";
    case MeshFormat::off: return "off";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
  }
  return "unknown";
}

ReadResult read_mesh_from_memory(std::string_view data, MeshFormat format,
                                 const std::string& name, const ReadOptions& options) {
  if (data.empty()) io_detail::throw_file_error(name, "empty file");
  if (const std::optional<std::string> converted = with_lf_line_ends(data, format))
    return read_mesh_from_memory(*converted, format, name, options);
  ReadResult result;
  switch (format) {
    case MeshFormat::obj: result = io_detail::read_obj(data, name, options); break;
    case MeshFormat::off: result = io_detail::read_off(data, name, options); break;
    case MeshFormat::ply: result = io_detail::read_ply(data, name, options); break;
    case MeshFormat::stl: result = io_detail::read_stl(data, name); break;  // triangles only
  }
  result.format = format;
  io_detail::require_faces(name, result.mesh);
  return result;
}

ReadResult read_mesh(const std::filesystem::path& path, const ReadOptions& options) {
  const MeshFormat format = format_from_path(path);
  ReadResult result;
  {
    const std::string data = read_whole_file(path);  // freed before returning
    result = read_mesh_from_memory(data, format, path.string(), options);
  }
  return result;
}

std::vector<std::string> write_mesh(std::ostream& stream, MeshFormat format,
                                    std::span<const Vec3> positions,
                                    std::span<const Triangle> triangles,
                                    const WriteOptions& options) {
  check_indices(positions, triangles);
  check_before_writing(options, positions, triangles.size());
  return write_to_stream(stream, format, positions, triangles, options);
}

std::vector<std::string> write_mesh(std::ostream& stream, MeshFormat format,
                                    const HalfedgeMesh& mesh, std::span<const Vec3> positions,
                                    const WriteOptions& options) {
  check_positions(mesh, positions, "a stream");
  check_before_writing(options, positions, mesh.num_faces());
  return write_to_stream(stream, format, positions, io_detail::FaceList(mesh), options);
}

std::vector<std::string> write_mesh(const std::filesystem::path& path,
                                    std::span<const Vec3> positions,
                                    std::span<const Triangle> triangles,
                                    const WriteOptions& options) {
  const MeshFormat format = format_from_path(path);
  check_indices(positions, triangles);  // before the target is touched
  check_before_writing(options, positions, triangles.size());
  std::vector<std::string> warnings;
  write_file_atomically(path,
                        [&](std::ostream& stream) {
                          warnings = write_to_stream(stream, format, positions, triangles, options);
                        },
                        {.force = options.force});
  return warnings;
}

std::vector<std::string> write_mesh(const std::filesystem::path& path, const HalfedgeMesh& mesh,
                                    std::span<const Vec3> positions,
                                    const WriteOptions& options) {
  const MeshFormat format = format_from_path(path);
  check_positions(mesh, positions, path.string());
  check_before_writing(options, positions, mesh.num_faces());
  std::vector<std::string> warnings;
  write_file_atomically(path,
                        [&](std::ostream& stream) {
                          warnings = write_to_stream(stream, format, positions,
                                                     io_detail::FaceList(mesh), options);
                        },
                        {.force = options.force});
  return warnings;
}

std::string describe_attributes(const MeshAttributes& a) {
  std::vector<std::string> list;
  for (const VertexAttribute& v : a.vertex) list.push_back("vertex attribute '" + v.name + "'");
  for (const CornerAttribute& c : a.corner) list.push_back("corner attribute '" + c.name + "'");
  if (!a.face_material.empty()) list.push_back(fmt::format("face materials ({} names)", a.materials.size()));
  if (!a.material_libraries.empty())
    list.push_back(fmt::format("material libraries ({})", a.material_libraries.size()));
  if (const std::size_t n = io_detail::file_comments(a); n > 0)
    list.push_back(fmt::format("PLY header comments ({})", n));
  return fmt::format("{}", fmt::join(list, ", "));
}

StlWelds stl_welded_vertices(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
  check_indices(positions, triangles);
  std::vector<char> used(positions.size(), 0);
  for (const Triangle& t : triangles)
    for (const std::uint32_t v : t) used[v] = 1;
  return io_detail::stl_welds(positions, used);
}

std::string write_mesh_to_memory(MeshFormat format, std::span<const Vec3> positions,
                                 std::span<const Triangle> triangles,
                                 const WriteOptions& options) {
  check_indices(positions, triangles);
  check_before_writing(options, positions, triangles.size());
  std::string result;
  StringSink sink(result);
  io_detail::BufferedWriter out(sink);
  write_to(out, format, positions, triangles, options);
  return result;
}

}  // namespace delmesh
