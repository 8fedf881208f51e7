#include "cli_test_util.h"

#include <fcntl.h>
#include <grp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

#ifndef DELMESH_EXE
#error "DELMESH_EXE must name the delmesh binary"
#endif

namespace delmesh::cli_test {

std::string RunResult::describe() const {
  return "exit " + std::to_string(exit_code) + "\n--- stdout ---\n" + out.substr(0, 4000) +
         "\n--- stderr ---\n" + err.substr(0, 4000);
}

namespace {

// A file for one captured stream, removed when done.
struct CaptureFile {
  CaptureFile() {
    std::string pattern = (fs::temp_directory_path() / "delmesh-cli-capture-XXXXXX").string();
    fd = ::mkstemp(pattern.data());
    path = pattern;
  }
  ~CaptureFile() {
    if (fd >= 0) ::close(fd);
    std::error_code ec;
    fs::remove(path, ec);
  }
  CaptureFile(const CaptureFile&) = delete;
  CaptureFile& operator=(const CaptureFile&) = delete;
  int fd = -1;
  fs::path path;
};

}  // namespace

namespace {

// Runs the binary with stdout on `stdout_fd` (-1: captured in result.out;
// kClosedStdout: descriptor 1 closed), as `user` if given.
RunResult run_with_stdout(const std::vector<std::string>& args, const fs::path& cwd, int stdout_fd,
                          std::optional<uid_t> user = std::nullopt,
                          std::optional<std::size_t> address_space = std::nullopt) {
  RunResult result;
  CaptureFile out, err;
  if (out.fd < 0 || err.fd < 0) {
    ADD_FAILURE() << "cannot create capture files";
    return result;
  }
  // Everything the child needs is prepared before fork: after it only
  // async-signal-safe calls are allowed.
  std::vector<std::string> argv_storage;
  argv_storage.emplace_back(DELMESH_EXE);
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(argv_storage.size() + 1);
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd_str = cwd.string();
  const int devnull = ::open("/dev/null", O_RDONLY);

  const pid_t pid = ::fork();
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return result;
  }
  if (pid == 0) {
    if (devnull >= 0) ::dup2(devnull, 0);
    if (stdout_fd == kClosedStdout) {
      ::close(1);
    } else {
      ::dup2(stdout_fd >= 0 ? stdout_fd : out.fd, 1);
    }
    ::dup2(err.fd, 2);
    if (!cwd_str.empty() && ::chdir(cwd_str.c_str()) != 0) ::_exit(126);
    if (user && (::setgroups(0, nullptr) != 0 || ::setgid(*user) != 0 || ::setuid(*user) != 0))
      ::_exit(126);
    if (address_space) {
      const struct rlimit limit = {*address_space, *address_space};
      if (::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(126);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (devnull >= 0) ::close(devnull);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.exit_code = 128 + WTERMSIG(status);
  }
  if (stdout_fd < 0) result.out = read_bytes(out.path);
  result.err = read_bytes(err.path);
  return result;
}

}  // namespace

RunResult run_delmesh(const std::vector<std::string>& args, const fs::path& cwd) {
  return run_with_stdout(args, cwd, -1);
}

RunResult run_delmesh_with_stdout(const std::vector<std::string>& args, int stdout_fd) {
  return run_with_stdout(args, {}, stdout_fd);
}

RunResult run_delmesh_as(uid_t user, const std::vector<std::string>& args) {
  return run_with_stdout(args, {}, -1, user);
}

RunResult run_delmesh_limited(const std::vector<std::string>& args, std::size_t bytes) {
  return run_with_stdout(args, {}, -1, std::nullopt, bytes);
}

std::optional<fs::path> meshes_dir() {
  fs::path shared;
  if (const char* env = std::getenv("DELMESH_SHARED"); env && *env) {
    shared = env;
  } else {
    shared = DELMESH_SHARED_DIR;
  }
  if (fs::is_directory(shared / "meshes")) return shared / "meshes";
  return std::nullopt;
}

std::vector<fs::path> mesh_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) ADD_FAILURE() << "cannot write " << path;
}

std::vector<std::string> list_dir(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string nld_diamond_obj() {
  return "v -1 0 0\nv 1 0 0\nv 0 0.2 0\nv 0 -0.2 0\nf 1 2 3\nf 2 1 4\n";
}

::testing::AssertionResult same_positions_prefix(const std::vector<Vec3>& a,
                                                 const std::vector<Vec3>& b, std::size_t n) {
  if (a.size() < n || b.size() < n) {
    return ::testing::AssertionFailure()
           << "need " << n << " positions, have " << a.size() << " and " << b.size();
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::bit_cast<std::uint64_t>(a[i][k]) != std::bit_cast<std::uint64_t>(b[i][k])) {
        return ::testing::AssertionFailure()
               << "vertex " << i << " coordinate " << k << " differs: " << std::hexfloat << a[i][k]
               << " vs " << b[i][k];
      }
    }
  }
  return ::testing::AssertionSuccess();
}

bool contains_ci(std::string_view haystack, std::string_view needle) {
  auto lower = [](std::string_view v) {
    std::string s(v);
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
  };
  return lower(haystack).find(lower(needle)) != std::string::npos;
}

nlohmann::json parse_json(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "invalid JSON: " << e.what() << "\n" << text.substr(0, 2000);
    return nullptr;
  }
}

const nlohmann::json* find_dotted(const nlohmann::json& j, std::string_view dotted) {
  const nlohmann::json* node = &j;
  while (!dotted.empty()) {
    const std::size_t dot = dotted.find('.');
    const std::string key(dotted.substr(0, dot));
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    dotted = dot == std::string_view::npos ? std::string_view{} : dotted.substr(dot + 1);
  }
  return node;
}

std::string param_name(std::string_view s) {
  std::string name;
  for (const char c : s) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

void CliTest::SetUp() {
  std::string pattern = (fs::temp_directory_path() / "delmesh-cli-test-XXXXXX").string();
  ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << "mkdtemp failed";
  tmp_ = pattern;
}

void CliTest::TearDown() {
  std::error_code ec;
  if (!tmp_.empty()) fs::remove_all(tmp_, ec);
}

}  // namespace delmesh::cli_test
