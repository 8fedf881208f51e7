#pragma once
// Helpers for the CLI tests: run the built delmesh binary as a subprocess,
// per-test temporary folders, file and JSON helpers.

#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "delmesh/geometry/vec.h"

namespace delmesh::cli_test {

namespace fs = std::filesystem;

/// What a run of the binary produced.
struct RunResult {
  int exit_code = -1;  ///< exit status, or 128 + signal if it was killed
  std::string out;
  std::string err;
  /// A one-line description for assertion messages.
  [[nodiscard]] std::string describe() const;
};

/// Runs `delmesh args...` with `cwd` as working directory (the current one if
/// empty); stdout and stderr are captured in full.
RunResult run_delmesh(const std::vector<std::string>& args, const fs::path& cwd = {});

/// For run_delmesh_with_stdout: the child runs with descriptor 1 closed.
inline constexpr int kClosedStdout = -2;

/// Same, with the child's stdout on the open descriptor `stdout_fd` (a pipe,
/// a device node, a file opened for appending) instead of captured, or closed
/// (kClosedStdout).
RunResult run_delmesh_with_stdout(const std::vector<std::string>& args, int stdout_fd);

/// Same, run as the user and group `user` (no supplementary groups); the
/// test must run as root.
RunResult run_delmesh_as(uid_t user, const std::vector<std::string>& args);

/// Same, with the child's address space limited to `bytes` (RLIMIT_AS): an
/// allocation past it fails as it does on a machine out of memory.
RunResult run_delmesh_limited(const std::vector<std::string>& args, std::size_t bytes);

/// ../shared/meshes (or $DELMESH_SHARED/meshes), nullopt if absent.
std::optional<fs::path> meshes_dir();

/// The mesh files (.obj .off .ply .stl) directly in `dir`, sorted.
std::vector<fs::path> mesh_files(const fs::path& dir);

/// Whole file as bytes ("" if it cannot be read).
std::string read_bytes(const fs::path& path);

/// Writes `text` to `path` (binary), failing the test on error.
void write_file(const fs::path& path, std::string_view text);

/// The files in `dir` (names only), sorted: to spot leftovers such as temp files.
std::vector<std::string> list_dir(const fs::path& dir);

/// A planar quad whose diagonal is not locally Delaunay (one swap fixes it),
/// as OBJ text.
std::string nld_diamond_obj();

/// Checks that the first `n` positions of `a` and `b` are bit-identical.
::testing::AssertionResult same_positions_prefix(const std::vector<Vec3>& a,
                                                 const std::vector<Vec3>& b, std::size_t n);

/// Case-insensitive substring test.
bool contains_ci(std::string_view haystack, std::string_view needle);

/// Parses JSON; fails the current test (and returns null) if it does not parse.
nlohmann::json parse_json(const std::string& text);

/// Looks up a dotted key ("angles.before.min"); nullptr if any part is missing.
const nlohmann::json* find_dotted(const nlohmann::json& j, std::string_view dotted);

/// A name usable as a gtest parameter name ("coarse/knot.off" -> "coarse_knot_off").
std::string param_name(std::string_view s);

/// A fresh temporary folder per test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  [[nodiscard]] const fs::path& tmp() const { return tmp_; }
  [[nodiscard]] fs::path tmp(std::string_view name) const { return tmp_ / name; }

 private:
  fs::path tmp_;
};

/// Skips the current test (GTEST_SKIP must run in the test body, so this is a macro).
#define DELMESH_REQUIRE_MESHES(var)                                                  \
  const auto var##_opt = ::delmesh::cli_test::meshes_dir();                          \
  if (!var##_opt) GTEST_SKIP() << "../shared/meshes not found (set DELMESH_SHARED)"; \
  const ::std::filesystem::path& var = *var##_opt

}  // namespace delmesh::cli_test
