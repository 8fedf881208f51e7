#include "scan.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <exception>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

#include "delmesh/core/growth.h"
#include "delmesh/geometry/predicates.h"
#include "stats/face_stats.h"

namespace delmesh::detail {
namespace {

// Faces per chunk: small enough that a thread starting late (waking the
// second core took up to 2 ms in a fresh process here) only means the other
// takes more chunks; large enough that the per-chunk results cost nothing.
constexpr std::size_t kChunk = 4096;

// Faces ahead whose halfedges (twice this) and positions are prefetched: the
// loads of a face's corners waited on the cache (make_delaunay benchmark,
// interleaved: verify on armadillo.obj 7.3 -> 4.3 ms, igea.ply 12.9 -> 10.8;
// 16 faces measured a little better than 8, 32 like 16).
constexpr std::size_t kScanAhead = 16;

// Faces per block whose NLD candidates are decided together, and how many
// candidates ahead their far points are prefetched (scan_faces).
constexpr std::size_t kDecideBlock = 256, kDecideAhead = 8;

// One chunk's statistics, or the exception its face check threw. Written once
// per chunk, a cache line each (per-face writes to neighbouring results made
// the scans 40 % slower through false sharing).
struct alignas(64) ChunkResult {
  FaceStatsAccumulator stats;
  std::exception_ptr error;
  std::vector<std::uint32_t> mixed;
};

// An edge can be NLD only beside a corner whose cosine is not certainly
// positive (cot(alpha) + cot(beta) < 0 needs a negative term; a boundary
// edge needs an obtuse corner), so the predicate runs only for edges beside
// such a corner, from that corner's face; the statistics compute the corner
// dots anyway. An edge with two such corners is decided from both faces and
// listed once by scan_mesh.
void scan_faces(const HalfedgeMesh& m, const Positions& pos, const ScanOptions& opt,
                std::size_t begin, std::size_t end, ChunkResult& out,
                std::vector<std::uint64_t>& nld_bits) {
  FaceStatsAccumulator stats;
  auto first = [&](std::size_t i) { return m.halfedge(Face(static_cast<std::uint32_t>(i))); };
  // The edges beside a corner that is not certainly acute, decided after each
  // block of faces: the point across such an edge is three dependent reads
  // away and random in the arrays, so it is prefetched a few edges ahead
  // (decided face by face, each of those reads waited on the cache).
  std::array<Halfedge, 3 * kDecideBlock> pending;
  auto decide = [&](std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (i + kDecideAhead < n) m.prefetch(m.next(HalfedgeMesh::twin(pending[i + kDecideAhead])));
      if (i + kDecideAhead / 2 < n) {
        const Halfedge t = HalfedgeMesh::twin(pending[i + kDecideAhead / 2]);
        if (!m.is_boundary(t)) __builtin_prefetch(&pos[m.tip(m.next(t))]);
      }
      // h runs p -> q; the apex of its face is u.
      const Halfedge h = pending[i], t = HalfedgeMesh::twin(h);
      const Vec3 &p = pos[m.tail(h)], &q = pos[m.tip(h)], &u = pos[m.tip(m.next(h))];
      bool ld = true;
      if (m.is_boundary(t)) {
        ld = !opt.check_boundary || cot_sign(p, q, u) != Sign::negative;
      } else {
        ld = delaunay_sign(p, q, u, pos[m.tip(m.next(t))]) != Sign::negative;
      }
      if (!ld) {
        // Both threads may set bits of one word (edges of neighbouring chunks).
        const std::uint32_t e = HalfedgeMesh::edge(h).idx();
        std::atomic_ref<std::uint64_t>(nld_bits[e >> 6])
            .fetch_or(std::uint64_t{1} << (e & 63), std::memory_order_relaxed);
      }
    }
  };
  std::size_t np = 0;
  for (std::size_t f = begin; f < end; ++f) {
    // Each stage one link further, for a nearer face: its first halfedge;
    // the next one and two corners; the third corner.
    if (f + 2 * kScanAhead < end) m.prefetch(first(f + 2 * kScanAhead));
    if (f + kScanAhead < end) {
      const Halfedge g = first(f + kScanAhead);
      m.prefetch(m.next(g));
      __builtin_prefetch(&pos[m.tail(g)]);
      __builtin_prefetch(&pos[m.tip(g)]);
    }
    if (f + kScanAhead / 2 < end)
      __builtin_prefetch(&pos[m.tip(m.next(first(f + kScanAhead / 2)))]);
    const Halfedge hs[3] = {first(f), m.next(hs[0]), m.next(hs[1])};
    const Vec3* v[3] = {&pos[m.tail(hs[0])], &pos[m.tip(hs[0])], &pos[m.tip(hs[1])]};
    if (opt.part_mult != 0) {
      auto part = [&](Vertex x) { return (std::uint64_t{x.idx()} * opt.part_mult) >> 32; };
      const std::uint64_t p0 = part(m.tail(hs[0]));
      if (part(m.tip(hs[0])) != p0 || part(m.tip(hs[1])) != p0)
        out.mixed.push_back(static_cast<std::uint32_t>(f));
    }
    const unsigned mask = stats.add(hs[0], hs[1], hs[2], *v[0], *v[1], *v[2]);
    const unsigned acute = mask & FaceStatsAccumulator::kAcuteCorners;
    if (acute != 0b111u) {
      // Degenerate faces have a corner that is not certainly acute too.
      if (opt.check_face)
        opt.check_face(Face(static_cast<std::uint32_t>(f)),
                       (mask & FaceStatsAccumulator::kSurelyProper) != 0);
      for (int k = 0; k < 3; ++k)
        if (((acute >> k) & 1u) == 0) pending[np++] = hs[k];
    }
    if ((f - begin) % kDecideBlock == kDecideBlock - 1) {
      decide(np);
      np = 0;
    }
  }
  decide(np);
  out.stats = stats;
}

// The CPUs the second thread may use: those of the process but the one the
// calling thread runs on, when there is another (else it is not restricted).
// A fresh process's new thread often started on the caller's CPU, and the two
// then shared one core for milliseconds (docs/design.md). Once the caller is
// done and waits, the thread may use every CPU again, so that a thread that
// has not started yet (its CPU busy with another process) need not wait for
// that CPU.
class OtherCpus {
 public:
  OtherCpus() {
#if defined(__linux__)
    const int here = sched_getcpu();
    if (here < 0 || here >= CPU_SETSIZE || sched_getaffinity(0, sizeof all_, &all_) != 0) return;
    others_ = all_;
    CPU_CLR(here, &others_);
    valid_ = CPU_COUNT(&others_) > 0;
#endif
  }
  // Restricts `t` to the other CPUs; a failure changes nothing.
  void exclude_caller(std::thread& t) const { set(t, false); }
  // Gives `t` every CPU of the process again.
  void include_all(std::thread& t) const { set(t, true); }

 private:
  void set(std::thread& t, bool all) const {
#if defined(__linux__)
    if (valid_) (void)pthread_setaffinity_np(t.native_handle(), sizeof all_, all ? &all_ : &others_);
#else
    (void)t;
    (void)all;
#endif
  }

#if defined(__linux__)
  cpu_set_t all_{}, others_{};
#endif
  bool valid_ = false;
};

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

// The state machine of the helper: the caller moves idle -> spin
// (expect_work) and idle/spin -> work (post), and takes work back to idle
// if the helper has not claimed it (finish); the helper claims work -> busy
// and ends busy -> idle.
struct ScanHelper::Impl {
  enum : int { kIdle, kSpin, kWork, kBusy, kStop };
  using Clock = std::chrono::steady_clock;
  // How long the helper spins before it sleeps: once started (the first
  // scan follows within about a millisecond), after expect_work (the
  // pruning of horse.ply takes about one), after a scan (a scan that missed
  // edges is followed by another).
  static constexpr auto kStartSpin = std::chrono::milliseconds(10);
  static constexpr auto kExpectSpin = std::chrono::milliseconds(20);
  static constexpr auto kAfterSpin = std::chrono::microseconds(500);

  std::atomic<int> cmd{kIdle};
  const std::function<void()>* work = nullptr;
  OtherCpus cpus;
  std::thread thread;

  void loop() {
    Clock::time_point spin_until = Clock::now() + kStartSpin;
    for (;;) {
      int c = cmd.load(std::memory_order_acquire);
      switch (c) {
        case kIdle:
          if (Clock::now() < spin_until) {
            for (int i = 0; i < 64; ++i) cpu_relax();
          } else {
            cmd.wait(kIdle, std::memory_order_acquire);
          }
          break;
        case kSpin:
          if (cmd.compare_exchange_strong(c, kIdle, std::memory_order_acq_rel))
            spin_until = Clock::now() + kExpectSpin;
          break;
        case kWork:
          if (cmd.compare_exchange_strong(c, kBusy, std::memory_order_acq_rel)) {
            (*work)();  // catches its own exceptions (scan_mesh)
            cmd.store(kIdle, std::memory_order_release);
            cmd.notify_all();
            spin_until = Clock::now() + kAfterSpin;
          }
          break;
        case kStop:
          return;
        default:
          break;
      }
    }
  }
};

ScanHelper::ScanHelper() : impl_(std::make_unique<Impl>()) {
  impl_->thread = std::thread([impl = impl_.get()] { impl->loop(); });
  impl_->cpus.exclude_caller(impl_->thread);
}

ScanHelper::~ScanHelper() {
  impl_->cmd.store(Impl::kStop, std::memory_order_release);
  impl_->cmd.notify_all();
  // A helper that has not started yet may then run on the caller's CPU.
  impl_->cpus.include_all(impl_->thread);
  impl_->thread.join();
}

void ScanHelper::expect_work() {
  int idle = Impl::kIdle;
  if (impl_->cmd.compare_exchange_strong(idle, Impl::kSpin, std::memory_order_acq_rel))
    impl_->cmd.notify_all();
}

void ScanHelper::post(const std::function<void()>* work) {
  // The caller may have moved to another CPU since the last scan.
  impl_->cpus = OtherCpus();
  impl_->cpus.exclude_caller(impl_->thread);
  impl_->work = work;
  impl_->cmd.store(Impl::kWork, std::memory_order_release);
  impl_->cmd.notify_all();
}

void ScanHelper::finish() {
  int c = Impl::kWork;
  if (impl_->cmd.compare_exchange_strong(c, Impl::kIdle, std::memory_order_acq_rel)) return;
  // Claimed: the helper is on its last chunk, which is short.
  while ((c = impl_->cmd.load(std::memory_order_acquire)) == Impl::kBusy) {
    for (int i = 0; i < 64 && impl_->cmd.load(std::memory_order_relaxed) == Impl::kBusy; ++i)
      cpu_relax();
  }
}

ScanResult scan_mesh(const HalfedgeMesh& mesh, const Positions& pos, const ScanOptions& options) {
  const std::size_t nf = mesh.num_faces();
  const std::size_t num_chunks = (nf + kChunk - 1) / kChunk;
  std::vector<ChunkResult> chunks(num_chunks);
  std::atomic<std::size_t> next{0};
  // A bit per edge, set by whichever face decides it NLD: the edges come out
  // by increasing index (the order of an edge-by-edge scan), each once, and
  // the threads need no lists of their own (a sort of such lists was 7 % of a
  // make on a torus-knot mesh, where a third of the edges are NLD; growing
  // them cost page faults).
  std::vector<std::uint64_t> bits((mesh.num_edges() + 63) / 64, 0);
  auto work = [&] {
    for (std::size_t c = next.fetch_add(1); c < num_chunks; c = next.fetch_add(1)) {
      try {
        scan_faces(mesh, pos, options, c * kChunk, std::min(nf, (c + 1) * kChunk), chunks[c], bits);
      } catch (...) {
        chunks[c].error = std::current_exception();
      }
    }
  };
  // A plain thread rather than TBB: one fork needs no scheduler, and TBB's
  // start-up (its allocator, its worker) adds 0.7 MB to the peak memory of a
  // `delmesh make` run.
  if (mesh.num_edges() < kScanTwoThreadsMinEdges) {
    work();
  } else if (options.helper != nullptr) {
    const std::function<void()> shared = work;
    options.helper->post(&shared);
    work();
    options.helper->finish();
  } else {
    const OtherCpus cpus;
    std::thread other(work);
    cpus.exclude_caller(other);
    work();
    cpus.include_all(other);
    other.join();
  }
  // Merged in face order, whichever thread took a chunk: the same result on
  // every run, and the lowest refused face is the one reported.
  FaceStatsAccumulator stats;
  std::vector<std::uint32_t> mixed;
  for (const ChunkResult& c : chunks) {
    if (c.error) std::rethrow_exception(c.error);
    stats.merge(c.stats);
    mixed.insert(mixed.end(), c.mixed.begin(), c.mixed.end());
  }
  std::size_t count = 0;
  for (const std::uint64_t b : bits) count += static_cast<std::size_t>(std::popcount(b));
  std::vector<std::uint32_t> nld;
  reserve_huge(nld, count);
  for (std::size_t w = 0; w < bits.size(); ++w)
    for (std::uint64_t b = bits[w]; b != 0; b &= b - 1)
      nld.push_back(static_cast<std::uint32_t>(64 * w + std::countr_zero(b)));
  return {std::move(nld), stats.finish(mesh, pos), std::move(mixed)};
}

void run_on_two(const std::function<void(int)>& work) {
  std::exception_ptr errors[2];
  auto guarded = [&](int i) {
    try {
      work(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  const OtherCpus cpus;
  std::thread other(guarded, 1);
  cpus.exclude_caller(other);
  guarded(0);
  cpus.include_all(other);
  other.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace delmesh::detail
