// delmesh_attributes_study: what attributes cost a make_delaunay run. For
// each mesh and mode: the vertices added without attributes and with their
// seams fixed (the make_delaunay overload of delmesh/attributes/carry.h), and
// the wall time of both (median of --repeat runs, each on a fresh copy). A
// mesh is an OBJ file (its own `vt` / `vn` corner attributes are used, read
// by a small reader here) or, with --generated, a file or generator case
// given box-projected UVs, normals and colours (generate_attributes).
// Prints one tab-separated row per (mesh, mode) on stdout.
//
// With --parts, one row per (mesh, mode) of where the time goes instead:
// the input copy, seam_edges, the plain run, the run recording provenance,
// that with the seams fixed, and the whole overload (medians).
//
// With --per-vertex, the generated UVs are stored per vertex (each vertex
// takes the values of one of its corners), as from arrays: no seams.
//
// With --only none|plain|whole and --mode swap|preserve|feature-0.9, one call
// (or none: the setup only) and no output, for instruction counts: run under
// `valgrind --tool=callgrind` and subtract the setup's count.
//
// Usage: delmesh_attributes_study [--repeat N] [--generated] [--parts] [--per-vertex]
//                                 [--only PART --mode MODE] MESH...
//   MESH: a path, or gen:FAMILY:FACES (generate), or textured:FAMILY
//   (generate_textured).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "delmesh/attributes/carry.h"
#include "delmesh/generate/generate.h"
#include "delmesh/io/mesh_io.h"

namespace {

using namespace delmesh;

struct Input {
  IndexedMesh mesh;
  MeshAttributes attributes;
};

// Positions, triangles and corner vt / vn of a triangulated OBJ.
Input read_obj_with_corners(const std::string& path) {
  Input in;
  in.mesh = read_mesh(path).mesh;
  CornerAttribute uv, vn;
  uv.name = "texcoord";
  uv.channels = {"u", "v"};
  vn.name = "normal";
  vn.kind = AttributeKind::normal;
  vn.channels = {"nx", "ny", "nz"};
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "vt") {
      double u = 0, v = 0;
      s >> u >> v;
      uv.values.insert(uv.values.end(), {u, v});
    } else if (tag == "vn") {
      double x = 0, y = 0, z = 0;
      s >> x >> y >> z;
      vn.values.insert(vn.values.end(), {x, y, z});
    } else if (tag == "f") {
      std::array<std::uint32_t, 3> tu{}, tn{};
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        s >> corner;
        unsigned a = 0, b = 0, n = 0;
        std::sscanf(corner.c_str(), "%u/%u/%u", &a, &b, &n);
        tu[k] = b - 1;
        tn[k] = n - 1;
      }
      uv.corners.push_back(tu);
      vn.corners.push_back(tn);
    }
  }
  if (!uv.values.empty()) in.attributes.corner.push_back(std::move(uv));
  if (!vn.values.empty()) in.attributes.corner.push_back(std::move(vn));
  return in;
}

Input load(const std::string& name, bool generated, bool per_vertex) {
  Input in;
  if (name.rfind("gen:", 0) == 0) {
    const std::size_t colon = name.find(':', 4);
    const Family f = family_from_string(name.substr(4, colon - 4));
    GenerateOptions o;
    if (colon != std::string::npos) o.target_faces = std::stoul(name.substr(colon + 1));
    in.mesh = generate(f, o);
    generated = true;
  } else if (name.rfind("textured:", 0) == 0) {
    const std::string f = name.substr(9);
    const TexturedFamily family = f == "cube"        ? TexturedFamily::cube
                                  : f == "uv-sphere" ? TexturedFamily::uv_sphere
                                                     : TexturedFamily::uv_torus;
    TexturedMesh t = generate_textured(family);
    return {std::move(t.mesh), std::move(t.attributes)};
  } else if (!generated && name.size() > 4 && name.substr(name.size() - 4) == ".obj") {
    in = read_obj_with_corners(name);
  } else {
    in.mesh = read_mesh(name).mesh;
    generated = true;
  }
  if (generated) in.attributes = generate_attributes(in.mesh);
  if (per_vertex) {
    for (const CornerAttribute& c : in.attributes.corner) {
      VertexAttribute v;
      v.name = c.name;
      v.kind = c.kind;
      v.channels = c.channels;
      v.type = c.type;
      v.values.assign(in.mesh.positions.size() * c.width(), 0.0);
      for (std::size_t f = 0; f < in.mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k)
          std::copy_n(c.values.begin() + c.corners[f][k] * c.width(), c.width(),
                      v.values.begin() + in.mesh.triangles[f][k] * c.width());
      in.attributes.vertex.push_back(std::move(v));
    }
    in.attributes.corner.clear();
  }
  return in;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Mode {
  const char* name;
  MakeDelaunayOptions options;
};

// Median seconds of `part` over `repeat` calls, each given a fresh copy of
// the mesh, positions and attributes (not timed).
template <class Part>
double time_part(int repeat, const HalfedgeMesh& base, const Input& in, Part part) {
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    HalfedgeMesh m = base;
    Positions p(in.mesh.positions);
    MeshAttributes a = in.attributes;
    const auto t0 = std::chrono::steady_clock::now();
    part(m, p, a);
    t.push_back(seconds_since(t0));
  }
  return median(t);
}

void print_parts(const std::string& name, const Input& in, const HalfedgeMesh& base,
                 const Mode& mode, int repeat) {
  const std::vector<Edge> seams = seam_edges(base, in.attributes);
  MakeDelaunayOptions prov = mode.options;
  prov.record_provenance = true;
  MakeDelaunayOptions fixed = prov;
  fixed.fixed_edges = seams;
  const double copy = time_part(repeat, base, in, [](HalfedgeMesh& m, Positions&, MeshAttributes&) {
    const HalfedgeMesh c = m;
    if (c.num_faces() != m.num_faces()) std::abort();
  });
  const double find = time_part(repeat, base, in, [](HalfedgeMesh& m, Positions&, MeshAttributes& a) {
    if (seam_edges(m, a).size() > m.num_edges()) std::abort();
  });
  const auto run = [&](const MakeDelaunayOptions& o) {
    return time_part(repeat, base, in,
                     [&](HalfedgeMesh& m, Positions& p, MeshAttributes&) { make_delaunay(m, p, o); });
  };
  const double plain = run(mode.options), with_prov = run(prov), with_fixed = run(fixed);
  const double whole = time_part(repeat, base, in, [&](HalfedgeMesh& m, Positions& p, MeshAttributes& a) {
    make_delaunay(m, p, a, mode.options);
  });
  std::printf("%s\t%s\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.2f\n", name.c_str(), mode.name, copy,
              find, plain, with_prov, with_fixed, whole, whole / plain);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool generated = false, parts = false, per_vertex = false;
  std::string only, only_mode = "swap";
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--generated") {
      generated = true;
    } else if (a == "--parts") {
      parts = true;
    } else if (a == "--per-vertex") {
      per_vertex = true;
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--mode" && i + 1 < argc) {
      only_mode = argv[++i];
    } else {
      meshes.push_back(a);
    }
  }
  const std::vector<Mode> modes{{"swap", {}},
                                {"preserve", {.preserve_geometry = true}},
                                {"feature-0.9", {.feature_threshold = 0.9}}};
  if (parts && only.empty())
    std::printf("mesh\tmode\tcopy\tseam_edges\tplain\tprovenance\tprovenance_fixed\twhole\tratio\n");
  else if (only.empty())
    std::printf("mesh\tmode\tfaces\tseams\tadded_plain\tadded_attributes\tseconds_plain\t"
                "seconds_attributes\tratio\n");
  try {
    for (const std::string& name : meshes) {
      const Input in = load(name, generated, per_vertex);
      const HalfedgeMesh base =
          HalfedgeMesh::from_triangles(in.mesh.positions.size(), in.mesh.triangles);
      const std::size_t seams = seam_edges(base, in.attributes).size();
      for (const Mode& mode : modes) {
        if (!only.empty()) {
          if (only_mode != mode.name) continue;
          HalfedgeMesh m = base;
          Positions p(in.mesh.positions);
          MeshAttributes a = in.attributes;
          if (only == "plain") make_delaunay(m, p, mode.options);
          if (only == "whole") make_delaunay(m, p, a, mode.options);
          continue;
        }
        if (parts) {
          print_parts(name, in, base, mode, repeat);
          continue;
        }
        std::vector<double> plain, with;
        std::size_t added_plain = 0, added_with = 0;
        for (int r = 0; r < repeat; ++r) {
          HalfedgeMesh m = base;
          Positions p(in.mesh.positions);
          auto t0 = std::chrono::steady_clock::now();
          added_plain = make_delaunay(m, p, mode.options).vertices_added;
          plain.push_back(seconds_since(t0));
          HalfedgeMesh m2 = base;
          Positions p2(in.mesh.positions);
          MeshAttributes a = in.attributes;
          t0 = std::chrono::steady_clock::now();
          added_with = make_delaunay(m2, p2, a, mode.options).vertices_added;
          with.push_back(seconds_since(t0));
        }
        const double sp = median(plain), sw = median(with);
        std::printf("%s\t%s\t%zu\t%zu\t%zu\t%zu\t%.3f\t%.3f\t%.2f\n", name.c_str(), mode.name,
                    in.mesh.triangles.size(), seams, added_plain, added_with, sp, sw, sw / sp);
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delmesh_attributes_study: %s\n", e.what());
    return 1;
  }
  return 0;
}
