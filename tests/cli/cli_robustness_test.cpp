// Runs that end badly from outside: results that cannot reach stdout, and a
// run killed by a signal while it writes.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_util.h"

namespace delmesh::cli_test {
namespace {

using cli_robustness = CliTest;

// Starts `delmesh args...` with stdout and stderr sent to the given files.
pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> storage{DELMESH_EXE};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_fd);
  ::close(err_fd);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

// Whether `pid` has a file open in `dir`: its temporary output, named or not
// (an unnamed one shows in /proc as `DIR/#INODE (deleted)`).
bool writing_into(pid_t pid, const fs::path& dir) {
  const std::string prefix = fs::canonical(dir).string() + "/";
  std::error_code ec;
  for (fs::directory_iterator it("/proc/" + std::to_string(pid) + "/fd", ec), end; !ec && it != end;
       it.increment(ec)) {
    std::error_code ignored;
    if (fs::read_symlink(it->path(), ignored).string().starts_with(prefix)) return true;
  }
  return false;
}

TEST_F(cli_robustness, ResultsThatCannotReachStdoutExit1) {
  const fs::path mesh = tmp("tet.obj");
  ASSERT_EQ(run_delmesh({"generate", "tetrahedron", "-o", mesh.string()}).exit_code, 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"check", mesh.string(), "--json"},
        std::vector<std::string>{"distance", mesh.string(), mesh.string(), "--json"},
        std::vector<std::string>{"generate", "--list"}, std::vector<std::string>{"--help"},
        std::vector<std::string>{"make", "--help"}, std::vector<std::string>{"--version"}}) {
    const pid_t pid = spawn(args, "/dev/full", tmp("err.txt"));
    EXPECT_EQ(wait_for(pid), 1) << args[0];
    EXPECT_TRUE(contains_ci(read_bytes(tmp("err.txt")), "cannot write to standard output"))
        << read_bytes(tmp("err.txt"));
  }
}

// The signals the program handles remove a named temporary file; SIGKILL
// (from a review: also the OOM killer, `timeout -s KILL`) cannot be handled,
// and leaves nothing because the file has no name until it is complete.
TEST_F(cli_robustness, KilledWhileWritingLeavesNoTemporaryFile) {
  const fs::path big = tmp("big.ply");
  ASSERT_EQ(
      run_delmesh({"generate", "torus-knot", "--faces", "1000000", "-o", big.string()}).exit_code,
      0);
  int stopped = 0;
  for (const int sig : {SIGTERM, SIGKILL, SIGUSR1, SIGALRM, SIGUSR2}) {
    const fs::path out_dir = tmp("out" + std::to_string(sig));
    fs::create_directory(out_dir);
    const pid_t pid = spawn({"convert", big.string(), (out_dir / "big.obj").string()}, tmp("o.txt"),
                            tmp("e.txt"));
    // Wait for the output file to be opened, then stop the run.
    bool seen = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!seen && std::chrono::steady_clock::now() < deadline) {
      seen = writing_into(pid, out_dir);
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::kill(pid, sig);
    const int code = wait_for(pid);
    if (!seen || code == 0) continue;  // the write finished before the signal
    ++stopped;
    EXPECT_EQ(code, 128 + sig);
    EXPECT_TRUE(list_dir(out_dir).empty())
        << sig << ": " << ::testing::PrintToString(list_dir(out_dir));
  }
  if (stopped == 0) GTEST_SKIP() << "every write finished before the signal";
}

// A's vertices all one point: its box has no diagonal, so the distances have
// no percentage (they were 0 %, beside a Hausdorff distance of 2).
TEST_F(cli_robustness, DistanceFromAPointHasNoPercentages) {
  const fs::path point = tmp("point.obj"), line = tmp("line.obj");
  write_file(point, "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n");
  write_file(line, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  const RunResult r = run_delmesh({"distance", point.string(), line.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["hausdorff"].get<double>(), 2.0);
  EXPECT_EQ(j["bbox_diagonal"].get<double>(), 0.0);
  for (const char* key : {"hausdorff_pct", "mean_pct", "rms_pct"})
    EXPECT_TRUE(j[key].is_null()) << key;
  const RunResult text = run_delmesh({"distance", point.string(), line.string()});
  ASSERT_EQ(text.exit_code, 0) << text.describe();
  EXPECT_NE(text.out.find("Hausdorff distance: 2 (n/a of"), std::string::npos) << text.out;
  // The other way round, A is the line: percentages of its diagonal 2.
  const nlohmann::json k =
      parse_json(run_delmesh({"distance", line.string(), point.string(), "--json"}).out);
  EXPECT_EQ(k["hausdorff_pct"].get<double>(), 100.0);
}

TEST_F(cli_robustness, MeaninglessOptionsAreRefused) {
  const fs::path mesh = tmp("knot.obj");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", mesh.string()}).exit_code, 0);
  const std::string out = tmp("out.obj").string();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {{"make", mesh.string(), "-o", out, "--feature-threshold", "nan"}, "got nan"},
           {{"make", mesh.string(), "-o", out, "--preserve-geometry", "--feature-threshold", "0.5"},
            "no effect with --preserve-geometry"},
           {{"table", mesh.string(), "--no-error", "--preserve-geometry", "--feature-threshold",
             "0.5"},
            "no effect with --preserve-geometry"},
           {{"distance", mesh.string(), mesh.string(), "--seed", "-1"}, "non-negative"},
           {{"voronoi", mesh.string(), "-o", tmp("vor.ply").string()}, "name it .obj"}}) {
    const RunResult r = run_delmesh(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_TRUE(contains_ci(r.err, c.message)) << r.describe();
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(tmp("vor.ply")));
  }
}

// A skipped mesh outranks one that did not converge, in either order.
TEST_F(cli_robustness, TableExitStatusDoesNotDependOnOrder) {
  const fs::path knot = tmp("knot.obj"), bad = tmp("bad.off");
  ASSERT_EQ(run_delmesh({"generate", "torus-knot", "-o", knot.string()}).exit_code, 0);
  write_file(bad, "OFF\n3 1 0\n0 0 0\n1 0 0\n");  // truncated
  const RunResult alone = run_delmesh({"table", knot.string(), "--no-error", "--max-passes", "1"});
  ASSERT_EQ(alone.exit_code, 3) << alone.describe();
  for (const auto& order : {std::vector<std::string>{bad.string(), knot.string()},
                            std::vector<std::string>{knot.string(), bad.string()}}) {
    std::vector<std::string> args{"table"};
    args.insert(args.end(), order.begin(), order.end());
    args.insert(args.end(), {"--no-error", "--max-passes", "1"});
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
  }
}

}  // namespace
}  // namespace delmesh::cli_test
