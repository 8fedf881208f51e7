// Stanford PLY: ascii, binary_little_endian and binary_big_endian. Positions
// come from the x, y, z properties of `vertex` (any scalar type); triangles
// from the `vertex_indices` (or `vertex_index`) list of `face`, and from the
// `vertex_indices` list of `tristrips` (-1 restarts a strip). Every other
// scalar vertex property is an attribute (normals, colours and texture
// coordinates grouped by their names), and so is the face list `texcoord`;
// every other property and element is skipped, with a warning.
//
// Binary bodies are read in two passes: the first walks the layout the header
// describes (list counts included) and checks that it ends exactly where the
// file ends, so a wrong count is reported as such; the second decodes.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>

#include "io/io_detail.h"
#include "io/ply_types.h"
#include "delmesh/core/growth.h"

namespace delmesh::io_detail {

namespace {

using namespace ply;  // the reader's own types (ply_types.h)

class PlyReader {
public:
  PlyReader(std::string_view data, const std::string& name, const ReadOptions& options)
      : data_(without_bom(data)), name_(name), in_(data_, name), polygons_(options.polygons) {}

  ReadResult read() {
    read_header();
    assign_roles();
    if (encoding_ == Encoding::ascii) {
      read_ascii_body();
    } else {
      check_binary_layout();
      read_binary_body();
    }
    finish_attributes();
    return std::move(result_);
  }

private:
  // --- header -----------------------------------------------------------

  void read_header() {
    if (data_.size() < 3 || data_.substr(0, 3) != "ply") {
      throw_file_error(name_, "not a PLY file: it does not start with 'ply'");
    }
    in_.skip_blanks();
    if (in_.token() != "ply") in_.fail("not a PLY file: the first line is not 'ply'");
    in_.skip_blanks();
    if (!in_.at_eol() || in_.at_end()) in_.fail("not a PLY file: the first line is not 'ply'");
    in_.next_line();
    bool has_format = false;
    for (;;) {
      if (in_.at_end()) in_.fail("truncated header: the file ends before 'end_header'");
      in_.skip_blanks();
      const std::string_view key = in_.token();
      if (key.empty()) {
        // A blank header line is harmless.
      } else if (key == "comment" || key == "obj_info") {
        // Kept whole, to the line's end (the writer gives them back).
        const char* from = in_.pos() - key.size();
        in_.next_line();
        std::string_view line(from, static_cast<std::size_t>(in_.pos() - from));
        while (!line.empty() && (line.back() == '\n' || line.back() == '\r' ||
                                 line.back() == ' ' || line.back() == '\t'))
          line.remove_suffix(1);
        // One no writer could give back (a NUL byte) is left out, and said.
        if (line.find('\0') != std::string_view::npos) {
          result_.warnings.push_back(fmt::format(
              "{}: skipped a header comment holding a NUL byte (line {})", name_, in_.line() - 1));
          continue;
        }
        result_.attributes.comments.emplace_back(line);
        continue;
      } else if (key == "format") {
        read_format_line();
        has_format = true;
      } else if (key == "element") {
        if (!has_format) in_.fail("'element' before the 'format' line");
        read_element_line();
      } else if (key == "property") {
        if (elements_.empty()) in_.fail("'property' before any 'element'");
        read_property_line();
      } else if (key == "end_header") {
        if (!has_format) in_.fail("no 'format' line in the header");
        end_header_line();
        return;
      } else {
        in_.fail(fmt::format("unknown header keyword {}", quote(key)));
      }
      end_header_line();
    }
  }

  void end_header_line() {
    in_.skip_blanks();
    if (!in_.at_end() && *in_.pos() != '\n') {
      in_.fail(fmt::format("unexpected {} at the end of a header line", quote(in_.peek_token())));
    }
    in_.next_line();
  }

  std::string_view header_word(std::string_view what) {
    in_.skip_blanks();
    const std::string_view word = in_.token();
    if (word.empty()) in_.fail(fmt::format("header line ends where {} was expected", what));
    return word;
  }

  void read_format_line() {
    const std::string_view encoding = header_word("the format name");
    if (encoding == "ascii") {
      encoding_ = Encoding::ascii;
    } else if (encoding == "binary_little_endian") {
      encoding_ = Encoding::binary_little_endian;
    } else if (encoding == "binary_big_endian") {
      encoding_ = Encoding::binary_big_endian;
    } else {
      in_.fail(fmt::format("unknown PLY format {}", quote(encoding)));
    }
    const std::string_view version = header_word("the format version");
    if (version != "1.0" && version != "1") {
      in_.fail(fmt::format("unsupported PLY version {}", quote(version)));
    }
  }

  void read_element_line() {
    if (elements_.size() == kMaxElements)
      in_.fail(fmt::format("more than {} elements in the header: not a mesh file", kMaxElements));
    Element element;
    element.name = std::string(header_word("the element name"));
    element.line = in_.line();
    in_.skip_blanks();
    const std::string_view count = in_.peek_token();
    std::int64_t n = -1;
    const auto r = std::from_chars(count.data(), count.data() + count.size(), n);
    if (count.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size() || n < 0) {
      in_.fail(fmt::format("header parse error: element count {} of element {} is not a "
                           "non-negative integer",
                           quote(count), quote(element.name)));
    }
    (void)in_.token();
    element.count = static_cast<std::uint64_t>(n);
    if (!element_names_.insert(element.name).second) {
      in_.fail(fmt::format("element {} appears twice", quote(element.name)));
    }
    property_names_.clear();
    elements_.push_back(std::move(element));
  }

  Scalar header_type(std::string_view what) {
    const std::string_view word = header_word(what);
    const auto type = parse_scalar(word);
    if (!type) in_.fail(fmt::format("unknown property type {}", quote(word)));
    return *type;
  }

  void read_property_line() {
    if (++properties_ > kMaxProperties)
      in_.fail(fmt::format("more than {} properties in the header: not a mesh file",
                           kMaxProperties));
    Property property;
    in_.skip_blanks();
    if (in_.peek_token() == "list") {
      (void)in_.token();
      property.is_list = true;
      property.count_type = header_type("the list count type");
      property.type = header_type("the list item type");
      if (!is_integer(property.count_type)) {
        in_.fail(fmt::format("list count type must be an integer type"));
      }
    } else {
      property.type = header_type("the property type");
    }
    property.name = std::string(header_word("the property name"));
    Element& element = elements_.back();
    if (!property_names_.insert(property.name).second) {
      in_.fail(fmt::format("property {} appears twice in element {}", quote(property.name),
                           quote(element.name)));
    }
    element.properties.push_back(std::move(property));
  }

  // Decides what each property is for, and checks that the mesh is there.
  void assign_roles() {
    std::vector<std::string> skipped;
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      Element& element = elements_[e];
      bool used = false;
      for (Property& p : element.properties) {
        if (element.name == "vertex" && !p.is_list && (p.name == "x" || p.name == "y" || p.name == "z")) {
          p.role = p.name == "x" ? Role::x : p.name == "y" ? Role::y : Role::z;
          used = true;
        } else if (element.name == "face" && p.is_list &&
                   (p.name == "vertex_indices" || p.name == "vertex_index") && face_list_ == nullptr) {
          p.role = Role::face_list;
          face_list_ = &p;
          used = true;
        } else if (element.name == "tristrips" && p.is_list && p.name == "vertex_indices") {
          p.role = Role::strip_list;
          used = true;
        } else if (element.name == "vertex" && !p.is_list) {
          p.role = Role::vertex_attribute;  // grouped below
        } else if (element.name == "face" && p.is_list && p.name == "texcoord" &&
                   face_texcoord_ == nullptr) {
          p.role = Role::face_texcoord;
          face_texcoord_ = &p;
        } else if (element.name == "vertex" || element.name == "face") {
          skipped.push_back(element.name + "." + p.name);
        }
        if (p.role == Role::face_list || p.role == Role::strip_list) {
          if (!is_integer(p.type)) {
            throw_line_error(name_, element.line,
                             fmt::format("{} of element {} must have an integer item type",
                                         p.name, element.name));
          }
        }
      }
      element.has_list = std::any_of(element.properties.begin(), element.properties.end(),
                                     [](const Property& p) { return p.is_list; });
      for (const Property& p : element.properties) {
        if (!p.is_list) element.fixed_size += size_of(p.type);
      }
      if (element.name == "vertex") {
        vertex_element_ = e;
        group_vertex_attributes(element);
        for (const Role r : {Role::x, Role::y, Role::z}) {
          if (std::none_of(element.properties.begin(), element.properties.end(),
                           [r](const Property& p) { return p.role == r; })) {
            throw_line_error(name_, element.line, "element vertex lacks an x, y or z property");
          }
        }
      } else if (element.name == "face" && element.count > 0 && !used) {
        throw_line_error(name_, element.line,
                         "element face has no 'vertex_indices' or 'vertex_index' list");
      } else if (!used && element.name != "face") {
        skipped.push_back("element " + element.name);
      }
    }
    if (!vertex_element_) throw_file_error(name_, "no vertex element in the PLY header");
    vertex_count_ = elements_[*vertex_element_].count;
    if (vertex_count_ > std::numeric_limits<std::uint32_t>::max()) {
      throw_line_error(name_, elements_[*vertex_element_].line,
                       fmt::format("vertex count {} is too large", vertex_count_));
    }
    if (!skipped.empty()) {
      // One readable line, also for a header of thousands of properties.
      constexpr std::size_t kNamed = 16;
      std::string list;
      for (std::size_t i = 0; i < std::min(skipped.size(), kNamed); ++i)
        list += (list.empty() ? "" : ", ") + skipped[i];
      if (skipped.size() > kNamed) list += fmt::format(" and {} more", skipped.size() - kNamed);
      result_.warnings.push_back(fmt::format("{}: skipped PLY data: {}", name_, list));
    }
  }

  // Makes the vertex attributes: the names of each group below, when all are
  // there with one type, are one attribute; every other scalar property is a
  // generic attribute of its own. Channels are in the group's order.
  void group_vertex_attributes(Element& element) {
    struct Group {
      const char* name;
      AttributeKind kind;
      std::array<const char*, 4> channels;  // the last one optional, or null
      std::size_t required;
    };
    static constexpr std::array<Group, 8> groups = {{
        {"normal", AttributeKind::normal, {"nx", "ny", "nz", nullptr}, 3},
        {"color", AttributeKind::color, {"red", "green", "blue", "alpha"}, 3},
        {"color", AttributeKind::color, {"r", "g", "b", "a"}, 3},
        {"color", AttributeKind::color,
         {"diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"}, 3},
        {"texcoord", AttributeKind::texcoord, {"u", "v", nullptr, nullptr}, 2},
        {"texcoord", AttributeKind::texcoord, {"s", "t", nullptr, nullptr}, 2},
        {"texcoord", AttributeKind::texcoord, {"texture_u", "texture_v", nullptr, nullptr}, 2},
        {"texcoord", AttributeKind::texcoord, {"texcoord_u", "texcoord_v", nullptr, nullptr}, 2},
    }};
    const auto find = [&](const char* name) -> Property* {
      for (Property& p : element.properties)
        if (p.role == Role::vertex_attribute && !p.is_list && p.name == name &&
            p.slot == kUnassigned)
          return &p;
      return nullptr;
    };
    for (Property& p : element.properties) p.slot = kUnassigned;
    std::vector<VertexAttribute>& out = result_.attributes.vertex;
    const auto add = [&](std::string name, AttributeKind kind, std::span<Property* const> props) {
      VertexAttribute a;
      a.name = std::move(name);
      a.kind = kind;
      a.type = to_scalar_type(props[0]->type);
      for (Property* p : props) {
        a.channels.push_back(p->name);
        p->slot = static_cast<std::uint32_t>(row_.size());
        row_.push_back(0.0);
      }
      offsets_.push_back(static_cast<std::uint32_t>(row_.size() - props.size()));
      out.push_back(std::move(a));
    };
    for (const Group& g : groups) {
      if (std::any_of(out.begin(), out.end(),
                      [&](const VertexAttribute& a) { return a.name == g.name; }))
        continue;  // one of each: a second set of names stays generic
      std::array<Property*, 4> props{};
      std::size_t n = 0;
      for (; n < g.channels.size() && g.channels[n] != nullptr; ++n) {
        props[n] = find(g.channels[n]);
        if (props[n] == nullptr || props[n]->type != props[0]->type) break;
      }
      if (n < g.required) continue;
      add(g.name, g.kind, std::span<Property* const>(props.data(), n));
    }
    for (Property& p : element.properties) {
      if (p.role != Role::vertex_attribute || p.slot != kUnassigned) continue;
      Property* one = &p;
      add(p.name, AttributeKind::generic, std::span<Property* const>(&one, 1));
    }
    // With the positions' room: make carries the values in place (carry.cpp).
    for (VertexAttribute& a : out)
      a.values.reserve(a.width() * with_room(static_cast<std::size_t>(std::min<std::uint64_t>(
                                       element.count, body_size() / 4 + 1))));
  }

  // After vertex i's properties: its attribute values from the row.
  void push_vertex_attributes() {
    std::vector<VertexAttribute>& attributes = result_.attributes.vertex;
    for (std::size_t a = 0; a < attributes.size(); ++a) {
      const double* first = row_.data() + offsets_[a];
      attributes[a].values.insert(attributes[a].values.end(), first, first + attributes[a].width());
    }
  }

  // A non-finite value spoils its attribute only, not the mesh (exporters
  // write NaN normals for isolated or degenerate vertices): the attribute is
  // dropped with a warning (finish_attributes), the first such value named.
  // `read` is the value as written, before rounding to the declared type
  // (the same as v in binary files); `text` its characters in an ascii file.
  void check_attribute_value(const Element& element, std::uint64_t i, const Property& p, double v,
                             double read, std::string_view text = {}) {
    if (!std::isfinite(v)) {
      const std::uint32_t key = p.role == Role::face_texcoord ? kUnassigned : p.slot;
      if (!nonfinite_.contains(key))
        nonfinite_[key] =
            std::isfinite(read)
                ? fmt::format("{} {} (counting from 0) has the value {}, beyond the range of "
                              "its type float, in property {}",
                              element.name, i, read, p.name)
            : written_in_digits(text)
                ? fmt::format("{} {} (counting from 0) has the value {}, beyond the range of "
                              "the doubles, in property {}",
                              element.name, i, quote(text), p.name)
                : fmt::format("{} {} (counting from 0) has the non-finite value {} in property {}",
                              element.name, i, v, p.name);
      return;
    }
    // Only an ascii file can hold an integer its type cannot (binary ones
    // cannot): kept, it would come back clamped on writing.
    const auto [lo, hi] = integer_range(p.type);
    if (v < lo || v > hi)
      throw_element_error(name_, element.name, i,
                          fmt::format("value {} of property {} is outside its type's range [{}, {}]",
                                      v, p.name, lo, hi));
  }

  static std::pair<double, double> integer_range(Scalar t) {
    switch (t) {
      case Scalar::i8: return {-128.0, 127.0};
      case Scalar::u8: return {0.0, 255.0};
      case Scalar::i16: return {-32768.0, 32767.0};
      case Scalar::u16: return {0.0, 65535.0};
      case Scalar::i32: return {-2147483648.0, 2147483647.0};
      case Scalar::u32: return {0.0, 4294967295.0};
      case Scalar::f32:
      case Scalar::f64: break;
    }
    return {-HUGE_VAL, HUGE_VAL};
  }

  [[noreturn]] void bad_texcoord_count(const Element& element, std::uint64_t i, std::int64_t n) {
    throw_element_error(name_, element.name, i,
                        fmt::format("texcoord list of {} values: a triangle's texcoord needs 6 "
                                    "(u v per corner)",
                                    n));
  }

  // True for the element whose items carry the face texcoord list.
  static bool has_face_texcoord(const Element& element) {
    return std::any_of(element.properties.begin(), element.properties.end(),
                       [](const Property& p) { return p.role == Role::face_texcoord; });
  }

  // After face i: its texcoord entries (one per corner, from `first`) to its
  // fan triangles, as its vertices. A polygon of n vertices has 2n values.
  void face_texcoord_corners(const Element& element, std::uint64_t i, std::size_t first) {
    const std::size_t values = texcoord_values_.size() - first;
    if (values != 2 * face_size_) {
      if (face_size_ == 3) bad_texcoord_count(element, i, static_cast<std::int64_t>(values));
      throw_element_error(name_, element.name, i,
                          fmt::format("texcoord list of {} values: a face of {} vertices needs "
                                      "{} (u v per corner)",
                                      values, face_size_, 2 * face_size_));
    }
    face_.clear();
    for (std::size_t k = 0; k < face_size_; ++k)
      face_.push_back(static_cast<std::uint32_t>(first / 2 + k));
    push_fan(face_, texcoord_corners_);
    ++texcoord_faces_;
  }

  // The face texcoords read, as a corner attribute (face f of a triangle
  // file: entries 3f+k).
  void finish_attributes() {
    std::vector<VertexAttribute>& vertex = result_.attributes.vertex;
    std::vector<VertexAttribute> kept;
    for (std::size_t a = 0; a < vertex.size(); ++a) {
      const auto bad = std::find_if(nonfinite_.begin(), nonfinite_.end(), [&](const auto& entry) {
        return entry.first >= offsets_[a] && entry.first < offsets_[a] + vertex[a].width();
      });
      if (bad == nonfinite_.end()) {
        kept.push_back(std::move(vertex[a]));
      } else {
        result_.warnings.push_back(fmt::format("{}: dropped vertex attribute '{}': {}", name_,
                                               vertex[a].name, bad->second));
      }
    }
    vertex = std::move(kept);
    if (face_texcoord_ == nullptr) return;
    if (const auto bad = nonfinite_.find(kUnassigned); bad != nonfinite_.end()) {
      result_.warnings.push_back(
          fmt::format("{}: dropped face texcoord: {}", name_, bad->second));
      return;
    }
    if (texcoord_corners_.size() != result_.mesh.triangles.size()) {
      result_.warnings.push_back(fmt::format(
          "{}: dropped face texcoord: {} faces have one but the file gives {} triangles "
          "(tristrips have none)",
          name_, texcoord_faces_, result_.mesh.triangles.size()));
      return;
    }
    CornerAttribute c;
    c.name = "texcoord";
    c.kind = AttributeKind::texcoord;
    c.channels = {"u", "v"};
    c.type = to_scalar_type(face_texcoord_->type);
    c.values = std::move(texcoord_values_);
    c.corners = std::move(texcoord_corners_);
    result_.attributes.corner.push_back(std::move(c));
  }

  // --- ascii --------------------------------------------------------------

  void read_ascii_body() {
    const auto remaining = static_cast<std::size_t>(in_.end() - in_.pos());
    reserve(remaining / 6, remaining / 8);
    std::array<double, 3> xyz{};
    for (const Element& element : elements_) {
      TriangleSink sink(result_.mesh.triangles, vertex_count_);
      const bool is_vertex = element.name == "vertex";
      const bool texcoords = has_face_texcoord(element);
      if (element.properties.empty()) continue;  // items without bytes: nothing to read
      for (std::uint64_t i = 0; i < element.count; ++i) {
        const std::size_t texcoord_first = texcoord_values_.size();
        for (const Property& p : element.properties) {
          if (!p.is_list) {
            ascii_need(element, i);
            if (p.role == Role::skip) {
              (void)ascii_value(p.type, "a property value");
            } else if (p.role == Role::vertex_attribute) {
              const char* start = in_.pos();  // after ascii_need's blanks
              const double read = ascii_value(p.type, "a property value");
              const double v = as_declared(p.type, read);
              check_attribute_value(element, i, p, v, read,
                                    {start, static_cast<std::size_t>(in_.pos() - start)});
              row_[p.slot] = v;
            } else {
              const char* start = in_.pos();
              const double read = in_.read_double("a coordinate");
              // The declared type decides, as in binary files.
              const double v = as_declared(p.type, read);
              if (!std::isfinite(v)) {
                const std::string_view text(start, static_cast<std::size_t>(in_.pos() - start));
                in_.fail(fmt::format("{} coordinate {} in vertex {} (counting from 0)",
                                     std::isfinite(read) ? "out-of-range (beyond float)"
                                                         : nonfinite_words(text),
                                     quote(text), i));
              }
              xyz[static_cast<std::size_t>(p.role) - static_cast<std::size_t>(Role::x)] = v;
            }
            continue;
          }
          ascii_need(element, i);
          const std::int64_t n = in_.read_int("a list count");
          if (n < 0) in_.fail(fmt::format("negative list count {}", n));
          if (p.role == Role::face_list && n != 3 && (n < 3 || !polygons_)) {
            if (n > 3) {
              in_.fail(fmt::format("not a triangle mesh: face at line {} has {} vertices",
                                   in_.line(), n));
            }
            in_.fail(fmt::format("face at line {} has {} vertices; a face needs 3", in_.line(), n));
          }
          if (p.role == Role::face_list) {
            const auto size = static_cast<std::size_t>(n);
            face_size_ = size;
            if (size > 3) {
              const std::string problem = fan_limit_problem(result_.mesh.triangles.size(), size);
              if (!problem.empty()) in_.fail(problem);
              face_.clear();
              // Never trust a count for an allocation: an index takes 2 bytes.
              const auto left = static_cast<std::size_t>(in_.end() - in_.pos());
              face_.reserve(std::min(size, left / 2 + 1));
            }
          }
          if (p.role == Role::strip_list) sink.strip_restart();
          if (p.role == Role::face_texcoord && n != 6 && !polygons_)
            bad_texcoord_count(element, i, n);
          Triangle t{};
          for (std::int64_t k = 0; k < n; ++k) {
            ascii_need(element, i);
            if (p.role == Role::face_texcoord) {
              const char* start = in_.pos();
              const double read = ascii_value(p.type, "a texcoord value");
              const double v = as_declared(p.type, read);
              check_attribute_value(element, i, p, v, read,
                                    {start, static_cast<std::size_t>(in_.pos() - start)});
              texcoord_values_.push_back(v);
              continue;
            }
            if (p.role == Role::skip) {
              (void)ascii_value(p.type, "a list item");
              continue;
            }
            const std::int64_t index = in_.read_int("a vertex index");
            if (p.role == Role::strip_list && index == -1) {
              sink.strip_restart();
              continue;
            }
            if (!sink.valid(index)) in_.fail(sink.range_message(index));
            if (p.role == Role::face_list && n == 3) {
              t[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(index);
            } else if (p.role == Role::face_list) {
              face_.push_back(static_cast<std::uint32_t>(index));
            } else {
              sink.strip_push(static_cast<std::uint32_t>(index));
            }
          }
          if (p.role == Role::face_list && n == 3) {
            sink.push(t);
          } else if (p.role == Role::face_list) {
            push_face(face_, result_.mesh.triangles, result_.polygons);
          }
        }
        if (texcoords) face_texcoord_corners(element, i, texcoord_first);
        if (is_vertex) {
          result_.mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
          if (!row_.empty()) push_vertex_attributes();
        }
      }
    }
    in_.skip_space();
    if (!in_.at_end()) {
      in_.fail(fmt::format("unexpected data {} after the last element: the header's counts are "
                           "wrong",
                           quote(in_.peek_token())));
    }
  }

  void ascii_need(const Element& element, std::uint64_t i) {
    in_.skip_space();
    if (in_.at_end()) {
      in_.fail(fmt::format("truncated: header promises {} {} elements, file ends at {} {}",
                           element.count, element.name, element.name, i));
    }
  }

  // A value of a skipped property: still checked to be a number.
  // A float property holds the value rounded to float (1e39 becomes inf).
  static double as_declared(Scalar type, double v) {
    return type == Scalar::f32 ? static_cast<double>(static_cast<float>(v)) : v;
  }

  double ascii_value(Scalar type, std::string_view what) {
    if (is_integer(type)) return static_cast<double>(in_.read_int(what));
    return in_.read_double(what);
  }

  // --- binary -------------------------------------------------------------

  bool swap() const {
    return (encoding_ == Encoding::binary_little_endian) != host_is_little_endian();
  }

  const char* body() const { return in_.pos(); }
  std::size_t body_size() const { return static_cast<std::size_t>(in_.end() - in_.pos()); }

  [[noreturn]] void truncated(const Element& element, std::uint64_t i, bool inside) const {
    throw_element_error(name_, element.name, i,
                        fmt::format("truncated: header promises {} {} elements, the file ends {} "
                                    "this one",
                                    element.count, element.name, inside ? "inside" : "before"));
  }

  // Pass 1: walks the layout, so that pass 2 can read without bounds checks
  // and so that wrong counts are reported as such.
  void check_binary_layout() {
    const bool sw = swap();
    const std::size_t size = body_size();
    std::size_t at = 0;
    for (Element& element : elements_) {
      element.body_offset = at;
      if (!element.has_list) {
        const std::size_t left = size - at;
        if (element.fixed_size == 0) continue;
        if (element.count > left / element.fixed_size) {
          const std::uint64_t whole = left / element.fixed_size;
          truncated(element, whole, left % element.fixed_size != 0);
        }
        at += static_cast<std::size_t>(element.count) * element.fixed_size;
        continue;
      }
      for (std::uint64_t i = 0; i < element.count; ++i) {
        const std::size_t item_start = at;
        for (const Property& p : element.properties) {
          if (!p.is_list) {
            if (size - at < size_of(p.type)) truncated(element, i, at != item_start);
            at += size_of(p.type);
            continue;
          }
          if (size - at < size_of(p.count_type)) truncated(element, i, at != item_start);
          const std::int64_t n = load_integer(body() + at, p.count_type, sw);
          at += size_of(p.count_type);
          if (n < 0) {
            throw_element_error(name_, element.name, i,
                                fmt::format("negative list count {} in {}", n, p.name));
          }
          const auto items = static_cast<std::uint64_t>(n);
          if (items > (size - at) / size_of(p.type)) truncated(element, i, true);
          at += static_cast<std::size_t>(items) * size_of(p.type);
        }
      }
    }
    if (at != size) {
      throw_file_error(name_, fmt::format("{} trailing bytes after the last element: the header's "
                                          "counts are wrong",
                                          size - at));
    }
  }

  void reserve(std::size_t max_vertices, std::size_t max_faces) {
    detail::reserve_huge(result_.mesh.positions,
        with_room(static_cast<std::size_t>(std::min<std::uint64_t>(vertex_count_, max_vertices))));
    std::uint64_t faces = 0;
    for (const Element& e : elements_) {
      if (e.name == "face") faces += e.count;
    }
    detail::reserve_huge(result_.mesh.triangles,
                         static_cast<std::size_t>(std::min<std::uint64_t>(faces, max_faces)));
  }

  void read_binary_body() {
    const bool sw = swap();
    reserve(std::numeric_limits<std::size_t>::max(), body_size() / 13);
    for (const Element& element : elements_) {
      const bool is_vertex = element.name == "vertex";
      const bool is_used = std::any_of(element.properties.begin(), element.properties.end(),
                                       [](const Property& p) { return p.role != Role::skip; });
      if (!is_used) continue;
      TriangleSink sink(result_.mesh.triangles, vertex_count_);
      const bool texcoords = has_face_texcoord(element);
      const char* p = body() + element.body_offset;
      std::array<double, 3> xyz{};
      for (std::uint64_t i = 0; i < element.count; ++i) {
        const std::size_t texcoord_first = texcoord_values_.size();
        for (const Property& prop : element.properties) {
          if (!prop.is_list) {
            if (prop.role == Role::vertex_attribute) {
              const double v = load_real(p, prop.type, sw);
              check_attribute_value(element, i, prop, v, v);
              row_[prop.slot] = v;
            } else if (prop.role != Role::skip) {
              const double v = load_real(p, prop.type, sw);
              if (!std::isfinite(v)) {
                throw_element_error(name_, element.name, i,
                                    fmt::format("non-finite coordinate {} ({})", v, prop.name));
              }
              xyz[static_cast<std::size_t>(prop.role) - static_cast<std::size_t>(Role::x)] = v;
            }
            p += size_of(prop.type);
            continue;
          }
          const std::int64_t n = load_integer(p, prop.count_type, sw);
          p += size_of(prop.count_type);
          const std::size_t item = size_of(prop.type);
          if (prop.role == Role::face_list && n > 3 && polygons_) {
            read_binary_polygon(element, i, p, prop, static_cast<std::size_t>(n), sink);
          } else if (prop.role == Role::face_list) {
            if (n != 3) {
              if (n > 3) {
                throw_element_error(name_, element.name, i,
                                    fmt::format("not a triangle mesh: face has {} vertices", n));
              }
              throw_element_error(name_, element.name, i,
                                  fmt::format("face has {} vertices; a face needs 3 (are the "
                                              "header's counts right?)",
                                              n));
            }
            Triangle t{};
            for (std::size_t k = 0; k < 3; ++k) {
              const std::int64_t index = load_integer(p + k * item, prop.type, sw);
              if (!sink.valid(index)) {
                throw_element_error(name_, element.name, i, sink.range_message(index));
              }
              t[k] = static_cast<std::uint32_t>(index);
            }
            face_size_ = 3;
            sink.push(t);
          } else if (prop.role == Role::face_texcoord) {
            if (n != 6 && !polygons_) bad_texcoord_count(element, i, n);
            for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
              const double v = load_real(p + k * item, prop.type, sw);
              check_attribute_value(element, i, prop, v, v);
              texcoord_values_.push_back(v);
            }
          } else if (prop.role == Role::strip_list) {
            sink.strip_restart();
            for (std::int64_t k = 0; k < n; ++k) {
              const std::int64_t index = load_integer(p + static_cast<std::size_t>(k) * item, prop.type, sw);
              if (index == -1) {
                sink.strip_restart();
              } else if (!sink.valid(index)) {
                throw_element_error(name_, element.name, i, sink.range_message(index));
              } else {
                sink.strip_push(static_cast<std::uint32_t>(index));
              }
            }
          }
          p += static_cast<std::size_t>(n) * item;
        }
        if (texcoords) face_texcoord_corners(element, i, texcoord_first);
        if (is_vertex) {
          result_.mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
          if (!row_.empty()) push_vertex_attributes();
        }
      }
    }
  }

  // Face i's list of n > 3 indices at p (the layout pass checked that they
  // are there) as a polygon.
  void read_binary_polygon(const Element& element, std::uint64_t i, const char* p,
                           const Property& prop, std::size_t n, const TriangleSink& sink) {
    if (const std::string problem = fan_limit_problem(result_.mesh.triangles.size(), n);
        !problem.empty())
      throw_element_error(name_, element.name, i, problem);
    const bool sw = swap();
    const std::size_t item = size_of(prop.type);
    face_.clear();
    face_.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::int64_t index = load_integer(p + k * item, prop.type, sw);
      if (!sink.valid(index))
        throw_element_error(name_, element.name, i, sink.range_message(index));
      face_.push_back(static_cast<std::uint32_t>(index));
    }
    face_size_ = n;
    push_face(face_, result_.mesh.triangles, result_.polygons);
  }

  // A mesh needs a handful of each; the bounds keep a hostile header (millions
  // of property lines) from costing several times its size in memory.
  static constexpr std::size_t kMaxElements = 1024;
  static constexpr std::size_t kMaxProperties = 16384;

  std::string_view data_;
  const std::string& name_;
  TextScanner in_;  // over the header; then at the body
  std::size_t properties_ = 0;  // in every element so far
  Encoding encoding_ = Encoding::ascii;
  std::vector<Element> elements_;
  // Names seen so far, to reject duplicates without quadratic work.
  std::unordered_set<std::string> element_names_;
  std::unordered_set<std::string> property_names_;  // of the last element
  const Property* face_list_ = nullptr;
  const Property* face_texcoord_ = nullptr;
  static constexpr std::uint32_t kUnassigned = std::numeric_limits<std::uint32_t>::max();
  std::vector<double> row_;              // one vertex's attribute values, by Property::slot
  std::vector<std::uint32_t> offsets_;   // where each vertex attribute starts in row_
  // Per slot (kUnassigned: the face texcoord) whose value was not finite: the
  // first such value, in words.
  std::map<std::uint32_t, std::string> nonfinite_;
  std::vector<double> texcoord_values_;  // 2 per face corner
  std::vector<std::array<std::uint32_t, 3>> texcoord_corners_;  // per triangle
  std::size_t texcoord_faces_ = 0;       // faces with a texcoord list
  bool polygons_ = false;                // ReadOptions::polygons
  std::vector<std::uint32_t> face_;      // one polygon's vertices (reused)
  std::size_t face_size_ = 0;            // the vertex count of the face being read
  std::optional<std::size_t> vertex_element_;
  std::uint64_t vertex_count_ = 0;
  ReadResult result_;
};

}  // namespace

ReadResult read_ply(std::string_view data, const std::string& name, const ReadOptions& options) {
  return PlyReader(data, name, options).read();
}

namespace {

const char* ply_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::int8: return "char";
    case ScalarType::uint8: return "uchar";
    case ScalarType::int16: return "short";
    case ScalarType::uint16: return "ushort";
    case ScalarType::int32: return "int";
    case ScalarType::uint32: return "uint";
    case ScalarType::float32: return "float";
    case ScalarType::float64: return "double";
  }
  return "double";
}

// One value in type t, binary little endian or ascii; `changed` counts values
// the type cannot hold exactly.
void put_value(BufferedWriter& out, double x, ScalarType t, bool ascii, std::size_t& changed) {
  const double v = to_stored(x, t, changed);
  if (ascii) {
    if (is_integer_type(t)) {
      out.number(static_cast<std::int64_t>(v));
    } else if (t == ScalarType::float32) {
      out.number(static_cast<float>(v));
    } else {
      out.number(v);
    }
    return;
  }
  switch (t) {
    case ScalarType::int8: out.little_endian(static_cast<std::int8_t>(v)); break;
    case ScalarType::uint8: out.little_endian(static_cast<std::uint8_t>(v)); break;
    case ScalarType::int16: out.little_endian(static_cast<std::int16_t>(v)); break;
    case ScalarType::uint16: out.little_endian(static_cast<std::uint16_t>(v)); break;
    case ScalarType::int32: out.little_endian(static_cast<std::int32_t>(v)); break;
    case ScalarType::uint32: out.little_endian(static_cast<std::uint32_t>(v)); break;
    case ScalarType::float32: out.little_endian(static_cast<float>(v)); break;
    case ScalarType::float64: out.little_endian(v); break;
  }
}

// What of the attributes a PLY file holds: the vertex attributes whose
// channel names are free (not x, y, z, not taken), and a 2-channel corner
// texcoord.
struct PlyAttributes {
  std::vector<const VertexAttribute*> vertex;
  const CornerAttribute* texcoord = nullptr;
};

PlyAttributes ply_attributes(const MeshAttributes* a, std::vector<std::string>& warnings) {
  PlyAttributes kept;
  if (a == nullptr) return kept;
  DroppedAttributes dropped;
  std::unordered_set<std::string> names = {"x", "y", "z"};
  for (const VertexAttribute& v : a->vertex) {
    bool free = true;
    std::unordered_set<std::string> mine;
    for (const std::string& c : v.channels) {
      // A header word: a reader splits at any space character (\v and \f
      // too) and takes NUL or DEL for binary data. Bytes from 0x80 are kept
      // (a Latin-1 name comes back as it was).
      const bool word = !c.empty() && std::all_of(c.begin(), c.end(), [](char ch) {
        const auto b = static_cast<unsigned char>(ch);
        return b > 0x20 && b != 0x7f;
      });
      free = free && word && !names.contains(c) && mine.insert(c).second;
    }
    if (!free) {
      dropped.add("vertex attribute '" + v.name + "' (its channel names are taken or not words)");
      continue;
    }
    names.insert(mine.begin(), mine.end());
    kept.vertex.push_back(&v);
  }
  for (const CornerAttribute& c : a->corner) {
    if (kept.texcoord == nullptr && c.kind == AttributeKind::texcoord && c.width() == 2) {
      kept.texcoord = &c;
    } else {
      dropped.corner(c);
    }
  }
  dropped.materials(*a);
  dropped.report("PLY", warnings);
  return kept;
}

}  // namespace

std::vector<std::string> write_ply(BufferedWriter& out, std::span<const Vec3> positions,
                                   FaceList triangles,
                                   const WriteOptions& options) {
  std::vector<std::string> warnings;
  if (options.ply_float) {
    std::string w = float_rounding_warning(positions, "PLY (float)");
    if (!w.empty()) warnings.push_back(std::move(w));
  }
  const PlyAttributes attributes = ply_attributes(nonempty(options.attributes), warnings);
  const bool wide = positions.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
  const char* real = options.ply_float ? "float" : "double";
  std::string vertex_properties;
  for (const VertexAttribute* a : attributes.vertex)
    for (const std::string& c : a->channels)
      vertex_properties += fmt::format("property {} {}\n", ply_type_name(a->type), c);
  const ScalarType texcoord_type =
      attributes.texcoord == nullptr || attributes.texcoord->type == ScalarType::float64
          ? ScalarType::float64
          : ScalarType::float32;  // an integer texcoord is written as float
  const std::string face_properties =
      attributes.texcoord == nullptr
          ? std::string()
          : fmt::format("property list uchar {} texcoord\n", ply_type_name(texcoord_type));
  // The file's comments after ours (not ours twice on a round trip); a line
  // that is neither kind becomes a comment.
  std::string comments;
  if (const MeshAttributes* a = nonempty(options.attributes)) {
    for (const std::string& c : a->comments) {
      if (c == kOurPlyComment) continue;
      const bool kind = c == "comment" || c == "obj_info" || c.starts_with("comment ") ||
                        c.starts_with("comment\t") || c.starts_with("obj_info ") ||
                        c.starts_with("obj_info\t");
      comments += (kind ? "" : "comment ") + c + "\n";
    }
  }
  out.write(fmt::format("ply\nformat {} 1.0\ncomment written by delmesh\n{}element vertex {}\n"
                        "property {} x\nproperty {} y\nproperty {} z\n{}element face {}\n"
                        "property list uchar {} vertex_indices\n{}end_header\n",
                        options.ply_ascii ? "ascii" : "binary_little_endian", comments,
                        positions.size(),
                        real, real, real, vertex_properties, triangles.size(),
                        wide ? "uint" : "int", face_properties));
  std::size_t changed = 0;
  const bool ascii = options.ply_ascii;
  const auto vertex_attributes = [&](std::size_t i) {
    for (const VertexAttribute* a : attributes.vertex) {
      const std::size_t w = a->width();
      for (std::size_t c = 0; c < w; ++c) {
        if (ascii) out.put(' ');
        put_value(out, a->values[i * w + c], a->type, ascii, changed);
      }
    }
  };
  const auto face_texcoord = [&](std::size_t f) {
    const CornerAttribute& c = *attributes.texcoord;
    if (ascii) {
      out.write(" 6");
    } else {
      out.little_endian(std::uint8_t{6});
    }
    for (const std::uint32_t e : c.corners[f]) {
      for (std::size_t k = 0; k < 2; ++k) {
        if (ascii) out.put(' ');
        put_value(out, c.values[2 * e + k], texcoord_type, ascii, changed);
      }
    }
  };
  const bool extra_vertex = !attributes.vertex.empty();
  const bool extra_face = attributes.texcoord != nullptr;
  if (ascii) {
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Vec3& p = positions[i];
      for (int k = 0; k < 3; ++k) {
        if (k > 0) out.put(' ');
        if (options.ply_float) {
          out.number(static_cast<float>(p[k]));
        } else {
          out.number(p[k]);
        }
      }
      if (extra_vertex) vertex_attributes(i);
      out.put('\n');
    }
    for (std::size_t f = 0; f < triangles.size(); ++f) {
      const Triangle t = triangles[f];
      out.write("3 ");
      if (!extra_face) {
        out.line3(t[0], t[1], t[2]);
        continue;
      }
      out.number(t[0]);
      out.put(' ');
      out.number(t[1]);
      out.put(' ');
      out.number(t[2]);
      face_texcoord(f);
      out.put('\n');
    }
  } else {
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Vec3& p = positions[i];
      for (int k = 0; k < 3; ++k) {
        if (options.ply_float) {
          out.little_endian(static_cast<float>(p[k]));
        } else {
          out.little_endian(p[k]);
        }
      }
      if (extra_vertex) vertex_attributes(i);
    }
    for (std::size_t f = 0; f < triangles.size(); ++f) {
      const Triangle t = triangles[f];
      out.little_endian(std::uint8_t{3});
      for (const std::uint32_t v : t) out.little_endian(v);  // same bytes as int when < 2^31
      if (extra_face) face_texcoord(f);
    }
  }
  if (changed > 0)
    warnings.push_back(fmt::format("PLY: {} attribute values were rounded to their property's "
                                   "type",
                                   changed));
  return warnings;
}

}  // namespace delmesh::io_detail
