// libFuzzer target: the array entry points the Python module calls
// (delmesh/arrays.h) on arrays the bytes build, as a caller could pass them:
// any length (not a multiple of 3), NaNs, infinities, huge, tiny and
// subnormal values, indices out of range, repeated, or of a non-manifold or
// badly oriented mesh.
//
// Input: byte 0 picks the function and its options, byte 1 the number of
// doubles (0..255, not always a multiple of 3); then per double a byte: a
// small grid value (int8 / 8) or, by its top bits, a special value; then the
// indices, a byte each (mod n + 3, so some are out of range), or 0xff then
// four bytes for a raw 32-bit index.
// Contract: only delmesh::InputError or TopologyError (both delmesh::Error)
// escapes; make_delaunay's output arrays hold the input's xyz first, bit for
// bit, and indices in range; the operators' outputs have their documented
// sizes.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "delmesh/arrays.h"
#include "delmesh/core/errors.h"

namespace {

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_arrays: %s\n", what);
  std::abort();
}

double value(std::uint8_t b) {
  switch (b >> 5) {
    case 7: {
      static constexpr double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::infinity(),
                                            -std::numeric_limits<double>::infinity(),
                                            std::numeric_limits<double>::max(),
                                            std::numeric_limits<double>::denorm_min(),
                                            -0.0,
                                            1e300,
                                            1e-300};
      return specials[b & 7u];
    }
    case 6:
      return std::ldexp(static_cast<double>(b & 31u), 900);  // huge, finite
    default:
      return static_cast<double>(static_cast<std::int8_t>(b << 1)) / 16;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  std::size_t at = 0;
  auto next = [&]() -> std::uint8_t { return at < size ? data[at++] : 0; };
  const std::uint8_t what = next(), count = next();
  std::vector<double> xyz;
  for (std::size_t i = 0; i < count; ++i) xyz.push_back(value(next()));
  const std::size_t n = xyz.size() / 3;
  std::vector<std::uint32_t> tri;
  while (at < size && tri.size() < 3 * 200) {
    const std::uint8_t b = next();
    if (b == 0xff) {
      std::uint32_t raw = 0;
      for (int k = 0; k < 4; ++k) raw = raw << 8 | next();
      tri.push_back(raw);
    } else {
      tri.push_back(static_cast<std::uint32_t>(b % (n + 3)));
    }
  }
  try {
    switch (what % 6) {
      case 0: {
        delmesh::MakeDelaunayOptions o;
        o.preserve_geometry = (what & 0x08u) != 0;
        if (what & 0x10u) o.feature_threshold = 0.5;
        if (o.preserve_geometry && (what & 0x20u)) o.tolerance = 0.01;
        o.boundary = (what & 0x40u) ? delmesh::BoundaryMode::keep : delmesh::BoundaryMode::split;
        o.max_operations = 2000;
        const delmesh::MakeDelaunayArraysResult r = delmesh::make_delaunay(xyz, tri, o);
        if (r.mesh.xyz.size() < xyz.size() || r.mesh.xyz.size() % 3 != 0)
          bug("make_delaunay returned fewer coordinates than it was given");
        for (std::size_t i = 0; i < xyz.size(); ++i)
          if (std::bit_cast<std::uint64_t>(r.mesh.xyz[i]) != std::bit_cast<std::uint64_t>(xyz[i]))
            bug("an input coordinate changed");
        for (const std::uint32_t t : r.mesh.triangles)
          if (t >= r.mesh.num_vertices()) bug("an output index is out of range");
        break;
      }
      case 1:
        (void)delmesh::check_delaunay(
            xyz, tri, (what & 0x40u) ? delmesh::BoundaryMode::keep : delmesh::BoundaryMode::split);
        break;
      case 2: {
        delmesh::OperatorOptions oo;
        oo.intrinsic = (what & 0x08u) != 0;
        const delmesh::CsrMatrix L = delmesh::cotan_laplacian(xyz, tri, oo);
        if (L.rows != n || L.cols != n || L.row_starts.size() != n + 1 ||
            L.columns.size() != L.values.size())
          bug("the Laplacian's arrays do not have their sizes");
        break;
      }
      case 3: {
        delmesh::OperatorOptions oo;
        oo.intrinsic = (what & 0x08u) != 0;
        if (delmesh::lumped_mass(xyz, tri, oo).size() != n) bug("not one mass per vertex");
        break;
      }
      case 4:
        if (delmesh::voronoi_areas(xyz, tri).size() != n) bug("not one Voronoi area per vertex");
        break;
      default: {
        delmesh::IntrinsicOptions io;
        io.max_flips = 2000;
        const delmesh::IntrinsicArraysResult r = delmesh::intrinsic_delaunay(xyz, tri, io);
        if (r.lengths.size() != r.triangles.size()) bug("not three lengths per face");
        break;
      }
    }
  } catch (const delmesh::Error&) {
    // refused with a message: fine
  }
  return 0;
}
