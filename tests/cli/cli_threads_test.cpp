// delmesh make/table --threads N: the output file and the stats' counts are
// the same for every N (1, 2, 3, 8: more than the CPUs here), on a mesh large
// enough for the parallel first pass and in the preserving mode; a negative
// N is a usage error with nothing written.

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "support/sanitized.h"

namespace delmesh::cli_test {
namespace {

using cli_threads = CliTest;  // suite names start with "cli" for ctest -R cli

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(cli_threads, EveryThreadCountWritesTheSameFiles) {
  const fs::path in = tmp("knot.ply");
  // Over 100 000 edges with over 16 384 NLD ones: the first pass runs in parts.
  ASSERT_EQ(
      run_delmesh({"generate", "torus-knot", "--faces", "80000", "-o", in.string()}).exit_code, 0);
  for (const char* mode : {"", "--preserve-geometry"}) {
    SCOPED_TRACE(mode);
    std::string first;
    nlohmann::json first_stats;
    // Under ASan 1 and 3 only (the main stage runs all four).
    const std::vector<const char*> counts = test::kSanitized
                                                ? std::vector<const char*>{"1", "3"}
                                                : std::vector<const char*>{"1", "2", "3", "8"};
    for (const char* threads : counts) {
      SCOPED_TRACE(threads);
      const fs::path out = tmp(std::string("out") + threads + ".ply");
      const fs::path stats = tmp(std::string("stats") + threads + ".json");
      std::vector<std::string> args{"make",      in.string(), "-o",      out.string(),  "--quiet",
                                    "--threads", threads,     "--stats", stats.string()};
      if (*mode) args.emplace_back(mode);
      ASSERT_EQ(run_delmesh(args).exit_code, 0);
      nlohmann::json j = nlohmann::json::parse(bytes(stats));
      j.erase("seconds");
      j.erase("output_path");
      j.erase("stats_path");
      if (first.empty()) {
        first = bytes(out);
        first_stats = j;
        if (!*mode) {
          EXPECT_GT(j.at("parallel_swaps").get<std::size_t>(), 0u);
        }
        continue;
      }
      EXPECT_EQ(bytes(out), first);
      EXPECT_EQ(j.at("swaps"), first_stats.at("swaps"));
      EXPECT_EQ(j.at("parallel_swaps"), first_stats.at("parallel_swaps"));
      EXPECT_EQ(j.at("output"), first_stats.at("output"));
      EXPECT_EQ(j.at("angles"), first_stats.at("angles"));
    }
  }
}

TEST_F(cli_threads, NegativeCountIsAUsageError) {
  const fs::path in = tmp("t.obj"), out = tmp("out.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", in.string()}).exit_code, 0);
  EXPECT_EQ(run_delmesh({"make", in.string(), "-o", out.string(), "--threads", "-1"}).exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_delmesh({"table", in.string(), "--threads", "x"}).exit_code, 2);
}

// From a review: --threads 99999 made TBB start threads until
// pthread_create failed (abort, exit 134), and 10^9 allocated 7.8 GB first.
// Above 4 threads per CPU (at least 64) the count is capped: the same files.
TEST_F(cli_threads, HugeCountsAreCappedNotFatal) {
  const fs::path in = tmp("t.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", in.string()}).exit_code, 0);
  const fs::path one = tmp("one.obj");
  ASSERT_EQ(
      run_delmesh({"make", in.string(), "-q", "-o", one.string(), "--threads", "1"}).exit_code, 0);
  for (const char* n : {"99999", "1000000000"}) {
    const fs::path out = tmp(std::string("out-") + n + ".obj");
    const RunResult r =
        run_delmesh({"make", in.string(), "-q", "-o", out.string(), "--threads", n});
    EXPECT_EQ(r.exit_code, 0) << n << ": " << r.describe();
    EXPECT_EQ(bytes(out), bytes(one)) << n;
  }
}

}  // namespace
}  // namespace delmesh::cli_test
