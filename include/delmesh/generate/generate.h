#pragma once
/// \file
/// Procedural meshes for the demo, the tests and the benchmarks. Every family
/// is deterministic for a given seed on every platform (own RNG, no
/// std::distribution, own sin/cos, no FMA contraction): the same options give
/// bit-identical positions and triangles.
///
/// Every output is a connected, manifold, consistently oriented triangle mesh
/// (outward for closed surfaces, +z for the planar disk) with no repeated
/// vertex in a face, no two faces on the same vertex set, no coincident
/// vertex positions, no zero-area face, finite coordinates and no unreferenced
/// vertex. The special properties listed per family (NLD edges, 2-, 3- and
/// 4-exposed swap tets, obtuse boundary angles) hold at the default noise.
///
/// Per family, the options it reads (V = vertices, F = faces at the defaults):
///
/// | family        | resolution (default) | resolution2 (default) | other      | V / F      |
/// |---------------|----------------------|-----------------------|------------|------------|
/// | torus-knot    | rings (56)           | sides of the tube (8) | necks (3)  | 388 / 776  |
/// | noisy-sphere  | geodesic frequency 8 | -                     | spikes (6) | 648 / 1292 |
/// | thin-slab     | segments (10)        | -                     | -          | 34 / 64    |
/// | cylinder      | vertex rings (8)     | sectors (16)          | -          | 128 / 224  |
/// | planar-random | random points (200)  | -                     | -          | 204 / 402  |
/// | tetrahedron   | -                    | -                     | -          | 4 / 4      |
/// | hemisphere    | latitude rings (6)   | -                     | -          | 121 / 210  |
/// | bumpy-torus   | major segments (48)  | minor segments (16)   | bumps (12) | 768 / 1536 |
///
/// | family        | noise default | amplitude = noise x          | kind                |
/// |---------------|---------------|------------------------------|---------------------|
/// | torus-knot    | 0.05          | ring side                    | 3D jitter           |
/// | noisy-sphere  | 0.15          | mean edge length             | radial, std. dev.   |
/// | thin-slab     | 0.05          | thickness (0.1)              | 3D jitter           |
/// | cylinder      | 0.01          | chord of half a sector       | 3D jitter           |
/// | planar-random | -             | (not used)                   | -                   |
/// | tetrahedron   | 0.1           | base edge (~2)               | 3D jitter of shape  |
/// | hemisphere    | 0.05          | gap between rim and ring K-1 | radial, std. dev.   |
/// | bumpy-torus   | 0.05          | edge length                  | 3D jitter           |
///
/// A 3D jitter moves each coordinate uniformly within +-amplitude; radial noise
/// scales the distance from the centre by 1 + amplitude * g, with g close to
/// N(0, 1) (an Irwin-Hall sum) and clamped to [-3, 3].
///
/// `target_faces` is honoured by every family except the tetrahedron.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "delmesh/core/indexed_mesh.h"
#include "delmesh/core/mesh_attributes.h"

namespace delmesh {

/// The generator families.
enum class Family {
  /// A (2, 3) torus knot (trefoil) as a coarse tube: the demo (Table 1 "coarse
  /// knot": ~400 vertices, ~1200 edges). Closed, genus 1. Consecutive rings are
  /// staggered and every quad is split along its longer diagonal, so about a
  /// third of the edges are NLD. Each of `necks` thin necks, sampled by three
  /// vertices per ring, holds NLD edges whose opposing edge is a ring edge:
  /// 2-exposed swap tets (Section 4.2.4, Figure 4a).
  torus_knot,
  /// A geodesic (subdivided icosahedron) unit sphere with radial noise and
  /// `spikes` valence-three spikes: a face replaced by a fan around a vertex
  /// raised above it and leaning over one of its edges, so that the spike edge
  /// towards the opposite corner is NLD with the valence-three vertex in its
  /// swap tet: 3-exposed (Figure 4b, Figure 7). Closed, genus 0.
  noisy_sphere,
  /// A long thin closed prism (a fin: thickness 0.1, width 0.3, length 1 per
  /// segment) sampled by its three long edges only. The vertices of the sharp
  /// edge sit half a segment off the others, so each of its interior edges is
  /// NLD and its opposing edge is the short edge across the thickness, already
  /// in the mesh: 2-exposed. Closed, genus 0.
  thin_slab,
  /// An open unit cylinder (two boundary loops) as in Figure 1: alternate rings
  /// are rotated by half a sector, and every interior diamond of near-equal
  /// diagonals is triangulated with its longer, axial diagonal, which is NLD.
  cylinder,
  /// Random points in the unit square (z = 0) plus its 4 corners, triangulated
  /// by a sweep (long slivers) and then random flips: a non-Delaunay
  /// triangulation of the square, all triangles counter-clockwise (normals +z).
  /// Open, one boundary loop. Coordinates are multiples of 2^-24, so every
  /// orientation test while building is exact. O(n log n).
  planar_random,
  /// An irregular tetrahedron flattened so that at least one edge is NLD: the
  /// whole mesh is one swap tet, the 4-exposed case. Shape depends on the seed.
  tetrahedron,
  /// An open unit hemisphere (z >= 0, one boundary loop on z = 0) of latitude
  /// rings; the last ring sits close to the rim, so every boundary edge faces
  /// an obtuse angle (boundary splitting, Section 4.2.5). Radial noise.
  hemisphere,
  /// A torus (radii 1 and 0.4) with `bumps` random radial bumps and dents and
  /// randomly split quads. Closed, genus 1.
  bumpy_torus,
};

/// Family names as the CLI spells them: "torus-knot", "noisy-sphere",
/// "thin-slab", "cylinder", "planar-random", "tetrahedron", "hemisphere",
/// "bumpy-torus".
const char* to_string(Family family);
/// The family of a CLI name (exact spelling).
/// \throws InputError for an unknown name (the message lists the valid ones).
Family family_from_string(std::string_view name);
/// All families, in declaration order.
std::vector<Family> all_families();

/// Options shared by the families; each family documents which it reads (see
/// the table above). Usable with designated initializers, e.g.
/// `generate(Family::torus_knot, {.seed = 7, .noise = 0.0})`.
struct GenerateOptions {
  std::uint64_t seed = 1;  ///< random seed
  /// First resolution (per family, see the table); 0 = family default.
  int resolution = 0;
  /// Second resolution (torus-knot, cylinder, bumpy-torus: see the table);
  /// 0 = family default.
  int resolution2 = 0;
  /// Random perturbation amplitude relative to the feature size (the family's
  /// reference length, see the table); < 0 = family default. At most 1.
  double noise = -1.0;
  /// Target number of faces; when > 0 it overrides the resolutions (benchmarks).
  /// The result is within a few percent of it for torus-knot, noisy-sphere,
  /// planar-random, bumpy-torus, cylinder, hemisphere and thin-slab; the
  /// tetrahedron ignores it. At most 10^8.
  std::size_t target_faces = 0;
  /// torus-knot: number of thin necks (2-exposed swap tets); < 0 = default:
  /// 3, or 0 when target_faces > 0. Reduced if the knot has too few rings.
  int necks = -1;
  /// noisy-sphere: number of valence-three spikes (3-exposed swap tets); < 0 =
  /// default 6. Reduced if the sphere has too few faces.
  int spikes = -1;
  /// bumpy-torus: number of random bumps and dents; < 0 = default 12.
  int bumps = -1;
};

/// Generates a manifold, consistently oriented triangle mesh of the family.
/// \throws InputError for a negative resolution, a resolution below the
///   family's minimum (16 knot rings; 3 sides, sectors, torus segments or
///   points; 3 cylinder rings; 2 hemisphere rings or slab segments), a
///   non-finite noise or noise > 1, more than 1000 necks, spikes or bumps, or
///   target_faces or resolutions asking for more than 10^8 faces.
IndexedMesh generate(Family family, const GenerateOptions& options = {});

/// A mesh and what a textured file would carry with it.
struct TexturedMesh {
  IndexedMesh mesh;
  MeshAttributes attributes;
};

/// Textured families (generate_textured): UV charts with seams, per-vertex
/// normals and colours, as a modelling tool exports them. Each reads
/// `resolution`, `resolution2`, `noise` and `seed` of GenerateOptions (not
/// `target_faces`: give generate_attributes a generated mesh for that).
enum class TexturedFamily {
  /// A latitude-longitude unit sphere: `resolution` bands from pole to pole
  /// (default 12, at least 3), `resolution2` sectors (default 24, at least
  /// 3), each quad split along a random diagonal, radial noise (default
  /// 0.05 of the band height, Irwin-Hall). Corner UVs (u along the
  /// longitude, v from the south pole) cut along the meridian u = 0, whose
  /// vertices have two UVs, and at the poles, which have one per face.
  uv_sphere,
  /// A torus of radii 1 and 0.4: `resolution` major segments (default 32,
  /// at least 3), `resolution2` minor ones (default 12, at least 3), random
  /// diagonals, 3D jitter (default 0.05 of the minor segment). Corner UVs (u
  /// around the axis, v around the tube) cut along two circles: a vertex on
  /// one has two UVs, the vertex on both four.
  uv_torus,
  /// The cube [-1, 1]^3, each side a grid of `resolution` x `resolution`
  /// cells (default 4, at least 1) split along random diagonals, vertices
  /// moved within their side (default noise 0.3 of a cell; cube edges and
  /// corners stay on them), so the sides stay planar and hold NLD edges.
  /// One UV chart per side (the projection on it, so affine), laid out 3 x 2
  /// in [0, 1]^2: the 12 cube edges are seams. One material per axis
  /// ("x", "y", "z").
  cube,
};

/// "uv-sphere", "uv-torus", "cube".
const char* to_string(TexturedFamily family);

/// A textured mesh of the family, with the corner UVs it describes and
/// generate_attributes' normals and colours. Deterministic like generate().
/// \throws InputError for a resolution below the family's minimum or above
///   4096, or a noise that is not finite or above 1.
TexturedMesh generate_textured(TexturedFamily family, const GenerateOptions& options = {});

/// What generate_attributes makes.
struct AttributeOptions {
  /// Corner attribute "texcoord": a box projection, each face on the chart of
  /// its normal's dominant axis and sign (six charts, laid out 3 x 2 in
  /// [0, 1]^2, each the projection of the bounding box), so faces of
  /// different charts meet along seams. Affine in the position on each chart.
  bool texcoords = true;
  /// Vertex attribute "normal": area-weighted unit vertex normals.
  bool normals = true;
  /// Vertex attribute "color": RGB as uint8 (0..255), smooth functions of the
  /// position.
  bool colors = true;
};

/// Attributes for any mesh (e.g. a generated one, or horse.ply), for the
/// tests and the benchmarks. Deterministic like generate().
/// \pre every triangle indexes `mesh.positions`.
MeshAttributes generate_attributes(const IndexedMesh& mesh, const AttributeOptions& options = {});

}  // namespace delmesh
