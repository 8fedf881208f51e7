// Attributes through a run (delmesh/attributes/carry.h). Oracles: attributes
// that are affine in the position (box-projected UV charts, linear per-vertex
// fields) must come out as the same affine function of the output positions;
// in the geometry-preserving mode the output's interpolated UV at random
// surface points equals the input's at the same point (located on the input
// by a search of its faces); seams are checked as segments of the input's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "delmesh/attributes/carry.h"
#include "delmesh/core/errors.h"
#include "delmesh/delaunay/check.h"
#include "delmesh/generate/generate.h"
#include "support/fixtures.h"
#include "support/mesh_checks.h"

namespace delmesh {
namespace {

struct Case {
  std::string name;
  IndexedMesh mesh;
  MeshAttributes attributes;
};

struct CarryRun {
  test::MeshWithPositions in, out;
  MeshAttributes in_attrs, out_attrs;
  MakeDelaunayReport report;
  CarryReport carry;
};

CarryRun run(const Case& c, const MakeDelaunayOptions& options) {
  CarryRun r;
  r.in = test::build(c.mesh);
  r.out = test::build(c.mesh);
  r.in_attrs = c.attributes;
  r.out_attrs = c.attributes;
  r.report = make_delaunay(r.out.mesh, r.out.positions, r.out_attrs, options, &r.carry);
  return r;
}

double diagonal(const Positions& p) {
  Vec3 lo = p.raw().front(), hi = lo;
  for (const Vec3& x : p.raw()) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  return (hi - lo).norm();
}

// Value tuple of corner attribute k (and the material) at corner c of face f.
std::vector<double> corner_key(const MeshAttributes& a, std::size_t f, int c) {
  std::vector<double> key;
  for (const CornerAttribute& k : a.corner) {
    const std::uint32_t e = k.corners[f][c];
    key.insert(key.end(), k.values.begin() + e * k.width(), k.values.begin() + (e + 1) * k.width());
  }
  if (!a.face_material.empty()) key.push_back(a.face_material[f]);
  return key;
}

// Input vertices: per-vertex values and the set of corner values bit for bit,
// the input's table kept as a prefix; normals unit, colours in range.
void expect_attributes_kept(const CarryRun& r) {
  const std::size_t n_in = r.in.mesh.num_vertices(), n_out = r.out.mesh.num_vertices();
  ASSERT_EQ(r.out_attrs.vertex.size(), r.in_attrs.vertex.size());
  for (std::size_t k = 0; k < r.in_attrs.vertex.size(); ++k) {
    const VertexAttribute& a = r.in_attrs.vertex[k];
    const VertexAttribute& b = r.out_attrs.vertex[k];
    ASSERT_EQ(b.values.size(), n_out * a.width()) << a.name;
    EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)), 0)
        << a.name;
    for (std::size_t v = 0; v < n_out; ++v) {
      const double* x = b.values.data() + v * b.width();
      if (b.kind == AttributeKind::normal) {
        EXPECT_NEAR(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 1.0, 1e-12) << v;
      }
      if (b.kind == AttributeKind::color) {
        for (std::size_t c = 0; c < b.width(); ++c) {
          EXPECT_GE(x[c], 0.0);
          EXPECT_LE(x[c], 255.0);
          EXPECT_EQ(x[c], std::round(x[c]));
        }
      }
    }
  }
  ASSERT_EQ(r.out_attrs.corner.size(), r.in_attrs.corner.size());
  for (std::size_t k = 0; k < r.in_attrs.corner.size(); ++k) {
    const CornerAttribute& a = r.in_attrs.corner[k];
    const CornerAttribute& b = r.out_attrs.corner[k];
    ASSERT_GE(b.values.size(), a.values.size());
    EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)), 0);
    ASSERT_EQ(b.corners.size(), r.out.mesh.num_faces());
    for (const auto& t : b.corners)
      for (const std::uint32_t e : t) ASSERT_LT(e, b.entries());
    if (b.kind == AttributeKind::normal)
      for (std::size_t e = 0; e < b.entries(); ++e) {
        const double* x = b.values.data() + 3 * e;
        EXPECT_NEAR(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 1.0, 1e-12);
      }
  }
  if (r.in_attrs.corner.empty() && r.in_attrs.face_material.empty()) return;
  // Per input vertex, the same set of corner values (wedges of equal values
  // merged: the count of wedges is compared below by seam pieces).
  std::vector<std::set<std::vector<double>>> in_keys(n_in), out_keys(n_in);
  for (std::size_t f = 0; f < r.in.mesh.num_faces(); ++f) {
    const auto fv = r.in.mesh.face_vertices(Face(static_cast<std::uint32_t>(f)));
    for (int c = 0; c < 3; ++c) in_keys[fv[c].idx()].insert(corner_key(r.in_attrs, f, c));
  }
  for (std::size_t f = 0; f < r.out.mesh.num_faces(); ++f) {
    const auto fv = r.out.mesh.face_vertices(Face(static_cast<std::uint32_t>(f)));
    for (int c = 0; c < 3; ++c)
      if (fv[c].idx() < n_in) out_keys[fv[c].idx()].insert(corner_key(r.out_attrs, f, c));
  }
  for (std::size_t v = 0; v < n_in; ++v) EXPECT_EQ(in_keys[v], out_keys[v]) << "vertex " << v;
}

// Seams: the output's own seams (seam_edges of its attributes) lie on input
// seams and cover them (same total length); the seam edges at each input
// vertex are as many as in the input (so are its wedges).
void expect_seams_kept(const CarryRun& r) {
  const std::vector<Edge> in_seams = seam_edges(r.in.mesh, r.in_attrs);
  const std::vector<Edge> out_seams = seam_edges(r.out.mesh, r.out_attrs);
  const double tol = 1e-9 * diagonal(r.in.positions);
  double in_length = 0, out_length = 0;
  std::vector<std::array<Vec3, 2>> segments;
  std::vector<int> in_count(r.in.mesh.num_vertices(), 0), out_count(r.in.mesh.num_vertices(), 0);
  for (const Edge e : in_seams) {
    const Halfedge h = HalfedgeMesh::halfedge(e);
    segments.push_back({r.in.positions[r.in.mesh.tail(h)], r.in.positions[r.in.mesh.tip(h)]});
    in_length += (segments.back()[1] - segments.back()[0]).norm();
    ++in_count[r.in.mesh.tail(h).idx()];
    ++in_count[r.in.mesh.tip(h).idx()];
  }
  auto on_segment = [&](const Vec3& x, const std::array<Vec3, 2>& s) {
    const Vec3 d = s[1] - s[0];
    const double t = std::clamp((x - s[0]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (s[0] + t * d - x).norm() <= tol;
  };
  for (const Edge e : out_seams) {
    const Halfedge h = HalfedgeMesh::halfedge(e);
    const Vec3& a = r.out.positions[r.out.mesh.tail(h)];
    const Vec3& b = r.out.positions[r.out.mesh.tip(h)];
    out_length += (b - a).norm();
    const bool found = std::any_of(segments.begin(), segments.end(), [&](const auto& s) {
      return on_segment(a, s) && on_segment(b, s) && on_segment(0.5 * (a + b), s);
    });
    EXPECT_TRUE(found) << "output seam " << r.out.mesh.tail(h).idx() << "-"
                       << r.out.mesh.tip(h).idx() << " lies on no input seam";
    for (const Vertex v : {r.out.mesh.tail(h), r.out.mesh.tip(h)})
      if (v.idx() < out_count.size()) ++out_count[v.idx()];
  }
  EXPECT_NEAR(out_length, in_length, 1e-9 * std::max(1.0, in_length));
  EXPECT_EQ(in_count, out_count);
}

void expect_valid_delaunay(const CarryRun& r) {
  EXPECT_EQ(test::validation_problems(r.out.mesh), "");
  EXPECT_TRUE(r.report.converged()) << to_string(r.report.status);
  EXPECT_TRUE(check_delaunay(r.out.mesh, r.out.positions).is_delaunay);
  EXPECT_TRUE(test::independent_check(r.out.mesh, r.out.positions).nld_interior == 0);
}

// --- locating output points on the input ------------------------------------

// Input faces by grid cell, to find the faces a point may lie in.
class Locator {
public:
  Locator(const HalfedgeMesh& mesh, const Positions& pos) : mesh_(mesh), pos_(pos) {
    const std::size_t nf = mesh.num_faces();
    lo_ = hi_ = pos.raw().front();
    for (const Vec3& x : pos.raw()) {
      lo_ = lo_.cwiseMin(x);
      hi_ = hi_.cwiseMax(x);
    }
    cell_ = (hi_ - lo_).maxCoeff() / std::max(1.0, std::cbrt(static_cast<double>(nf)));
    tol_ = 1e-9 * (hi_ - lo_).norm();
    for (std::uint32_t f = 0; f < nf; ++f) {
      Vec3 a = pos[mesh.face_vertices(Face(f))[0]], b = a;
      for (const Vertex v : mesh.face_vertices(Face(f))) {
        a = a.cwiseMin(pos[v]);
        b = b.cwiseMax(pos[v]);
      }
      const auto ca = cell(a - Vec3::Constant(tol_)), cb = cell(b + Vec3::Constant(tol_));
      for (int i = ca[0]; i <= cb[0]; ++i)
        for (int j = ca[1]; j <= cb[1]; ++j)
          for (int k = ca[2]; k <= cb[2]; ++k) grid_[{i, j, k}].push_back(f);
    }
  }
  // Input faces within the tolerance of x, with barycentric coordinates.
  std::vector<std::pair<Face, std::array<double, 3>>> find(const Vec3& x) const {
    std::vector<std::pair<Face, std::array<double, 3>>> out;
    const auto it = grid_.find(cell(x));
    if (it == grid_.end()) return out;
    for (const std::uint32_t f : it->second) {
      const auto fv = mesh_.face_vertices(Face(f));
      const Vec3 &a = pos_[fv[0]], &b = pos_[fv[1]], &c = pos_[fv[2]];
      const Vec3 n = (b - a).cross(c - a);
      const double n2 = n.squaredNorm();
      if (std::abs(n.dot(x - a)) / std::sqrt(n2) > tol_) continue;
      std::array<double, 3> w{n.dot((b - x).cross(c - x)) / n2, n.dot((c - x).cross(a - x)) / n2,
                              n.dot((a - x).cross(b - x)) / n2};
      const double scale = tol_ / std::sqrt(std::sqrt(n2));  // tolerance over the face size
      if (*std::min_element(w.begin(), w.end()) < -scale) continue;
      out.emplace_back(Face(f), w);
    }
    return out;
  }

private:
  std::array<int, 3> cell(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::floor((x[k] - lo_[k]) / cell_));
    return c;
  }
  const HalfedgeMesh& mesh_;
  const Positions& pos_;
  Vec3 lo_, hi_;
  double cell_ = 1, tol_ = 0;
  std::map<std::array<int, 3>, std::vector<std::uint32_t>> grid_;
};

std::vector<double> interpolate(const CornerAttribute& a, std::size_t f,
                                const std::array<double, 3>& w) {
  std::vector<double> out(a.width(), 0.0);
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < a.width(); ++k)
      out[k] += w[c] * a.values[a.corners[f][c] * a.width() + k];
  return out;
}

// Geometry-preserving runs: at random points of every output face, the
// output's interpolated UVs (corner and per-vertex) and its material equal
// the input's at the same point, on one of the input faces that hold it.
void expect_same_texture(const CarryRun& r, int samples_per_face = 2) {
  const Locator locate(r.in.mesh, r.in.positions);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0.05, 1.0);
  double worst = 0;
  std::size_t misses = 0;
  for (std::uint32_t f = 0; f < r.out.mesh.num_faces(); ++f) {
    const auto fv = r.out.mesh.face_vertices(Face(f));
    for (int s = 0; s < samples_per_face; ++s) {
      std::array<double, 3> w{uni(rng), uni(rng), uni(rng)};
      const double sum = w[0] + w[1] + w[2];
      for (double& x : w) x /= sum;
      const Vec3 x = w[0] * r.out.positions[fv[0]] + w[1] * r.out.positions[fv[1]] +
                     w[2] * r.out.positions[fv[2]];
      const auto candidates = locate.find(x);
      if (candidates.empty()) {
        if (misses < 3) ADD_FAILURE() << "miss at face " << f << " x " << x.transpose() << " verts " << fv[0].idx() << " " << fv[1].idx() << " " << fv[2].idx();
        ++misses;
        continue;
      }
      double best = 1e300;
      for (const auto& [g, wi] : candidates) {
        double err = 0;
        for (std::size_t k = 0; k < r.in_attrs.corner.size(); ++k) {
          if (r.in_attrs.corner[k].kind != AttributeKind::texcoord) continue;
          const auto a = interpolate(r.out_attrs.corner[k], f, w);
          const auto b = interpolate(r.in_attrs.corner[k], g.idx(), wi);
          for (std::size_t c = 0; c < a.size(); ++c) err = std::max(err, std::abs(a[c] - b[c]));
        }
        for (std::size_t k = 0; k < r.in_attrs.vertex.size(); ++k) {
          const VertexAttribute& a = r.out_attrs.vertex[k];
          const VertexAttribute& b = r.in_attrs.vertex[k];
          if (a.kind != AttributeKind::texcoord) continue;
          const auto gv = r.in.mesh.face_vertices(g);
          for (std::size_t c = 0; c < a.width(); ++c) {
            double va = 0, vb = 0;
            for (int i = 0; i < 3; ++i) {
              va += w[i] * a.values[fv[i].idx() * a.width() + c];
              vb += wi[i] * b.values[gv[i].idx() * b.width() + c];
            }
            err = std::max(err, std::abs(va - vb));
          }
        }
        if (!r.in_attrs.face_material.empty() &&
            r.in_attrs.face_material[g.idx()] != r.out_attrs.face_material[f])
          err = 1e300;
        best = std::min(best, err);
      }
      worst = std::max(worst, best);
    }
  }
  EXPECT_EQ(misses, 0u) << "sample points on no input face";
  EXPECT_LE(worst, 1e-9);
}

// --- cases -------------------------------------------------------------------

Case textured(TexturedFamily family, const GenerateOptions& o = {}) {
  TexturedMesh t = generate_textured(family, o);
  return {to_string(family), std::move(t.mesh), std::move(t.attributes)};
}

Case boxed(Family family, const GenerateOptions& o = {}) {
  IndexedMesh m = generate(family, o);
  MeshAttributes a = generate_attributes(m);
  return {std::string("box-") + to_string(family), std::move(m), std::move(a)};
}

// An OBJ's positions, triangles and corner vt / vn (a small reader for these
// two files, independent of src/io).
std::optional<Case> read_obj(const std::string& name) {
  const auto dir = test::shared_dir();
  if (!dir) return std::nullopt;
  std::ifstream in(*dir / "meshes" / name);
  if (!in) return std::nullopt;
  Case c{name, {}, {}};
  CornerAttribute uv, vn;
  uv.name = "texcoord";
  uv.channels = {"u", "v"};
  vn.name = "normal";
  vn.kind = AttributeKind::normal;
  vn.channels = {"nx", "ny", "nz"};
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      double x, y, z;
      s >> x >> y >> z;
      c.mesh.positions.emplace_back(x, y, z);
    } else if (tag == "vt") {
      double u, v;
      s >> u >> v;
      uv.values.insert(uv.values.end(), {u, v});
    } else if (tag == "vn") {
      double x, y, z;
      s >> x >> y >> z;
      vn.values.insert(vn.values.end(), {x, y, z});
    } else if (tag == "f") {
      Triangle t{};
      std::array<std::uint32_t, 3> tu{}, tn{};
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        s >> corner;
        unsigned a = 0, b = 0, n = 0;
        std::sscanf(corner.c_str(), "%u/%u/%u", &a, &b, &n);
        t[k] = a - 1;
        tu[k] = b - 1;
        tn[k] = n - 1;
      }
      c.mesh.triangles.push_back(t);
      uv.corners.push_back(tu);
      vn.corners.push_back(tn);
    }
  }
  c.attributes.corner.push_back(std::move(uv));
  if (!vn.values.empty()) c.attributes.corner.push_back(std::move(vn));
  return c;
}

const std::vector<std::pair<std::string, MakeDelaunayOptions>>& modes() {
  static const std::vector<std::pair<std::string, MakeDelaunayOptions>> m{
      {"swap", {}},
      {"preserve", {.preserve_geometry = true}},
      {"feature", {.feature_threshold = 0.9}},
  };
  return m;
}

std::vector<Case> generated_cases() {
  std::vector<Case> cases;
  cases.push_back(textured(TexturedFamily::cube));
  cases.push_back(textured(TexturedFamily::uv_sphere));
  cases.push_back(textured(TexturedFamily::uv_torus));
  cases.push_back(boxed(Family::noisy_sphere));
  cases.push_back(boxed(Family::bumpy_torus));
  cases.push_back(boxed(Family::hemisphere));
  return cases;
}

// --- tests ---------------------------------------------------------------------

TEST(SeamEdges, ValuesNotEntriesAndMaterials) {
  // diamond(0.5): faces (0,1,2) and (1,0,3) share the interior edge [0,1].
  const IndexedMesh d = test::diamond(0.5);
  const HalfedgeMesh mesh = HalfedgeMesh::from_triangles(4, d.triangles);
  const Edge shared = HalfedgeMesh::edge(mesh.find_halfedge(Vertex(0), Vertex(1)));
  MeshAttributes a;
  CornerAttribute uv;
  uv.channels = {"u", "v"};
  // Entries 0..5; 0/3 and 1/4 hold equal values.
  uv.values = {0, 0, 1, 0, 0.5, 1, 0, 0, 1, 0, 0.5, -1};
  uv.corners = {{0, 1, 2}, {4, 3, 5}};
  a.corner.push_back(uv);
  EXPECT_TRUE(seam_edges(mesh, a).empty()) << "equal values under different entries";
  a.corner[0].values[8] = 1.5;  // entry 4: vertex 1 on face 1
  EXPECT_EQ(seam_edges(mesh, a), std::vector<Edge>{shared});
  a.corner[0].values[8] = 1.0;
  a.materials = {"a", "b"};
  a.face_material = {0, 1};
  EXPECT_EQ(seam_edges(mesh, a), std::vector<Edge>{shared});
  a.face_material = {0, 0};
  EXPECT_TRUE(seam_edges(mesh, a).empty());
  a.face_material = {0};
  EXPECT_THROW((void)seam_edges(mesh, a), InputError);
  a.face_material = {0, 0};
  a.corner[0].corners[1][2] = 6;
  EXPECT_THROW((void)seam_edges(mesh, a), InputError);
}

TEST(Carry, EmptyAttributesIsThePlainRun) {
  const IndexedMesh m = generate(Family::torus_knot);
  auto a = test::build(m), b = test::build(m);
  MeshAttributes none;
  const MakeDelaunayReport ra = make_delaunay(a.mesh, a.positions);
  const MakeDelaunayReport rb = make_delaunay(b.mesh, b.positions, none);
  EXPECT_EQ(a.mesh.triangles(), b.mesh.triangles());
  EXPECT_EQ(a.positions.raw(), b.positions.raw());
  EXPECT_TRUE(rb.provenance.empty());
  EXPECT_EQ(ra.swaps, rb.swaps);
}

TEST(Carry, NoProvenanceThrows) {
  const Case c = textured(TexturedFamily::uv_sphere);
  auto a = test::build(c.mesh);
  const HalfedgeMesh input = a.mesh;
  const MakeDelaunayReport rep = make_delaunay(a.mesh, a.positions, {.preserve_geometry = true});
  ASSERT_GT(rep.vertices_added, 0u);
  EXPECT_THROW((void)carry_attributes(input, c.attributes, a.mesh, rep), InputError);
}

// Per-vertex fields affine in the position stay that function of the output
// positions in every mode (each added vertex is a weighted mean of earlier
// ones, positions and values alike).
TEST(Carry, AffineVertexFieldsEveryMode) {
  for (const Family family : {Family::noisy_sphere, Family::torus_knot, Family::planar_random,
                              Family::hemisphere, Family::cylinder}) {
    IndexedMesh m = generate(family);
    MeshAttributes a = generate_attributes(m, {.texcoords = false});
    VertexAttribute f;
    f.name = "quality";
    f.channels = {"q", "r"};
    for (const Vec3& p : m.positions) f.values.insert(f.values.end(), {p.x() + 2 * p.y() - 0.5 * p.z(), 3 - p.z()});
    a.vertex.push_back(f);
    for (const auto& [mode, options] : modes()) {
      SCOPED_TRACE(std::string(to_string(family)) + " " + mode);
      const CarryRun r = run({to_string(family), m, a}, options);
      expect_valid_delaunay(r);
      expect_attributes_kept(r);
      const VertexAttribute& q = r.out_attrs.vertex.back();
      for (std::size_t v = 0; v < r.out.mesh.num_vertices(); ++v) {
        const Vec3& p = r.out.positions[Vertex(static_cast<std::uint32_t>(v))];
        EXPECT_NEAR(q.values[2 * v], p.x() + 2 * p.y() - 0.5 * p.z(), 1e-9) << v;
        EXPECT_NEAR(q.values[2 * v + 1], 3 - p.z(), 1e-9) << v;
      }
      if (r.report.vertices_added > 0 && mode == "preserve" && family != Family::planar_random) {
        EXPECT_GT(r.carry.renormalised, 0u) << "interpolated normals are shorter than 1";
      }
    }
  }
}

// Float colours in 0..255 (some scanners write them so; an OFF file mixing
// integer and float colours reads so) are interpolated, not clamped to 1.
TEST(Carry, FloatColoursBeyondOneAreNotClampedToOne) {
  IndexedMesh m = generate(Family::torus_knot);
  MeshAttributes a;
  VertexAttribute c;
  c.name = "color";
  c.kind = AttributeKind::color;
  c.channels = {"red", "green", "blue"};
  c.type = ScalarType::float64;
  for (const Vec3& p : m.positions) c.values.insert(c.values.end(), {128 + 20 * p.x(), 128 + 20 * p.y(), 0.5});
  a.vertex.push_back(c);
  const CarryRun r = run({"torus-knot", m, a}, {});
  ASSERT_GT(r.report.vertices_added, 0u);
  const VertexAttribute& q = r.out_attrs.vertex.front();
  ASSERT_EQ(q.values.size(), 3 * r.out.mesh.num_vertices());
  EXPECT_EQ(std::memcmp(c.values.data(), q.values.data(), c.values.size() * sizeof(double)), 0);
  for (std::size_t v = 0; v < r.out.mesh.num_vertices(); ++v) {
    const Vec3& p = r.out.positions[Vertex(static_cast<std::uint32_t>(v))];
    EXPECT_NEAR(q.values[3 * v], 128 + 20 * p.x(), 1e-9) << v;
    EXPECT_NEAR(q.values[3 * v + 1], 128 + 20 * p.y(), 1e-9) << v;
  }
}

// Values with room for the added vertices (as the PLY and OFF readers leave)
// are carried in their own storage, to the same results as values without.
TEST(Carry, ValuesWithRoomCarryTheSame) {
  for (const Family family : {Family::noisy_sphere, Family::torus_knot, Family::hemisphere}) {
    IndexedMesh m = generate(family);
    MeshAttributes a = generate_attributes(m, {.texcoords = false});
    VertexAttribute c;
    c.name = "color";
    c.kind = AttributeKind::color;
    c.channels = {"red", "green", "blue"};
    for (const Vec3& p : m.positions) c.values.insert(c.values.end(), {128 + 20 * p.x(), 128 + 20 * p.y(), 0.5});
    a.vertex.push_back(c);
    for (const auto& [mode, options] : modes()) {
      SCOPED_TRACE(std::string(to_string(family)) + " " + mode);
      const CarryRun plain = run({to_string(family), m, a}, options);
      ASSERT_GT(plain.report.vertices_added, 0u);
      CarryRun r;
      r.out = test::build(m);
      r.out_attrs = a;
      std::vector<const double*> storage;
      for (VertexAttribute& v : r.out_attrs.vertex) {
        v.values.reserve(4 * v.values.size());
        storage.push_back(v.values.data());
      }
      r.report = make_delaunay(r.out.mesh, r.out.positions, r.out_attrs, options, &r.carry);
      ASSERT_EQ(r.out_attrs.vertex.size(), plain.out_attrs.vertex.size());
      for (std::size_t k = 0; k < storage.size(); ++k) {
        EXPECT_EQ(r.out_attrs.vertex[k].values, plain.out_attrs.vertex[k].values) << k;
        EXPECT_EQ(r.out_attrs.vertex[k].values.data(), storage[k]) << k;
      }
      EXPECT_EQ(r.carry.renormalised, plain.carry.renormalised);
      EXPECT_EQ(r.carry.clamped, plain.carry.clamped);
    }
  }
}

// Box-projected charts are affine in the position: every output corner's UV
// is its chart's projection of the vertex, the chart read off the face's
// atlas cell. A corner on the wrong side of a seam takes another chart's
// value and fails.
void expect_box_charts(const CarryRun& r, const Positions& in_pos) {
  const CornerAttribute& uv = r.out_attrs.corner.at(0);
  Vec3 lo = in_pos.raw().front(), hi = lo;
  for (const Vec3& x : in_pos.raw()) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  Vec3 size = hi - lo;
  for (int k = 0; k < 3; ++k)
    if (!(size[k] > 0)) size[k] = 1;
  for (std::uint32_t f = 0; f < r.out.mesh.num_faces(); ++f) {
    const auto fv = r.out.mesh.face_vertices(Face(f));
    const double* u0 = uv.values.data() + 2 * uv.corners[f][0];
    const int col = static_cast<int>(std::floor(3 * u0[0])), row = static_cast<int>(std::floor(2 * u0[1]));
    const int side = col + 3 * row, axis = side / 2, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int c = 0; c < 3; ++c) {
      const Vec3& p = r.out.positions[fv[c]];
      const double* x = uv.values.data() + 2 * uv.corners[f][c];
      EXPECT_NEAR(x[0], (col + 0.05 + 0.9 * (p[a1] - lo[a1]) / size[a1]) / 3, 1e-9) << f;
      EXPECT_NEAR(x[1], (row + 0.05 + 0.9 * (p[a2] - lo[a2]) / size[a2]) / 2, 1e-9) << f;
    }
  }
}

TEST(Carry, BoxChartsEveryMode) {
  for (const Family family : {Family::noisy_sphere, Family::bumpy_torus, Family::torus_knot,
                              Family::hemisphere}) {
    const Case c = boxed(family);
    ASSERT_FALSE(seam_edges(test::build(c.mesh).mesh, c.attributes).empty());
    for (const auto& [mode, options] : modes()) {
      SCOPED_TRACE(c.name + " " + mode);
      const CarryRun r = run(c, options);
      expect_valid_delaunay(r);
      expect_attributes_kept(r);
      expect_seams_kept(r);
      expect_box_charts(r, r.in.positions);
      EXPECT_TRUE(r.carry.warnings.empty());
    }
  }
}

// A current-edge record (the surface moved) whose end has two wedges (a
// vertex on a cube edge, where two charts meet): the new vertex takes the
// end's wedge in its own chart, also when a flip has taken it away from it.
// The report is made here by hand, as a run would make it.
TEST(Carry, CurrentEdgeEndOnASeam) {
  const Case c = textured(TexturedFamily::cube, {.resolution = 3});
  for (const bool flip : {false, true}) {
    SCOPED_TRACE(flip ? "flipped away" : "adjacent");
    CarryRun r;
    r.in = test::build(c.mesh);
    r.out = test::build(c.mesh);
    r.in_attrs = c.attributes;
    const std::vector<Edge> seams = seam_edges(r.in.mesh, c.attributes);
    const std::set<Edge> seam_set(seams.begin(), seams.end());
    std::set<std::uint32_t> on_seam;
    for (const Edge e : seams)
      for (int k = 0; k < 2; ++k) on_seam.insert(r.in.mesh.tip(HalfedgeMesh::halfedge(e, k)).idx());
    std::size_t made = 0;
    for (std::uint32_t e = 0; e < r.in.mesh.num_edges(); ++e) {
      const Halfedge h = HalfedgeMesh::halfedge(Edge(e));
      const Vertex p = r.in.mesh.tail(h), q = r.in.mesh.tip(h);
      if (seam_set.count(Edge(e)) || on_seam.count(p.idx()) + on_seam.count(q.idx()) != 1) continue;
      // Split the output's edge [p, q] (still there: only split edges change).
      const Halfedge g = r.out.mesh.find_halfedge(p, q);
      if (!g.is_valid()) continue;
      const Vec3 x = 0.5 * (r.out.positions[p] + r.out.positions[q]);
      const Halfedge into = split_edge(r.out.mesh, r.out.positions, HalfedgeMesh::edge(g), x);
      const Vertex m = r.out.mesh.tip(into);
      SurfacePoint sp;
      sp.vertex = m;
      sp.kind = SplitKind::feature;
      sp.on = SurfacePointOn::current_edge;
      sp.from = {p, q, Vertex()};
      sp.weights = {0.5, 0.5, 0.0};
      r.report.provenance.push_back(sp);
      const Vertex end = on_seam.count(p.idx()) ? p : q;
      if (flip) {
        const Edge pm = HalfedgeMesh::edge(r.out.mesh.find_halfedge(end, m));
        if (r.out.mesh.can_flip(pm)) r.out.mesh.flip(pm);
      }
      ++made;
    }
    ASSERT_GT(made, 50u);
    r.out_attrs = carry_attributes(r.in.mesh, c.attributes, r.out.mesh, r.report, &r.carry);
    EXPECT_TRUE(r.carry.warnings.empty());
    expect_attributes_kept(r);
    expect_seams_kept(r);
    expect_box_charts(r, r.in.positions);
  }
}

TEST(Carry, GeneratedTexturedEveryMode) {
  for (const Case& c : generated_cases()) {
    for (const auto& [mode, options] : modes()) {
      SCOPED_TRACE(c.name + " " + mode);
      const CarryRun r = run(c, options);
      expect_valid_delaunay(r);
      expect_attributes_kept(r);
      expect_seams_kept(r);
      if (options.preserve_geometry) expect_same_texture(r);
    }
  }
}

// A jittered planar grid (random diagonals, so planar flips to make) with a
// UV field that is not affine (u = x^2 + y): planar flips would change the
// texture; the overload fixes the kinks, so it stays. (On planar-random's
// slivers, every edge a kink, the refinement reaches the growth bound.)
TEST(Carry, NonAffineTextureOnAPlane) {
  const int n = 12;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  IndexedMesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const bool inside_i = i > 0 && i < n, inside_j = j > 0 && j < n;
      m.positions.emplace_back((i + (inside_i ? jitter(rng) : 0.0)) / n,
                               (j + (inside_j ? jitter(rng) : 0.0)) / n, 0.0);
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng() % 2) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  MeshAttributes a;
  VertexAttribute uv;
  uv.name = "texcoord";
  uv.kind = AttributeKind::texcoord;
  uv.channels = {"u", "v"};
  for (const Vec3& p : m.positions)
    uv.values.insert(uv.values.end(), {p.x() * p.x() + p.y(), p.y() * p.x()});
  a.vertex.push_back(uv);
  const CarryRun r = run({"grid", m, a}, {.preserve_geometry = true});
  expect_valid_delaunay(r);
  expect_same_texture(r, 4);
  // Without the attributes the same run flips: the kinks are what kept it.
  auto plain = test::build(m);
  EXPECT_GT(make_delaunay(plain.mesh, plain.positions, {.preserve_geometry = true}).swaps, 0u);
}

// Materials that do not follow the UV seams (two halves of the torus).
TEST(Carry, MaterialsFollowTheFaces) {
  Case c = textured(TexturedFamily::uv_torus);
  c.attributes.materials = {"left", "right"};
  for (const Triangle& t : c.mesh.triangles) {
    const double x = c.mesh.positions[t[0]].x() + c.mesh.positions[t[1]].x() + c.mesh.positions[t[2]].x();
    c.attributes.face_material.push_back(x > 0.3 ? 1u : 0u);
  }
  for (const auto& [mode, options] : modes()) {
    SCOPED_TRACE(mode);
    const CarryRun r = run(c, options);
    expect_valid_delaunay(r);
    expect_attributes_kept(r);
    expect_seams_kept(r);
    if (options.preserve_geometry) expect_same_texture(r);
  }
}

TEST(Carry, CorpusTexturedObj) {
  for (const std::string name : {"spot.obj", "cube_no_bottom.obj"}) {
    const std::optional<Case> c = read_obj(name);
    if (!c) GTEST_SKIP() << "../shared/meshes/" << name << " not found";
    for (const auto& [mode, options] : modes()) {
      SCOPED_TRACE(name + " " + mode);
      const CarryRun r = run(*c, options);
      expect_valid_delaunay(r);
      expect_attributes_kept(r);
      expect_seams_kept(r);
      if (options.preserve_geometry) expect_same_texture(r);
    }
  }
}

}  // namespace
}  // namespace delmesh
