// Times mesh_distance: 10^6 face samples per direction between the coarse
// horse (998 faces) and the full horse (96966 faces) of the shared corpus,
// so the forward direction is 10^6 samples against a 10^5-face mesh.
// Not a test; run by hand:
//   distance_timing [A B [samples [repeats]]]

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "delmesh/io/mesh_io.h"
#include "delmesh/stats/distance.h"
#include "support/fixtures.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  fs::path a_path, b_path;
  if (argc >= 3) {
    a_path = argv[1];
    b_path = argv[2];
  } else {
    const auto shared = delmesh::test::shared_dir();
    if (!shared) {
      std::fprintf(stderr, "no shared folder: pass two mesh paths\n");
      return 2;
    }
    a_path = *shared / "meshes" / "coarse" / "horse_coarse.off";
    b_path = *shared / "meshes" / "horse.ply";
  }
  const std::size_t samples = argc >= 4 ? std::strtoull(argv[3], nullptr, 10) : 1000000;
  const int repeats = argc >= 5 ? std::atoi(argv[4]) : 3;

  const delmesh::ReadResult a = delmesh::read_mesh(a_path);
  const delmesh::ReadResult b = delmesh::read_mesh(b_path);
  std::printf("A %s: %zu faces; B %s: %zu faces; %zu face samples per direction\n",
              a_path.string().c_str(), a.mesh.triangles.size(), b_path.string().c_str(),
              b.mesh.triangles.size(), samples);
  for (int run = 0; run < repeats; ++run) {
    const delmesh::DistanceReport r =
        delmesh::mesh_distance(a.mesh.positions, a.mesh.triangles, b.mesh.positions,
                               b.mesh.triangles, {.samples = samples});
    const auto total = static_cast<double>(r.forward.samples + r.backward.samples);
    std::printf(
        "run %d: %.3f s for %zu + %zu samples (%.2f us per sample); hausdorff %.6g (%.4f%%), "
        "forward max %.6g mean %.6g, backward max %.6g mean %.6g\n",
        run, r.seconds, r.forward.samples, r.backward.samples, 1e6 * r.seconds / total, r.hausdorff,
        r.hausdorff_pct, r.forward.max, r.forward.mean, r.backward.max, r.backward.mean);
  }
  return 0;
}
