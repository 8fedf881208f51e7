#pragma once
// Helpers for the I/O tests: random meshes with awkward coordinates, bitwise
// comparison, a byte builder for hand-made binary files, the shared corpus.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "delmesh/core/indexed_mesh.h"

namespace delmesh::io_test {

/// Whether one of `warnings` holds `phrase`; a failure lists them all.
inline ::testing::AssertionResult has_warning(const std::vector<std::string>& warnings,
                                       std::string_view phrase) {
  for (const std::string& w : warnings)
    if (w.find(phrase) != std::string::npos) return ::testing::AssertionSuccess();
  ::testing::AssertionResult failure = ::testing::AssertionFailure()
                                       << "no warning holds '" << phrase << "' among:";
  for (const std::string& w : warnings) failure << "\n  " << w;
  return failure;
}

/// $DELMESH_SHARED if set, else DELMESH_SHARED_DIR; nullopt if neither exists.
inline std::optional<std::filesystem::path> shared_dir() {
  if (const char* env = std::getenv("DELMESH_SHARED"); env != nullptr && *env != '\0') {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
#ifdef DELMESH_SHARED_DIR
  if (std::filesystem::is_directory(DELMESH_SHARED_DIR)) {
    return std::filesystem::path(DELMESH_SHARED_DIR);
  }
#endif
  return std::nullopt;
}

/// Coordinates that stress a number printer: denormals, extreme exponents,
/// negative zero, values that need 17 digits, random bit patterns.
inline std::vector<double> awkward_doubles(std::mt19937_64& rng, std::size_t count) {
  std::vector<double> v = {0.0,
                           -0.0,
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           std::nextafter(std::numeric_limits<double>::min(), 0.0),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::epsilon(),
                           0.1,
                           1.0 / 3.0,
                           1e-300,
                           -1e300,
                           5e-324,
                           2.2250738585072009e-308,
                           123456789012345678.0,
                           9007199254740993.0,
                           0.30000000000000004};
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_real_distribution<double> uniform(-10.0, 10.0);
  while (v.size() < count) {
    switch (v.size() % 3) {
      case 0: {  // any finite bit pattern, including denormals
        const double d = std::bit_cast<double>(bits(rng));
        if (std::isfinite(d)) v.push_back(d);
        break;
      }
      case 1: {  // denormal
        const double d = std::bit_cast<double>(bits(rng) & 0x800fffffffffffffULL);
        v.push_back(d);
        break;
      }
      default: v.push_back(uniform(rng)); break;
    }
  }
  return v;
}

/// A mesh over `n` vertices with awkward coordinates; every third vertex past
/// the first four is left unreferenced.
inline IndexedMesh random_mesh(std::uint64_t seed, std::size_t n) {
  std::mt19937_64 rng(seed);
  const std::vector<double> c = awkward_doubles(rng, 3 * n);
  IndexedMesh mesh;
  for (std::size_t i = 0; i < n; ++i) mesh.positions.emplace_back(c[3 * i], c[3 * i + 1], c[3 * i + 2]);
  std::vector<std::uint32_t> used;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i < 4 || i % 3 != 0) used.push_back(i);
  }
  std::uniform_int_distribution<std::size_t> pick(0, used.size() - 1);
  for (std::size_t f = 0; f < 2 * n; ++f) {
    mesh.triangles.push_back({used[pick(rng)], used[pick(rng)], used[pick(rng)]});
  }
  return mesh;
}

/// Bitwise equality of positions (so -0.0 != 0.0) and equality of faces.
inline void expect_identical(const IndexedMesh& a, const IndexedMesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.positions[i][k]),
                std::bit_cast<std::uint64_t>(b.positions[i][k]))
          << "vertex " << i << " coordinate " << k << ": " << a.positions[i][k] << " vs "
          << b.positions[i][k];
    }
  }
  for (std::size_t f = 0; f < a.triangles.size(); ++f) {
    ASSERT_EQ(a.triangles[f], b.triangles[f]) << "face " << f;
  }
}

/// Each coordinate rounded to float and back.
inline IndexedMesh rounded_to_float(IndexedMesh mesh) {
  for (auto& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      // volatile: GCC 12 at -O2 was seen to keep double denormals through a
      // vectorized double -> float -> double round trip.
      volatile float f = static_cast<float>(p[k]);
      p[k] = static_cast<double>(f);
    }
  }
  return mesh;
}

/// Appends values as bytes in a chosen byte order.
class Bytes {
public:
  explicit Bytes(bool big_endian = false) : big_(big_endian) {}
  template <class T>
  Bytes& put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    const bool host_big = std::endian::native == std::endian::big;
    if (host_big != big_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    data.append(b, sizeof(T));
    return *this;
  }
  Bytes& text(const std::string& s) {
    data += s;
    return *this;
  }
  std::string data;

private:
  bool big_;
};

/// A fresh empty folder under the system temp folder, removed at the end.
class TempDir {
public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("delmesh_io_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// Names of the files in the folder.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    return names;
  }

private:
  std::filesystem::path path_;
};

}  // namespace delmesh::io_test
