#include "cases.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "delmesh/io/mesh_io.h"

#ifndef DELMESH_SHARED_DIR
#define DELMESH_SHARED_DIR "../shared"
#endif

namespace delmesh::bench {
namespace {

[[maybe_unused]] std::string size_label(std::size_t faces) {
  if (faces >= 1'000'000 && faces % 1'000'000 == 0) return std::to_string(faces / 1'000'000) + "M";
  if (faces >= 1'000 && faces % 1'000 == 0) return std::to_string(faces / 1'000) + "k";
  return std::to_string(faces);
}

bool is_mesh_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

std::map<std::string, std::unique_ptr<LoadedMesh>>& cache() {
  static std::map<std::string, std::unique_ptr<LoadedMesh>> c;
  return c;
}

std::optional<std::filesystem::path>& scratch_storage() {
  static std::optional<std::filesystem::path> dir;
  return dir;
}

}  // namespace

std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("DELMESH_SHARED"); env != nullptr && *env != '\0') return env;
  return DELMESH_SHARED_DIR;
}

std::vector<MeshCase> corpus_cases() {
  std::vector<MeshCase> cases;
  const std::filesystem::path root = shared_dir() / "meshes";
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) return cases;
  for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
       it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::filesystem::path& p = it->path();
    if (it->is_directory() && p.filename() == "bad") {
      it.disable_recursion_pending();  // hand-made broken inputs
      continue;
    }
    if (!it->is_regular_file() || !is_mesh_file(p)) continue;
    if (p.filename() == "cow.obj") continue;  // non-manifold vertex (MANIFEST.md)
    cases.push_back({std::filesystem::relative(p, root).generic_string(), p, std::nullopt, 0});
  }
  std::sort(cases.begin(), cases.end(),
            [](const MeshCase& a, const MeshCase& b) { return a.name < b.name; });
  return cases;
}

std::vector<MeshCase> generated_cases(const std::vector<Family>& families,
                                      const std::vector<std::size_t>& sizes) {
  std::vector<MeshCase> cases;
#ifdef DELMESH_BENCH_HAS_GENERATE
  for (const Family f : families)
    for (const std::size_t n : sizes)
      cases.push_back({std::string(to_string(f)) + "-" + size_label(n), {}, f, n});
#else
  (void)families;
  (void)sizes;
#endif
  return cases;
}

const LoadedMesh& load(const MeshCase& c) {
  auto& slot = cache()[c.name];
  if (slot) return *slot;
  auto m = std::make_unique<LoadedMesh>();
  if (c.family) {
#ifdef DELMESH_BENCH_HAS_GENERATE
    m->soup = generate(*c.family, {.target_faces = c.target_faces});
#else
    throw std::runtime_error("this build has no mesh generator (src/generate is a placeholder)");
#endif
    for (const char* ext : {".obj", ".ply"}) {
      const std::filesystem::path p = scratch_dir() / (c.name + ext);
      write_mesh(p, m->soup.positions, m->soup.triangles);
      m->files.push_back(p);
    }
  } else {
    m->soup = read_mesh(c.file).mesh;
    m->files.push_back(c.file);
  }
  m->mesh = HalfedgeMesh::from_triangles(m->soup.positions.size(), m->soup.triangles);
  // With the room a reader leaves for refinement (io_detail.h's with_room),
  // so that make_delaunay's copies grow as a `delmesh make` run does.
  std::vector<Vec3> points;
  points.reserve(m->soup.positions.size() + m->soup.positions.size() / 4);
  points.assign(m->soup.positions.begin(), m->soup.positions.end());
  m->positions = Positions(std::move(points));
  slot = std::move(m);
  return *slot;
}

const std::filesystem::path& scratch_dir() {
  auto& dir = scratch_storage();
  if (!dir) {
    const std::filesystem::path p =
        std::filesystem::temp_directory_path() / ("delmesh-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    dir = p;
  }
  return *dir;
}

void remove_scratch_dir() {
  auto& dir = scratch_storage();
  if (!dir) return;
  std::error_code ec;
  std::filesystem::remove_all(*dir, ec);
  dir.reset();
}

std::uintmax_t file_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t n = std::filesystem::file_size(path, ec);
  return ec ? 0 : n;
}

}  // namespace delmesh::bench
