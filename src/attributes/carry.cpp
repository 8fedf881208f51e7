// Attributes through a run. Per-vertex data follows the provenance sweep.
// Corner data goes by wedges (attributes/wedges.h): seams are fixed edges,
// so an output edge is a seam piece iff it lies on an input seam, and the
// wedges around an input vertex correspond one to one, by the seam (or the
// boundary) each starts at. An input vertex's wedge reuses an input table
// entry; an added vertex's wedge gets a new entry, interpolated on the input
// face or on the side of the input edge it lies on (docs/design.md,
// "Attributes through a run").

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "attributes/wedges.h"
#include "delmesh/attributes/carry.h"
#include "delmesh/core/errors.h"

namespace delmesh {
namespace {

using attributes::corner_id;
using attributes::corner_of;
using attributes::Wedges;

constexpr std::uint32_t kNone = 0xffffffffu;
// Keys of a wedge by what it starts at: an input seam edge's index, or these.
constexpr std::uint32_t kKeyNone = 0xffffffffu;
constexpr std::uint32_t kKeyBoundary = 0xfffffffeu;
// Faces a search for the wedge of a current-edge record's end may visit.
constexpr std::size_t kSearchFaces = 1u << 16;

bool is_integer(ScalarType t) { return t != ScalarType::float32 && t != ScalarType::float64; }

double type_max(ScalarType t) {
  switch (t) {
    case ScalarType::int8: return 127;
    case ScalarType::uint8: return 255;
    case ScalarType::int16: return 32767;
    case ScalarType::uint16: return 65535;
    case ScalarType::int32: return 2147483647.0;
    case ScalarType::uint32: return 4294967295.0;
    case ScalarType::float32:
    case ScalarType::float64: break;
  }
  return 1.0;
}

// What an interpolated value needs to be valid for its kind and type.
class Fixer {
public:
  explicit Fixer(CarryReport& report) : report_(report) {}
  // `input` holds the attribute's input values (any number of rows).
  void fix(AttributeKind kind, ScalarType type, double* v, std::size_t width,
           std::span<const double> input) {
    if (kind == AttributeKind::normal && width == 3) {
      normalise(v);
    } else {
      if (kind == AttributeKind::color) clamp_color(color_max(type, input), v, width);
      if (is_integer(type))
        for (std::size_t c = 0; c < width; ++c) v[c] = std::round(v[c]);
    }
    // A new value is what the file will hold: a float32 channel gets a
    // float now, so that the writer has nothing left to round.
    if (type == ScalarType::float32)
      for (std::size_t c = 0; c < width; ++c) v[c] = static_cast<float>(v[c]);
  }

 private:
  void normalise(double* v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 0) || !std::isfinite(n)) {
      ++zero_normals_;
      return;
    }
    if (n != 1) {
      for (std::size_t c = 0; c < 3; ++c) v[c] /= n;
      ++report_.renormalised;
    }
  }
  // A float colour is in [0, 1], unless the file's colours are not: files
  // with float colours in 0..255 exist, and clamping their new vertices to 1
  // would make them white. Interpolation stays in the input's range, so this
  // trims only rounding.
  double color_max(ScalarType type, std::span<const double> input) {
    if (is_integer(type)) return type_max(type);
    for (const auto& [values, hi] : float_color_max_)
      if (values == input.data()) return hi;
    double hi = 1.0;
    for (const double x : input) hi = std::max(hi, x);
    float_color_max_.emplace_back(input.data(), hi);
    return hi;
  }
  void clamp_color(double hi, double* v, std::size_t width) {
    for (std::size_t c = 0; c < width; ++c) {
      if (v[c] < 0 || v[c] > hi) {
        v[c] = std::clamp(v[c], 0.0, hi);
        ++report_.clamped;
      }
    }
  }

 public:
  void finish() {
    if (zero_normals_ > 0)
      report_.warnings.push_back(fmt::format(
          "{} interpolated normals have zero length (opposite normals) and were left as they are",
          zero_normals_));
  }

private:
  CarryReport& report_;
  std::size_t zero_normals_ = 0;
  std::vector<std::pair<const double*, double>> float_color_max_;
};

// Checks that every record names a new vertex once, and refers only to input
// vertices and earlier records, so that one sweep in order is exact.
void index_records(const MakeDelaunayReport& report, std::size_t n_in,
                                         std::size_t n_all) {
  std::vector<std::uint32_t> record(n_all - n_in, kNone);
  const auto& prov = report.provenance;
  for (std::uint32_t i = 0; i < prov.size(); ++i) {
    const SurfacePoint& p = prov[i];
    const std::size_t v = p.vertex.idx();
    if (v < n_in || v >= n_all || record[v - n_in] != kNone)
      throw InputError(fmt::format("provenance record {} names vertex {} (input has {}, output {})",
                                   i, v, n_in, n_all));
    for (const Vertex u : p.from) {
      if (!u.is_valid()) continue;
      if (u.idx() >= n_all || (u.idx() >= n_in && record[u.idx() - n_in] == kNone))
        throw InputError(fmt::format(
            "provenance record {} refers to vertex {}, neither an input vertex nor an earlier record",
            i, u.idx()));
    }
    record[v - n_in] = i;
  }
}

// The corner attributes and materials of the output.
class CornerCarry {
public:
  CornerCarry(const HalfedgeMesh& input, const MeshAttributes& attrs, const HalfedgeMesh& output,
              const MakeDelaunayReport& report, std::vector<bool> in_seam, Fixer& fixer,
              CarryReport& carry_report)
      : in_(input), attrs_(attrs), out_(output), prov_(report.provenance),
        fixer_(fixer), carry_report_(carry_report), n_in_(input.num_vertices()),
        n_out_(output.num_vertices()), n_all_(n_out_ + report.provenance_scratch),
        in_seam_(std::move(in_seam)) {}

  void run(MeshAttributes& result) {
    in_w_ = attributes::find_wedges(in_, in_seam_);
    locate_on_seams();
    find_seam_pieces();
    out_w_ = attributes::find_wedges(out_, out_seam_);
    allocate();
    input_vertex_wedges();
    for (const SurfacePoint& p : prov_) added_vertex_wedges(p);
    write(result);
    if (searches_failed_ > 0)
      carry_report_.warnings.push_back(fmt::format(
          "{} added vertices where the surface moved lie next to a vertex with several wedges "
          "that could not be told apart; they took its first wedge's values",
          searches_failed_));
  }

private:
  // --- where the added vertices lie ----------------------------------------
  void locate_on_seams() {
    seam_of_.assign(n_all_ - n_in_, kNone);
    t_.assign(n_all_ - n_in_, 0.0);
    edge_of_.assign(n_all_ - n_in_, Halfedge());
    for (const SurfacePoint& p : prov_) {
      if (p.on != SurfacePointOn::input_edge) continue;
      const Halfedge h = input_halfedge(p);
      const Edge e = HalfedgeMesh::edge(h);
      const std::size_t i = p.vertex.idx() - n_in_;
      edge_of_[i] = h;
      if (!in_seam_[e.idx()]) continue;
      seam_of_[i] = e.idx();
      // The parameter from tail(halfedge(e, 0)).
      t_[i] = h == HalfedgeMesh::halfedge(e) ? p.weights[1] : p.weights[0];
    }
  }

  Halfedge input_halfedge(const SurfacePoint& p) const {
    const Halfedge h = p.from[0].idx() < n_in_ && p.from[1].idx() < n_in_
                           ? in_.find_halfedge(p.from[0], p.from[1])
                           : Halfedge();
    if (!h.is_valid())
      throw InputError(fmt::format("provenance record of vertex {} names [{}, {}], not an input edge",
                                   p.vertex.idx(), p.from[0].idx(), p.from[1].idx()));
    return h;
  }

  // Every input seam's output vertices in order along it; consecutive ones
  // must be joined by an output edge, its piece.
  void find_seam_pieces() {
    out_seam_.assign(out_.num_edges(), false);
    piece_on_.assign(out_.num_edges(), kNone);
    std::vector<std::tuple<std::uint32_t, double, std::uint32_t>> on;  // seam, t, vertex
    for (std::size_t i = 0; i + n_in_ < n_out_; ++i)
      if (seam_of_[i] != kNone)
        on.emplace_back(seam_of_[i], t_[i], static_cast<std::uint32_t>(i + n_in_));
    std::sort(on.begin(), on.end());
    std::size_t k = 0;
    for (std::uint32_t e = 0; e < in_seam_.size(); ++e) {
      if (!in_seam_[e]) continue;
      const Halfedge h = HalfedgeMesh::halfedge(Edge(e));
      Vertex prev = in_.tail(h);
      auto link = [&](Vertex next) {
        const Halfedge g = out_.find_halfedge(prev, next);
        if (!g.is_valid())
          throw InputError(fmt::format(
              "the input seam [{}, {}] is not kept in the output: no edge [{}, {}] (run with "
              "seam_edges as MakeDelaunayOptions::fixed_edges)",
              in_.tail(h).idx(), in_.tip(h).idx(), prev.idx(), next.idx()));
        out_seam_[HalfedgeMesh::edge(g).idx()] = true;
        piece_on_[HalfedgeMesh::edge(g).idx()] = e;
        prev = next;
      };
      for (; k < on.size() && std::get<0>(on[k]) == e; ++k) link(Vertex(std::get<2>(on[k])));
      link(in_.tip(h));
    }
  }

  // --- wedge storage ---------------------------------------------------------
  // Output wedges first, then up to two sides per scratch vertex.
  void allocate() {
    begin_ = out_w_.begin;
    begin_.resize(n_all_ + 1);
    std::uint32_t w = out_w_.begin[n_out_];
    for (std::size_t v = n_out_; v < n_all_; ++v) {
      begin_[v] = w;
      w += seam_of_[v - n_in_] != kNone ? 2 : 1;
    }
    begin_[n_all_] = w;
    const std::size_t n = w;
    source_.assign(n, Face());
    in_wedge_.assign(n, kNone);
    value_.resize(attrs_.corner.size());
    entry_.resize(attrs_.corner.size());
    for (std::size_t k = 0; k < attrs_.corner.size(); ++k) {
      value_[k].assign(n * attrs_.corner[k].width(), 0.0);
      entry_[k].assign(n, kNone);
    }
  }

  double* value(std::size_t k, std::uint32_t wedge) {
    return value_[k].data() + wedge * attrs_.corner[k].width();
  }

  std::uint32_t key(const HalfedgeMesh& m, Halfedge start, bool output) const {
    if (!start.is_valid()) return kKeyNone;
    if (m.is_boundary(start)) return kKeyBoundary;
    return output ? piece_on_[HalfedgeMesh::edge(start).idx()] : HalfedgeMesh::edge(start).idx();
  }

  static int corner_in(const HalfedgeMesh& m, Face f, Vertex v) {
    const auto fv = m.face_vertices(f);
    for (int c = 0; c < 3; ++c)
      if (fv[c] == v) return c;
    return -1;
  }

  // Output wedge i of an input vertex is the input wedge that starts at the
  // same seam (or at the boundary): seams are only split, so their cyclic
  // order around the vertex is the input's.
  void input_vertex_wedges() {
    for (std::uint32_t v = 0; v < n_in_; ++v) {
      const std::uint32_t ib = in_w_.begin[v], ie = in_w_.begin[v + 1];
      if (ie - ib != out_w_.count(Vertex(v)))
        throw InputError(fmt::format(
            "vertex {} has {} wedges in the output and {} in the input (a seam was swapped: run "
            "with seam_edges as MakeDelaunayOptions::fixed_edges)",
            v, out_w_.count(Vertex(v)), ie - ib));
      for (std::uint32_t j = out_w_.begin[v]; j < out_w_.begin[v + 1]; ++j) {
        const std::uint32_t want = key(out_, out_w_.start[j], true);
        std::uint32_t i = ib;
        while (i < ie && key(in_, in_w_.start[i], false) != want) ++i;
        if (i == ie)
          throw InputError(fmt::format("vertex {}: an output wedge starts at no input seam", v));
        const Face f = in_w_.first_face[i];
        const int c = corner_in(in_, f, Vertex(v));
        in_wedge_[j] = i;
        source_[j] = f;
        for (std::size_t k = 0; k < attrs_.corner.size(); ++k) {
          const CornerAttribute& a = attrs_.corner[k];
          const std::uint32_t entry = a.corners[f.idx()][c];
          entry_[k][j] = entry;
          std::copy_n(a.values.begin() + entry * a.width(), a.width(), value(k, j));
        }
      }
    }
  }

  // Wedge value = sum of weights times the input face's corner values.
  void interpolate_on(std::uint32_t wedge, Face f, const SurfacePoint& p) {
    source_[wedge] = f;
    // The corner of f at each from[i] (an input face's record lists them in order).
    std::array<int, 3> corner{0, 1, 2};
    if (p.on != SurfacePointOn::input_face) {
      const auto fv = in_.face_vertices(f);
      for (int i = 0; i < 3; ++i) {
        if (!p.from[i].is_valid() || p.weights[i] == 0) continue;
        corner[i] = static_cast<int>(std::find(fv.begin(), fv.end(), p.from[i]) - fv.begin());
        if (corner[i] == 3)
          throw InputError(fmt::format("provenance names vertex {} on input face {}, not its corner",
                                       p.from[i].idx(), f.idx()));
      }
    }
    for (std::size_t k = 0; k < attrs_.corner.size(); ++k) {
      const CornerAttribute& a = attrs_.corner[k];
      double* out = value(k, wedge);
      std::fill_n(out, a.width(), 0.0);
      for (int i = 0; i < 3; ++i) {
        if (!p.from[i].is_valid() || p.weights[i] == 0) continue;
        const double* x = a.values.data() + a.corners[f.idx()][corner[i]] * a.width();
        for (std::size_t c = 0; c < a.width(); ++c) out[c] += p.weights[i] * x[c];
      }
      fixer_.fix(a.kind, a.type, out, a.width(), a.values);
    }
  }

  // The parameter along input seam e of output vertex x, which lies on it.
  double seam_parameter(std::uint32_t e, Vertex x) const {
    const Halfedge h = HalfedgeMesh::halfedge(Edge(e));
    if (x == in_.tail(h)) return 0.0;
    if (x == in_.tip(h)) return 1.0;
    DELMESH_ASSERT(x.idx() >= n_in_ && seam_of_[x.idx() - n_in_] == e);
    return t_[x.idx() - n_in_];
  }

  void added_vertex_wedges(const SurfacePoint& p) {
    const Vertex v = p.vertex;
    const std::uint32_t wb = begin_[v.idx()], we = begin_[v.idx() + 1];
    switch (p.on) {
      case SurfacePointOn::input_face:
        for (std::uint32_t j = wb; j < we; ++j) interpolate_on(j, p.face, p);
        return;
      case SurfacePointOn::input_edge: {
        const Halfedge h = edge_of_[v.idx() - n_in_];
        const std::uint32_t e = HalfedgeMesh::edge(h).idx();
        if (!in_seam_[e]) {
          const Face f = in_.is_boundary(h) ? in_.face(HalfedgeMesh::twin(h)) : in_.face(h);
          for (std::uint32_t j = wb; j < we; ++j) interpolate_on(j, f, p);
          return;
        }
        // A wedge that starts (clockwise) at the piece towards tip(halfedge(e))
        // holds the faces right of the seam's canonical halfedge.
        const Halfedge hc = HalfedgeMesh::halfedge(Edge(e));
        const Face left = in_.face(hc), right = in_.face(HalfedgeMesh::twin(hc));
        const double tv = t_[v.idx() - n_in_];
        for (std::uint32_t j = wb; j < we; ++j) {
          bool towards_tip = j != wb;  // scratch vertex: side 0 left, side 1 right
          if (v.idx() < n_out_) towards_tip = seam_parameter(e, out_.tip(out_w_.start[j])) > tv;
          interpolate_on(j, towards_tip ? right : left, p);
        }
        return;
      }
      case SurfacePointOn::current_edge: {
        std::array<std::uint32_t, 2> from{};
        for (int i = 0; i < 2; ++i) from[i] = wedge_towards(p.from[i], v);
        for (std::uint32_t j = wb; j < we; ++j) {
          source_[j] = source_[from[0]];
          for (std::size_t k = 0; k < attrs_.corner.size(); ++k) {
            const CornerAttribute& a = attrs_.corner[k];
            double* out = value(k, j);
            for (std::size_t c = 0; c < a.width(); ++c)
              out[c] = p.weights[0] * value(k, from[0])[c] + p.weights[1] * value(k, from[1])[c];
            fixer_.fix(a.kind, a.type, out, a.width(), a.values);
          }
        }
        return;
      }
    }
  }

  // The wedge of u on the side of v: u's only wedge, or the wedge of the
  // first face around u that a breadth-first search from v's faces reaches
  // without crossing a seam (the same chart, and nearest in faces).
  std::uint32_t wedge_towards(Vertex u, Vertex v) {
    const std::uint32_t ub = begin_[u.idx()];
    if (begin_[u.idx() + 1] - ub == 1) return ub;
    if (u.idx() >= n_out_ || v.idx() >= n_out_) {
      ++searches_failed_;
      return ub;
    }
    if (seen_.empty()) seen_.assign(out_.num_faces(), 0);
    if (++stamp_ == 0) {
      std::fill(seen_.begin(), seen_.end(), 0);
      stamp_ = 1;
    }
    queue_.clear();
    const Halfedge h0 = out_.halfedge(v);
    Halfedge g = h0;
    do {
      const Face f = out_.face(g);
      if (f.is_valid() && seen_[f.idx()] != stamp_) {
        seen_[f.idx()] = stamp_;
        queue_.push_back(f.idx());
      }
      g = out_.rotate_cw(g);
    } while (g != h0);
    for (std::size_t i = 0; i < queue_.size() && i < kSearchFaces; ++i) {
      const Face f(queue_[i]);
      const int c = corner_in(out_, f, u);
      if (c >= 0) return out_w_.of_corner[corner_id(f, c)];
      Halfedge h = out_.halfedge(f);
      for (int s = 0; s < 3; ++s, h = out_.next(h)) {
        const Halfedge t = HalfedgeMesh::twin(h);
        if (out_seam_[HalfedgeMesh::edge(h).idx()] || out_.is_boundary(t)) continue;
        const Face n = out_.face(t);
        if (seen_[n.idx()] == stamp_) continue;
        seen_[n.idx()] = stamp_;
        queue_.push_back(n.idx());
      }
    }
    ++searches_failed_;
    return ub;
  }

  // --- the output's tables -----------------------------------------------
  void write(MeshAttributes& result) {
    const std::size_t nf = out_.num_faces(), nf_in = in_.num_faces();
    result.corner.resize(attrs_.corner.size());
    for (std::size_t k = 0; k < attrs_.corner.size(); ++k) {
      const CornerAttribute& a = attrs_.corner[k];
      CornerAttribute& b = result.corner[k];
      b.name = a.name;
      b.kind = a.kind;
      b.channels = a.channels;
      b.type = a.type;
      b.values = a.values;  // input entries keep their indices and bits
      const std::uint32_t added_begin = out_w_.begin[n_in_], added_end = out_w_.begin[n_out_];
      b.values.reserve(a.values.size() + (added_end - added_begin) * a.width());
      for (std::uint32_t j = added_begin; j < added_end; ++j) {
        entry_[k][j] = static_cast<std::uint32_t>(b.values.size() / a.width());
        b.values.insert(b.values.end(), value(k, j), value(k, j) + a.width());
      }
      b.corners.resize(nf);
    }
    if (!attrs_.face_material.empty()) result.face_material.resize(nf);
    for (std::uint32_t fi = 0; fi < nf; ++fi) {
      const Face f(fi);
      const auto fv = out_.face_vertices(f);
      std::array<Vertex, 3> fin{};
      if (fi < nf_in) fin = in_.face_vertices(f);
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t j = out_w_.of_corner[corner_id(f, c)];
        // A corner of a face that still has its input corner keeps its entry.
        int own = -1;
        if (fv[c].idx() < n_in_ && fi < nf_in) {
          own = static_cast<int>(std::find(fin.begin(), fin.end(), fv[c]) - fin.begin());
          if (own == 3 || in_w_.of_corner[corner_id(f, own)] != in_wedge_[j]) own = -1;
        }
        for (std::size_t k = 0; k < attrs_.corner.size(); ++k)
          result.corner[k].corners[fi][c] =
              own >= 0 ? attrs_.corner[k].corners[fi][own] : entry_[k][j];
      }
      if (!attrs_.face_material.empty())
        result.face_material[fi] =
            attrs_.face_material[source_[out_w_.of_corner[corner_id(f, 0)]].idx()];
    }
  }

  const HalfedgeMesh& in_;
  const MeshAttributes& attrs_;
  const HalfedgeMesh& out_;
  const std::vector<SurfacePoint>& prov_;
  Fixer& fixer_;
  CarryReport& carry_report_;
  const std::size_t n_in_, n_out_, n_all_;

  const std::vector<bool> in_seam_;
  std::vector<bool> out_seam_;
  Wedges in_w_, out_w_;
  std::vector<std::uint32_t> seam_of_;  // per added vertex: the input seam it is on
  std::vector<double> t_;               // and its parameter from tail(halfedge(seam))
  std::vector<Halfedge> edge_of_;       // per added vertex on an input edge: from[0] -> from[1]
  std::vector<std::uint32_t> piece_on_;  // per output edge: the input seam it lies on
  std::vector<std::uint32_t> begin_;     // per vertex (scratch included): its wedges
  std::vector<Face> source_;             // per wedge: an input face of its values
  std::vector<std::uint32_t> in_wedge_;  // per wedge of an input vertex: the input's
  std::vector<std::vector<double>> value_;         // per attribute, per wedge
  std::vector<std::vector<std::uint32_t>> entry_;  // per attribute, per wedge
  std::vector<std::uint32_t> seen_, queue_;
  std::uint32_t stamp_ = 0;
  std::size_t searches_failed_ = 0;
};

// carry_attributes with the input's seams already found (the overload has).
// `input` (n_in vertices, f_in faces) is needed only for corner attributes
// and materials: without them it may be null. A vertex attribute's values
// become the output's in place when their capacity holds them.
MeshAttributes carry(const HalfedgeMesh* input, std::size_t n_in, std::size_t f_in,
                     MeshAttributes attributes, std::vector<bool> in_seam,
                     const HalfedgeMesh& output, const MakeDelaunayReport& report,
                     CarryReport* carry_report) {
  CarryReport local;
  CarryReport& cr = carry_report != nullptr ? *carry_report : local;
  cr = CarryReport{};
  const std::size_t n_out = output.num_vertices();
  if (n_out < n_in)
    throw InputError(fmt::format("the output has {} vertices, fewer than the input's {}", n_out, n_in));
  if (report.provenance.size() != n_out - n_in + report.provenance_scratch)
    throw InputError(fmt::format(
        "the report has {} provenance records for {} added vertices (run with record_provenance)",
        report.provenance.size(), n_out - n_in));
  if (f_in == 0 && output.num_faces() != 0)
    throw InputError("the input has no face");
  const std::size_t n_all = n_out + report.provenance_scratch;
  index_records(report, n_in, n_all);

  MeshAttributes out;
  out.materials = attributes.materials;
  out.material_libraries = attributes.material_libraries;
  out.comments = attributes.comments;
  Fixer fixer(cr);
  out.vertex.reserve(attributes.vertex.size());
  for (VertexAttribute& a : attributes.vertex) {
    VertexAttribute b;
    b.name = a.name;
    b.kind = a.kind;
    b.channels = a.channels;
    b.type = a.type;
    const std::size_t w = a.width();
    // Without a copy where the reader left room (peak memory).
    if (a.values.capacity() >= n_all * w) {
      b.values = std::move(a.values);
    } else {
      b.values.reserve(n_all * w);
      b.values = a.values;
      std::vector<double>().swap(a.values);
    }
    const std::span<const double> in_values(b.values.data(), n_in * w);  // not written below
    b.values.resize(n_all * w, 0.0);
    for (const SurfacePoint& p : report.provenance) {
      double* x = b.values.data() + p.vertex.idx() * w;
      for (int i = 0; i < 3; ++i) {
        if (!p.from[i].is_valid() || p.weights[i] == 0) continue;
        const double* y = b.values.data() + p.from[i].idx() * w;
        for (std::size_t c = 0; c < w; ++c) x[c] += p.weights[i] * y[c];
      }
      fixer.fix(a.kind, a.type, x, w, in_values);
    }
    b.values.resize(n_out * w);
    out.vertex.push_back(std::move(b));
  }
  if (!attributes.corner.empty() || !attributes.face_material.empty()) {
    CornerCarry corners(*input, attributes, output, report, std::move(in_seam), fixer, cr);
    corners.run(out);
  }
  fixer.finish();
  return out;
}

}  // namespace

MeshAttributes carry_attributes(const HalfedgeMesh& input, const MeshAttributes& attributes,
                                const HalfedgeMesh& output, const MakeDelaunayReport& report,
                                CarryReport* carry_report) {
  return carry(&input, input.num_vertices(), input.num_faces(), attributes,
               attributes::seam_flags(input, attributes), output, report,
               carry_report);
}

MakeDelaunayReport make_delaunay(HalfedgeMesh& mesh, Positions& positions,
                                 MeshAttributes& attributes, const MakeDelaunayOptions& options,
                                 CarryReport* carry_report) {
  if (attributes.empty()) {
    if (carry_report != nullptr) *carry_report = CarryReport{};
    return make_delaunay(mesh, positions, options);
  }
  validate_position_count(mesh, positions);
  std::vector<bool> fixed = attributes::seam_flags(mesh, attributes);
  std::vector<Edge> edges;
  for (std::uint32_t e = 0; e < fixed.size(); ++e)
    if (fixed[e]) edges.emplace_back(e);
  if (options.preserve_geometry) {
    // Planar flips elsewhere keep the texture only where it is affine.
    const std::vector<Edge> kinks = attributes::texture_kinks(mesh, positions, attributes, fixed);
    edges.insert(edges.end(), kinks.begin(), kinks.end());
  }
  if (!edges.empty()) {
    edges.insert(edges.end(), options.fixed_edges.begin(), options.fixed_edges.end());
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }
  MakeDelaunayOptions run = options;
  run.record_provenance = true;
  if (!edges.empty()) run.fixed_edges = edges;
  // Only corner data and materials need the input's connectivity (wedges).
  const bool corners = !attributes.corner.empty() || !attributes.face_material.empty();
  const std::size_t n_in = mesh.num_vertices(), f_in = mesh.num_faces();
  std::optional<HalfedgeMesh> input;
  if (corners) input = mesh;
  MakeDelaunayReport report = make_delaunay(mesh, positions, run);
  attributes = carry(input ? &*input : nullptr, n_in, f_in, std::move(attributes),
                     std::move(fixed), mesh, report, carry_report);
  if (carry_report != nullptr) carry_report->seam_edges = edges.size();
  return report;
}

}  // namespace delmesh
