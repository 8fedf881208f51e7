// Every writer option of the CLI pointed at what is not a plain new file: FIFOs,
// device nodes and sockets are written in place and stay what they were;
// directories, dangling links and link loops are refused before any work
// (exit 2, nothing written); a write-protected file needs --force; '-' is
// stdout; a later output failing after the mesh says the mesh was written.
// Device nodes are made with mknod in the test's folder, never in /dev.

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli_test_util.h"
#include "support/output_nodes.h"

namespace delmesh::cli_test {
namespace {

using test::FifoReader;
using test::make_char_device;
using test::Node;
using test::node_of;
using test::SocketReader;

class cli_output_paths : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    write_file(in(), nld_diamond_obj());
  }
  [[nodiscard]] fs::path in() const { return tmp("diamond.obj"); }
  [[nodiscard]] std::string in_str() const { return in().string(); }
};

// One writer option of one command: the arguments with the path last.
struct Writer {
  std::string name;
  std::vector<std::string> args;  // the output path is appended
  std::string ext;                // an extension its name rule accepts
};

// The extensions of writers(), for tests that make one node per extension.
const std::vector<std::string> kWriterExtensions = {".obj", ".json", ".mtx"};

std::vector<Writer> writers(const std::string& mesh, const fs::path& dir) {
  const std::string out = (dir / "other-out.obj").string();
  return {
      {"make -o", {"make", mesh, "-q", "-o"}, ".obj"},
      {"make --stats", {"make", mesh, "-q", "-o", out, "--stats"}, ".json"},
      {"convert", {"convert", mesh}, ".obj"},
      {"generate -o", {"generate", "tetrahedron", "-o"}, ".obj"},
      {"laplacian -o", {"laplacian", mesh, "-o"}, ".mtx"},
      {"laplacian --mass", {"laplacian", mesh, "-o", (dir / "l.mtx").string(), "--mass"}, ".mtx"},
      {"voronoi -o", {"voronoi", mesh, "-o"}, ".obj"},
      {"voronoi --areas", {"voronoi", mesh, "-o", out, "--areas"}, ".json"}};
}

std::vector<std::string> with(std::vector<std::string> args, const fs::path& path) {
  args.push_back(path.string());
  return args;
}

// A dangling link, a link loop and a directory, each named with an
// extension its writer accepts so that every writer gets as far as the path
// rule.
TEST_F(cli_output_paths, RefusedTargetsExit2BeforeAnyWorkForEveryWriter) {
  std::vector<std::pair<fs::path, Node>> links;
  for (const std::string& ext : kWriterExtensions) {
    fs::create_symlink("missing" + ext, tmp("dangling" + ext));
    fs::create_symlink("loop-b" + ext, tmp("loop-a" + ext));
    fs::create_symlink("loop-a" + ext, tmp("loop-b" + ext));
    fs::create_directory(tmp("dir" + ext));
    for (const fs::path& link : {tmp("dangling" + ext), tmp("loop-a" + ext)})
      links.emplace_back(link, node_of(link));
  }
  const std::vector<std::string> listing = list_dir(tmp());
  const std::vector<std::pair<std::string, std::string>> targets = {
      {"dangling", "dangling symbolic link"},
      {"loop-a", "loop of symbolic links"},
      {"dir", "is a directory"}};
  for (const Writer& w : writers(in_str(), tmp())) {
    for (const auto& [stem, message] : targets) {
      const std::string name = stem + w.ext;
      const RunResult r = run_delmesh(with(w.args, tmp(name)));
      EXPECT_EQ(r.exit_code, 2) << w.name << " " << name << ": " << r.describe();
      EXPECT_TRUE(contains_ci(r.err, message)) << w.name << " " << name << ": " << r.describe();
      EXPECT_TRUE(contains_ci(r.err, tmp(name).string())) << r.describe();
      EXPECT_EQ(list_dir(tmp()), listing) << w.name << " " << name;
    }
  }
  for (const auto& [link, node] : links) EXPECT_EQ(node_of(link), node) << link;
  for (const std::string& ext : kWriterExtensions) EXPECT_TRUE(fs::is_empty(tmp("dir" + ext)));
}

TEST_F(cli_output_paths, WriteProtectedFileNeedsForceForEveryWriter) {
  const auto read_only = fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read;
  for (const Writer& w : writers(in_str(), tmp())) {
    const fs::path ro = tmp("ro" + w.ext);
    write_file(ro, "keep me\n");
    fs::permissions(ro, read_only);
    const RunResult r = run_delmesh(with(w.args, ro));
    EXPECT_EQ(r.exit_code, 2) << w.name << ": " << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "write-protected")) << w.name << ": " << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "--force")) << w.name << ": " << r.describe();
    EXPECT_EQ(read_bytes(ro), "keep me\n") << w.name;

    std::vector<std::string> forced = with(w.args, ro);
    forced.emplace_back("--force");
    const RunResult f = run_delmesh(forced);
    EXPECT_EQ(f.exit_code, 0) << w.name << ": " << f.describe();
    EXPECT_NE(read_bytes(ro), "keep me\n") << w.name;
    EXPECT_EQ(fs::status(ro).permissions(), read_only) << w.name;  // kept
    fs::remove(ro);
  }
  for (const std::string& name : list_dir(tmp()))
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << "leftover " << name;
}

// Each writer into a FIFO named like its file (so that its extension rule
// holds) and through a link to it: the data reaches the reader, the FIFO and
// the link stay, nothing else appears.
TEST_F(cli_output_paths, FifoTargetsAreWrittenInPlace) {
  std::vector<std::pair<fs::path, Node>> nodes;
  for (const std::string& ext : kWriterExtensions) {
    ASSERT_EQ(::mkfifo(tmp("pipe" + ext).c_str(), 0600), 0);
    fs::create_symlink("pipe" + ext, tmp("link" + ext));
    for (const fs::path& node : {tmp("pipe" + ext), tmp("link" + ext)})
      nodes.emplace_back(node, node_of(node));
  }
  for (const Writer& w : writers(in_str(), tmp())) {
    for (const std::string& name : {"pipe" + w.ext, "link" + w.ext}) {
      FifoReader reader(tmp("pipe" + w.ext));
      const RunResult r = run_delmesh(with(w.args, tmp(name)));
      EXPECT_EQ(r.exit_code, 0) << w.name << " " << name << ": " << r.describe();
      const std::string& data = reader.finish();
      EXPECT_FALSE(data.empty()) << w.name << " " << name;
      if (w.name == "make --stats") {
        EXPECT_EQ(parse_json(data).value("converged", false), true) << data.substr(0, 200);
      }
      if (w.name == "make -o") {
        EXPECT_EQ(data.substr(0, 2), "v ") << data.substr(0, 200);
      }
      if (w.name.starts_with("laplacian")) {
        EXPECT_TRUE(data.starts_with("%%MatrixMarket")) << data;
      }
    }
  }
  for (const auto& [path, node] : nodes) EXPECT_EQ(node_of(path), node) << path;
  for (const std::string& name : list_dir(tmp()))
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << "leftover " << name;
}

TEST_F(cli_output_paths, SocketTargetReceivesTheStats) {
  const fs::path sock = tmp("stats.sock");
  SocketReader reader(sock);
  ASSERT_TRUE(reader.ok());
  const Node before = node_of(sock);
  const RunResult r = run_delmesh(
      {"make", in_str(), "-q", "-o", tmp("out.obj").string(), "--stats", sock.string()});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(parse_json(reader.finish()).value("converged", false), true);
  EXPECT_EQ(node_of(sock), before);
}

// A node with /dev/null's numbers as both the mesh (through a .obj link) and
// the stats: exit 0, the node and the link unchanged, no file created.
TEST_F(cli_output_paths, NullDeviceNodeIsWrittenNotReplaced) {
  const fs::path null = tmp("null");
  if (const std::string why = make_char_device(null, 3); !why.empty()) GTEST_SKIP() << why;
  fs::create_symlink("null", tmp("out.obj"));
  const Node node = node_of(null), link = node_of(tmp("out.obj"));
  const std::vector<std::string> listing = list_dir(tmp());
  const RunResult r = run_delmesh(
      {"make", in_str(), "-q", "-o", tmp("out.obj").string(), "--stats", null.string()});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(node_of(null), node);
  EXPECT_TRUE(S_ISCHR(node_of(null).mode));
  EXPECT_EQ(node_of(tmp("out.obj")), link);
  EXPECT_EQ(list_dir(tmp()), listing);
}

// The stats fail after the mesh was written (a node with /dev/full's numbers,
// as the file or as stdout): exit 1, and the message says the mesh WAS
// written, where, and that the statistics were not.
TEST_F(cli_output_paths, StatsFailingAfterTheMeshSayTheMeshWasWritten) {
  const fs::path full = tmp("full");
  if (const std::string why = make_char_device(full, 7); !why.empty()) GTEST_SKIP() << why;
  const fs::path out = tmp("out.obj");
  const RunResult r =
      run_delmesh({"make", in_str(), "-q", "-o", out.string(), "--stats", full.string()});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "the mesh was written to " + out.string())) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "the statistics were not")) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "no space left")) << r.describe();
  EXPECT_TRUE(read_bytes(out).starts_with("v ")) << read_bytes(out);
  fs::remove(out);

  const int fd = ::open(full.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  const RunResult s =
      run_delmesh_with_stdout({"make", in_str(), "-q", "-o", out.string(), "--stats", "-"}, fd);
  ::close(fd);
  EXPECT_EQ(s.exit_code, 1) << s.describe();
  EXPECT_TRUE(contains_ci(s.err, "the mesh was written to " + out.string())) << s.describe();
  EXPECT_TRUE(contains_ci(s.err, "cannot write to standard output")) << s.describe();
  EXPECT_TRUE(read_bytes(out).starts_with("v ")) << read_bytes(out);
  EXPECT_TRUE(S_ISCHR(node_of(full).mode));
  fs::remove(out);

  // The provenance failing after the mesh and the statistics names both
  // (from a review: it named the mesh alone).
  const fs::path stats = tmp("s.json");
  const RunResult p = run_delmesh({"make", in_str(), "-q", "-o", out.string(), "--stats",
                                   stats.string(), "--provenance", full.string()});
  EXPECT_EQ(p.exit_code, 1) << p.describe();
  EXPECT_TRUE(contains_ci(p.err, "the mesh was written to " + out.string() +
                                     " and the statistics to " + stats.string()))
      << p.describe();
  EXPECT_TRUE(contains_ci(p.err, "the provenance was not")) << p.describe();
  EXPECT_TRUE(read_bytes(stats).starts_with("{")) << read_bytes(stats);

  // The same for laplacian --mass after -o, and voronoi --areas after -o.
  const RunResult l =
      run_delmesh({"laplacian", in_str(), "-o", tmp("l.mtx").string(), "--mass", full.string()});
  EXPECT_EQ(l.exit_code, 1) << l.describe();
  EXPECT_TRUE(contains_ci(l.err, "the Laplacian was written to " + tmp("l.mtx").string()))
      << l.describe();
  EXPECT_TRUE(contains_ci(l.err, "the mass matrix was not")) << l.describe();
  EXPECT_TRUE(read_bytes(tmp("l.mtx")).starts_with("%%MatrixMarket"));
  const RunResult v =
      run_delmesh({"voronoi", in_str(), "-o", tmp("v.obj").string(), "--areas", full.string()});
  EXPECT_EQ(v.exit_code, 1) << v.describe();
  EXPECT_TRUE(contains_ci(v.err, "the Voronoi edges were written to " + tmp("v.obj").string()))
      << v.describe();
  EXPECT_TRUE(contains_ci(v.err, "the cell areas were not")) << v.describe();
  EXPECT_TRUE(read_bytes(tmp("v.obj")).starts_with("# delmesh voronoi"));
}

// `--stats /dev/stdout` goes to the descriptor itself: appended to a log that
// stdout appends to (not replacing the log), and through a pipe.
TEST_F(cli_output_paths, StatsToDevStdoutUseTheDescriptor) {
  const fs::path log = tmp("log.txt");
  write_file(log, "earlier line\n");
  const Node before = node_of(log);
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  const RunResult r = run_delmesh_with_stdout(
      {"make", in_str(), "-q", "-o", tmp("out.obj").string(), "--stats", "/dev/stdout"}, fd);
  ::close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(node_of(log), before);
  const std::string text = read_bytes(log);
  ASSERT_TRUE(text.starts_with("earlier line\n")) << text;
  EXPECT_EQ(parse_json(text.substr(13)).value("converged", false), true);

  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::string piped;
  std::thread reader([&] { piped = test::read_all(fds[0]); });
  const RunResult p = run_delmesh_with_stdout(
      {"make", in_str(), "-q", "-o", tmp("out.obj").string(), "--stats", "/dev/stdout"}, fds[1]);
  ::close(fds[1]);
  reader.join();
  ::close(fds[0]);
  EXPECT_EQ(p.exit_code, 0) << p.describe();
  EXPECT_EQ(parse_json(piped).value("converged", false), true) << piped;
}

// /dev/stdout counts as stdout: the report and make's --table move to stderr,
// and no two outputs share it.
TEST_F(cli_output_paths, DevStdoutIsStdoutForTheReports) {
  const RunResult m = run_delmesh(
      {"make", in_str(), "-q", "-o", tmp("out.obj").string(), "--stats", "/dev/stdout", "--table"});
  EXPECT_EQ(m.exit_code, 0) << m.describe();
  EXPECT_EQ(parse_json(m.out).value("converged", false), true) << m.out;
  EXPECT_TRUE(contains_ci(m.err, "| Mesh |")) << m.describe();

  const RunResult l = run_delmesh({"laplacian", in_str(), "-o", "/dev/stdout", "--json"});
  EXPECT_EQ(l.exit_code, 0) << l.describe();
  EXPECT_TRUE(l.out.starts_with("%%MatrixMarket")) << l.out;
  EXPECT_EQ(parse_json(l.err).value("rows", 0), 4) << l.err;

  const RunResult both = run_delmesh({"voronoi", in_str(), "-o", "-", "--areas", "/dev/stdout"});
  EXPECT_EQ(both.exit_code, 2) << both.describe();
  EXPECT_TRUE(contains_ci(both.err, "standard output")) << both.describe();
  EXPECT_TRUE(both.out.empty()) << both.describe();
}

TEST_F(cli_output_paths, DashIsStdoutForTheNonMeshWriters) {
  const RunResult stats =
      run_delmesh({"make", in_str(), "-q", "-o", tmp("out.obj").string(), "--stats", "-"});
  EXPECT_EQ(stats.exit_code, 0) << stats.describe();
  EXPECT_EQ(parse_json(stats.out).value("converged", false), true);

  const RunResult l = run_delmesh({"laplacian", in_str(), "-o", "-", "--json"});
  EXPECT_EQ(l.exit_code, 0) << l.describe();
  EXPECT_TRUE(l.out.starts_with("%%MatrixMarket matrix coordinate real general\n4 4 ")) << l.out;
  EXPECT_EQ(parse_json(l.err).value("rows", 0), 4) << l.err;  // the report moved to stderr

  const RunResult m =
      run_delmesh({"laplacian", in_str(), "-o", tmp("l.mtx").string(), "--mass", "-"});
  EXPECT_EQ(m.exit_code, 0) << m.describe();
  EXPECT_TRUE(m.out.starts_with("%%MatrixMarket matrix coordinate real general\n4 4 4\n")) << m.out;

  const RunResult v = run_delmesh({"voronoi", in_str(), "-o", "-"});
  EXPECT_EQ(v.exit_code, 0) << v.describe();
  EXPECT_TRUE(v.out.starts_with("# delmesh voronoi:")) << v.out;
  EXPECT_TRUE(contains_ci(v.err, "Voronoi diagram")) << v.err;

  const RunResult a =
      run_delmesh({"voronoi", in_str(), "-o", tmp("v.obj").string(), "--areas", "-"});
  EXPECT_EQ(a.exit_code, 0) << a.describe();
  EXPECT_EQ(parse_json(a.out).size(), 4u) << a.out;

  const RunResult both = run_delmesh({"laplacian", in_str(), "-o", "-", "--mass", "-"});
  EXPECT_EQ(both.exit_code, 2) << both.describe();
  EXPECT_TRUE(contains_ci(both.err, "standard output")) << both.describe();
}

// A mesh on stdout needs --mesh-format (its format is otherwise its file
// name's extension); with it, the bytes are those of the file, binary PLY
// included.
TEST_F(cli_output_paths, MeshOnStdoutNeedsMeshFormat) {
  const std::vector<std::string> listing = list_dir(tmp());
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"make", in_str(), "-o", "-"},
        std::vector<std::string>{"convert", in_str(), "-"},
        std::vector<std::string>{"generate", "tetrahedron", "-o", "-"}}) {
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "--mesh-format")) << r.describe();
    EXPECT_TRUE(r.out.empty()) << r.describe();
  }
  EXPECT_EQ(list_dir(tmp()), listing);

  for (const char* format : {"ply", "stl", "obj", "off"}) {
    const std::string file = tmp(std::string("m.") + format).string();
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"make", in_str(), "-q"},
          std::vector<std::string>{"convert", in_str()},
          std::vector<std::string>{"generate", "cylinder", "--faces", "200"}}) {
      std::vector<std::string> to_file = args, to_stdout = args;
      if (args[0] != "convert") to_file.emplace_back("-o");
      to_file.push_back(file);
      if (args[0] != "convert") to_stdout.emplace_back("-o");
      to_stdout.insert(to_stdout.end(), {"-", "--mesh-format", format});
      ASSERT_EQ(run_delmesh(to_file).exit_code, 0) << args[0];
      const RunResult r = run_delmesh(to_stdout);
      EXPECT_EQ(r.exit_code, 0) << args[0] << " " << format << ": " << r.describe();
      EXPECT_EQ(r.out, read_bytes(file)) << args[0] << " " << format;
      fs::remove(file);
    }
  }

  // Where the extension names a format, the option must agree with it.
  const RunResult mismatch =
      run_delmesh({"convert", in_str(), tmp("x.obj").string(), "--mesh-format", "ply"});
  EXPECT_EQ(mismatch.exit_code, 2) << mismatch.describe();
  EXPECT_TRUE(contains_ci(mismatch.err, "--mesh-format says ply")) << mismatch.describe();
  // Mesh and stats cannot share stdout.
  const RunResult both =
      run_delmesh({"make", in_str(), "-o", "-", "--mesh-format", "ply", "--stats", "-"});
  EXPECT_EQ(both.exit_code, 2) << both.describe();
  EXPECT_TRUE(both.out.empty()) << both.describe();
  EXPECT_EQ(list_dir(tmp()), listing);
}

// A FIFO has no extension to say the format: --mesh-format does.
TEST_F(cli_output_paths, MeshIntoAFifoWithoutExtension) {
  ASSERT_EQ(::mkfifo(tmp("pipe").c_str(), 0600), 0);
  ASSERT_EQ(run_delmesh({"convert", in_str(), tmp("ref.ply").string()}).exit_code, 0);
  FifoReader reader(tmp("pipe"));
  const RunResult r =
      run_delmesh({"convert", in_str(), tmp("pipe").string(), "--mesh-format", "ply"});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(reader.finish(), read_bytes(tmp("ref.ply")));
  EXPECT_TRUE(S_ISFIFO(node_of(tmp("pipe")).mode));
}

}  // namespace
// Found in a review: two outputs into one FIFO would run together; a closed
// stdout is refused for '-' before any work, as for /dev/stdout; a name near
// NAME_MAX is still written atomically; a replaced file keeps its owner.
TEST_F(cli_output_paths, OneFifoTakesOneOutput) {
  const fs::path fifo = tmp("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_symlink(fifo, tmp("link"));
  const RunResult r = run_delmesh({"make", in_str(), "-q", "-o", fifo.string(), "--mesh-format",
                                   "obj", "--stats", tmp("link").string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "same FIFO or socket")) << r.describe();
  EXPECT_TRUE(S_ISFIFO(node_of(fifo).mode));
}

TEST_F(cli_output_paths, ClosedStdoutIsRefusedForDash) {
  const fs::path out = tmp("out.obj");
  const RunResult r = run_delmesh_with_stdout(
      {"make", in_str(), "-q", "-o", out.string(), "--stats", "-"}, kClosedStdout);
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(cli_output_paths, LongNamesAndOwnersAreKept) {
  const fs::path out = tmp(std::string(240, 'a') + ".obj");  // 244 bytes, under NAME_MAX
  const RunResult r = run_delmesh({"make", in_str(), "-q", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(read_bytes(out).starts_with("v "));
  EXPECT_EQ(list_dir(tmp()).size(), 2u);  // the input and the output, no temporary file
  if (::geteuid() != 0) GTEST_SKIP() << "owners: only root may give a file to another user";
  const fs::path owned = tmp("owned.obj");
  write_file(owned, "x");
  ASSERT_EQ(::chown(owned.c_str(), 65534, 65534), 0);
  const RunResult o = run_delmesh({"make", in_str(), "-q", "-o", owned.string()});
  EXPECT_EQ(o.exit_code, 0) << o.describe();
  struct stat st {};
  ASSERT_EQ(::stat(owned.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, 65534u);
  EXPECT_EQ(st.st_gid, 65534u);
}

// From a review: two outputs that are one file spelled two ways, before
// either exists ("o.obj" and "./o.obj"). weakly_canonical left the relative
// spelling as it was, the clash went unseen, and the statistics replaced
// the mesh with exit 0. Each must be refused before any work.
TEST_F(cli_output_paths, OnePathSpelledTwoWaysIsOneOutput) {
  fs::create_directory(tmp("sub"));
  // The mesh outputs have no extension: --stats and --provenance refuse a mesh's.
  const std::string abs = tmp("r").string();
  const std::vector<std::vector<std::string>> runs = {
      {"make", in_str(), "-q", "--mesh-format", "obj", "-o", "o", "--stats", "./o"},
      {"make", in_str(), "-q", "--mesh-format", "obj", "-o", "./p", "--stats", "p"},
      {"make", in_str(), "-q", "--mesh-format", "obj", "-o", "sub/../q", "--stats", "q"},
      {"make", in_str(), "-q", "--mesh-format", "obj", "-o", abs, "--stats", "r"},
      {"make", in_str(), "-q", "--mesh-format", "obj", "-o", "t", "--provenance", "./t"},
      {"make", in_str(), "-q", "-o", "u.obj", "--stats", "s.json", "--provenance", "./s.json"}};
  for (const auto& args : runs) {
    const std::string line = fmt::format("{}", fmt::join(args, " "));
    const std::vector<std::string> before = list_dir(tmp());
    const RunResult r = run_delmesh(args, tmp());
    EXPECT_EQ(r.exit_code, 2) << line << ": " << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "same file")) << r.describe();
    EXPECT_EQ(list_dir(tmp()), before) << line;
  }
}

// From a review: an output in a folder one may not write to failed only
// after the work (exit 1). As root the kernel lets every write through, so
// root runs it as another user.
TEST_F(cli_output_paths, UnwritableFolderIsRefusedBeforeTheWork) {
  constexpr uid_t kUser = 54321;
  const bool root = ::geteuid() == 0;
  const fs::path folder = tmp("ro");
  fs::create_directory(folder);
  if (root && (::chmod(tmp().c_str(), 0755) != 0 || ::chown(folder.c_str(), kUser, kUser) != 0))
    FAIL() << std::strerror(errno);  // that user reads the input and owns the folder
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  const std::vector<std::string> args{"make", in_str(), "-q", "-o", (folder / "o.obj").string()};
  const RunResult r = root ? run_delmesh_as(kUser, args) : run_delmesh(args);
  fs::permissions(folder, fs::perms::owner_all);
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "cannot write in the folder")) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, std::strerror(EACCES))) << r.describe();
}

// From a review: a folder on a read-only mount was said to be "permission
// denied".
TEST_F(cli_output_paths, ReadOnlyMountIsSaidToBeOne) {
  const fs::path folder = tmp("ro");
  fs::create_directory(folder);
  if (::mount("none", folder.c_str(), "tmpfs", MS_RDONLY, nullptr) != 0)
    GTEST_SKIP() << "cannot mount a read-only tmpfs: " << std::strerror(errno);
  const RunResult r = run_delmesh({"make", in_str(), "-q", "-o", (folder / "o.obj").string()});
  ::umount(folder.c_str());
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, std::strerror(EROFS))) << r.describe();
}

// From a review: in a sticky folder (/tmp) only a file's owner, the folder's
// owner and root may replace the file, and the rename failed only after the
// work (exit 1); --force cannot help. Root plays the other users here.
TEST_F(cli_output_paths, AnotherUsersFileInAStickyFolderIsRefusedBeforeTheWork) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to make another user's file";
  constexpr uid_t kWriter = 54321, kOwner = 54322;
  ::chmod(tmp().c_str(), 0755);  // the writer reads the input
  const fs::path folder = tmp("sticky"), out = folder / "o.obj";
  fs::create_directory(folder);
  ::chmod(folder.c_str(), 01777);
  write_file(out, "theirs");
  ASSERT_EQ(::chown(out.c_str(), kOwner, kOwner), 0);
  ::chmod(out.c_str(), 0666);  // not write-protected: the folder is what forbids
  for (const bool force : {false, true}) {
    std::vector<std::string> args{"make", in_str(), "-q", "-o", out.string()};
    if (force) args.emplace_back("--force");
    const RunResult r = run_delmesh_as(kWriter, args);
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "sticky")) << r.describe();
    EXPECT_EQ(read_bytes(out), "theirs");
    EXPECT_EQ(list_dir(folder), std::vector<std::string>{"o.obj"});
  }
  // The folder's owner may replace it.
  ASSERT_EQ(::chown(folder.c_str(), kWriter, kWriter), 0);
  const RunResult r = run_delmesh_as(kWriter, {"make", in_str(), "-q", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_NE(read_bytes(out), "theirs");
}

// From a review: `--stats ''` was taken as no --stats at all.
TEST_F(cli_output_paths, EmptyStatsOrProvenancePathIsAUsageError) {
  for (const char* option : {"--stats", "--provenance"}) {
    const RunResult r = run_delmesh({"make", in_str(), "-q", "-o", "e.obj", option, ""}, tmp());
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.describe();
    EXPECT_FALSE(fs::exists(tmp("e.obj"))) << option;
  }
}

// From a review: the input written through a path the writer takes for a
// device (/dev/fd/N, which leads to it through /proc), or as standard output
// (`-o - >> input` in a shell). Both must be refused, the input unchanged.
TEST_F(cli_output_paths, TheInputIsNotWrittenThroughADescriptor) {
  const std::string original = read_bytes(in());
  const int fd = ::open(in().c_str(), O_RDWR);  // inherited by the child
  ASSERT_GE(fd, 0);
  const std::string through = "/dev/fd/" + std::to_string(fd);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"make", in_str(), "-q", "-o", through, "--mesh-format", "obj"},
        std::vector<std::string>{"convert", in_str(), through, "--mesh-format", "obj"}}) {
    const RunResult r = run_delmesh(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.describe();
    EXPECT_TRUE(contains_ci(r.err, "overwrite the input")) << r.describe();
  }
  ::close(fd);
  EXPECT_EQ(read_bytes(in()), original);
  const int append = ::open(in().c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(append, 0);
  const RunResult r =
      run_delmesh_with_stdout({"make", in_str(), "-q", "-o", "-", "--mesh-format", "obj"}, append);
  ::close(append);
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_TRUE(contains_ci(r.err, "standard output is the input")) << r.describe();
  EXPECT_EQ(read_bytes(in()), original);
}

// Each output option that is not a mesh's (Writer::ext: the extension of
// its content, in a case of its own), with the option as it is named.
struct PlainWriter : Writer {
  std::string option;
};

std::vector<PlainWriter> plain_writers(const std::string& mesh, const fs::path& dir) {
  const std::string out = (dir / "other-out.obj").string(), l = (dir / "l.mtx").string();
  return {{{"laplacian -o", {"laplacian", mesh, "-o"}, ".mtx"}, "-o"},
          {{"laplacian --mass", {"laplacian", mesh, "-o", l, "--mass"}, ".MTX"}, "--mass"},
          {{"make --stats", {"make", mesh, "-q", "-o", out, "--stats"}, ".json"}, "--stats"},
          {{"make --provenance", {"make", mesh, "-q", "-o", out, "--provenance"}, ".Json"},
           "--provenance"},
          {{"voronoi --areas", {"voronoi", mesh, "-o", out, "--areas"}, ".json"}, "--areas"},
          {{"report -o", {"report", mesh, "-q", "-o"}, ".html"}, "-o"},
          {{"render -o", {"render", mesh, "-o"}, ".png"}, "-o"}};
}

// `laplacian -o lap.obj` wrote a Matrix Market file under a mesh's name,
// which delmesh itself then failed to read as one. Every plain output (not a
// mesh) refuses a mesh format's extension, in any case, before any work and
// with a file already there left alone; the option and the file are named.
TEST_F(cli_output_paths, PlainOutputsNamedAsAMeshAreRefused) {
  const std::string mesh = in_str();
  for (const PlainWriter& w : plain_writers(mesh, tmp())) {
    for (const char* ext : {".obj", ".OFF", ".ply", ".Stl"}) {
      const fs::path target = tmp(std::string("x") + ext);
      write_file(target, "keep me\n");
      const std::vector<std::string> before = list_dir(tmp());
      std::vector<std::string> args = with(w.args, target);
      args.emplace_back("--force");  // a refusal of the name, not of the file
      const RunResult r = run_delmesh(args);
      const std::string what = w.name + " " + target.string();
      EXPECT_EQ(r.exit_code, 2) << what << ": " << r.describe();
      EXPECT_TRUE(r.err.starts_with("delmesh: error: " + w.option + " " + target.string() + ":"))
          << what << ": " << r.err;
      EXPECT_TRUE(contains_ci(r.err, "a mesh's")) << what << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
      EXPECT_EQ(list_dir(tmp()), before) << what;
      EXPECT_EQ(read_bytes(target), "keep me\n") << what;
      fs::remove(target);
    }
  }
  // A link named as the content fits, to a mesh's name: written through, it
  // would put the content into the mesh (directly, or by a second link).
  for (const PlainWriter& w : plain_writers(mesh, tmp())) {
    const fs::path victim = tmp("victim.obj"), hop = tmp("hop"), link = tmp("link" + w.ext);
    write_file(victim, "keep me\n");
    for (const bool two : {false, true}) {
      fs::remove(link);
      fs::remove(hop);
      if (two) fs::create_symlink("victim.obj", hop);
      fs::create_symlink(two ? "hop" : "victim.obj", link);
      std::vector<std::string> args = with(w.args, link);
      args.emplace_back("--force");
      const RunResult r = run_delmesh(args);
      const std::string what = w.name + " " + link.string() + (two ? " (two links)" : "");
      EXPECT_EQ(r.exit_code, 2) << what << ": " << r.describe();
      EXPECT_TRUE(contains_ci(r.err, "a link to")) << what << ": " << r.err;
      EXPECT_EQ(read_bytes(victim), "keep me\n") << what;
    }
    fs::remove(link);
    fs::remove(hop);
    fs::remove(victim);
  }
  // voronoi -o writes OBJ polylines: .obj fits it, another mesh format not.
  for (const char* ext : {".off", ".PLY", ".stl"}) {
    const fs::path target = tmp(std::string("v") + ext);
    const RunResult r = run_delmesh({"voronoi", mesh, "-o", target.string()});
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_TRUE(r.err.starts_with("delmesh: error: -o " + target.string() + ":")) << r.err;
    EXPECT_FALSE(fs::exists(target));
  }
}

// What the mesh rule leaves alone: the extension that fits the content (any
// case), a name without an extension and the devices, each written to
// (report's and render's names are their own tests').
TEST_F(cli_output_paths, PlainOutputsKeepTheirOwnNamesAndPlainNames) {
  for (const PlainWriter& w : plain_writers(in_str(), tmp())) {
    if (w.name.starts_with("report") || w.name.starts_with("render")) continue;
    for (const std::string& name : {"fits" + w.ext, std::string("plain")}) {
      const fs::path target = tmp(name);
      const RunResult r = run_delmesh(with(w.args, target));
      EXPECT_EQ(r.exit_code, 0) << w.name << " " << name << ": " << r.describe();
      const std::string data = read_bytes(target);
      if (w.name.starts_with("laplacian"))
        EXPECT_TRUE(data.starts_with("%%MatrixMarket")) << w.name << " " << name;
      else
        EXPECT_FALSE(parse_json(data).is_null()) << w.name << " " << name;
      fs::remove(target);
    }
    for (const char* device : {"/dev/null", "/dev/stdout"}) {
      const RunResult r = run_delmesh(with(w.args, device));
      EXPECT_EQ(r.exit_code, 0) << w.name << " " << device << ": " << r.describe();
    }
  }
}

}  // namespace delmesh::cli_test
