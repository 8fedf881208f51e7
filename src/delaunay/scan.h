#pragma once
// Internal: the exact scans of make_delaunay (Algorithm 1's loop condition),
// fused with the face statistics, since both visit every face.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "delmesh/geometry/mesh_geometry.h"
#include "delmesh/stats/angle_stats.h"

namespace delmesh::detail {

struct ScanResult {
  std::vector<std::uint32_t> nld;  ///< edges that need work, by increasing index
  SurfaceStats stats;              ///< of the whole mesh
  /// With ScanOptions::part_mult: the faces with vertices in two parts, by
  /// increasing index.
  std::vector<std::uint32_t> mixed;
};

/// A check of face f; `surely_proper` is true when the scan's filter has
/// certified that f's vertices are three distinct points not on a line (never
/// for a degenerate face), so that only an uncertified face needs exact tests.
using FaceCheck = std::function<void(Face f, bool surely_proper)>;

/// A second thread for the scans of one run, started before the first scan
/// is due. In a fresh process on the 2-vCPU machine of docs/benchmarks.md a
/// new thread began running 0.1 to 3 ms after it was made (the other vCPU
/// had to be woken), about as long as a scan of horse.ply takes, so a thread
/// made by the scan itself often came too late to take a share. The helper
/// waits spinning for a while when it starts, after each scan and after
/// expect_work(), and asleep otherwise. A scan it has not joined by the time
/// the caller is done runs without it.
/// Below this many edges a scan runs on the calling thread only.
inline constexpr std::size_t kScanTwoThreadsMinEdges = 20000;

class ScanHelper {
 public:
  ScanHelper();
  ~ScanHelper();
  ScanHelper(const ScanHelper&) = delete;
  ScanHelper& operator=(const ScanHelper&) = delete;
  /// A scan will come soon (within about 20 ms): wake up and spin.
  void expect_work();

  /// For scan_mesh: runs `work` on the helper once it gets there.
  void post(const std::function<void()>* work);
  /// For scan_mesh, after the caller's share: withdraws the work if the
  /// helper has not begun it, else waits until it is done.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ScanOptions {
  bool check_boundary = true;  ///< boundary edges with an obtuse corner are NLD
  /// Called for every face with a corner that is not certainly acute: a
  /// superset of the degenerate faces (two vertices at one point, or three on
  /// a line). Called from both threads, in increasing order within a chunk
  /// of faces. An exception ends its chunk; once every chunk is done, the
  /// lowest chunk's is rethrown.
  FaceCheck check_face;
  /// If not 0: list the faces whose vertices are not all in one part, where
  /// vertex v's part is (v * part_mult) >> 32 (the borders of the parallel
  /// swap pass's parts).
  std::uint64_t part_mult = 0;
  /// If set, the second thread of the scan (else one is made for it).
  ScanHelper* helper = nullptr;
};

/// Every edge that is not locally Delaunay by the exact predicate (boundary
/// edges only if `check_boundary`: obtuse opposite angle), and the face
/// statistics, in one pass over the faces. On meshes with 20000 edges or
/// more two threads take chunks of faces as they go; the result does not
/// depend on which took which.
ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, const ScanOptions& options);

/// Runs work(0) on the calling thread and work(1) on a second one, and
/// returns once both are done; an exception of either is rethrown (work(0)'s
/// first). The second thread starts on another CPU where there is one.
void run_on_two(const std::function<void(int)>& work);

}  // namespace delmesh::detail
