// write_file_atomically on regular files: all or nothing, and no temporary
// file left behind (other kinds of target: atomic_file_targets_test.cpp).

#include "delmesh/io/atomic_file.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <csignal>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "delmesh/core/errors.h"
#include "io/io_test_util.h"

namespace delmesh {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `body` in a child process; its exit status: 1 if a check in it failed,
// else 0, or 128 + the signal that ended it. With `without_proc`, /proc is
// hidden from the child first (77 if that is not allowed: it takes root).
int in_child(const std::function<void()>& body, bool without_proc = false) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (without_proc && (::unshare(CLONE_NEWNS) != 0 ||
                         ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
                         ::mount("none", "/proc", "tmpfs", 0, nullptr) != 0))
      ::_exit(77);
    try {
      body();
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
    ::_exit(::testing::Test::HasFailure() ? 1 : 0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(AtomicFile, CreatesAndReplaces) {
  io_test::TempDir dir;
  const auto path = dir.path() / "stats.json";
  write_file_atomically(path, std::string_view("{\"a\": 1}\n"));
  EXPECT_EQ(slurp(path), "{\"a\": 1}\n");
  write_file_atomically(path, [](std::ostream& out) { out << "short"; });
  EXPECT_EQ(slurp(path), "short");  // fully replaced, nothing of the old tail
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"stats.json"});
}

TEST(AtomicFile, ExceptionLeavesTargetUntouched) {
  io_test::TempDir dir;
  const auto path = dir.path() / "keep.txt";
  write_file_atomically(path, std::string_view("original"));
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << std::string(3 << 20, 'y');
                                       throw std::runtime_error("writer failed half way");
                                     }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "original");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"keep.txt"});
}

// Whether the file system of `dir` has unnamed files (O_TMPFILE), which the
// writer uses for its temporary file where it can (Linux).
bool has_unnamed_files(const std::filesystem::path& dir) {
#if defined(__linux__) && defined(O_TMPFILE)
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY, 0600);
  if (fd >= 0) ::close(fd);
  return fd >= 0;
#else
  return false;
#endif
}

// What a signal handler calls: a named temporary file of a write in progress
// goes (the rename then fails), the target keeps its old contents. An unnamed
// one leaves nothing to remove, and the write goes on; with /proc hidden the
// writer cannot name such a file at the end, and uses a named one throughout.
void check_pending_temporary_files_are_removed(bool without_proc) {
  io_test::TempDir dir;
  const auto path = dir.path() / "mesh.obj";
  write_file_atomically(path, std::string_view("old"));
  std::size_t entries_while_writing = 0;
  const auto write_and_remove = [&](std::ostream& out) {
    out << "partial" << std::flush;
    entries_while_writing = dir.entries().size();
    remove_pending_temporary_files();
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"mesh.obj"});
  };
  if (!without_proc && has_unnamed_files(dir.path())) {
    write_file_atomically(path, write_and_remove);
    EXPECT_EQ(entries_while_writing, 1u);  // the target only
    EXPECT_EQ(slurp(path), "partial");
  } else {
    EXPECT_THROW(write_file_atomically(path, write_and_remove), IoError);
    EXPECT_EQ(entries_while_writing, 2u);  // target + temporary
    EXPECT_EQ(slurp(path), "old");
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"mesh.obj"});
  // Finished writes are no longer pending.
  write_file_atomically(path, std::string_view("new"));
  remove_pending_temporary_files();
  EXPECT_EQ(slurp(path), "new");
}

TEST(AtomicFile, PendingTemporaryFilesCanBeRemoved) {
  check_pending_temporary_files_are_removed(false);
}

TEST(AtomicFile, PendingNamedTemporaryFilesCanBeRemoved) {
  const int status = in_child([] { check_pending_temporary_files_are_removed(true); }, true);
  if (status == 77) GTEST_SKIP() << "cannot hide /proc (needs root)";
  EXPECT_EQ(status, 0);
}

// From a review: a run killed while writing (SIGKILL, the OOM killer, a
// signal the program does not handle) left its temporary file beside the
// target. On Linux the file has no name until the write is done.
TEST(AtomicFile, KilledWhileWritingLeavesOnlyTheOldTarget) {
  for (const int sig : {SIGKILL, SIGUSR1}) {
    io_test::TempDir dir;
    if (!has_unnamed_files(dir.path())) GTEST_SKIP() << "no O_TMPFILE here";
    const auto path = dir.path() / "mesh.obj";
    write_file_atomically(path, std::string_view("old"));
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
      write_file_atomically(path, [&](std::ostream& out) {
        out << std::string(8 << 20, 'x') << std::flush;
        (void)::write(ready[1], "w", 1);
        for (;;) ::pause();
      });
      ::_exit(0);
    }
    ::close(ready[1]);
    char byte = 0;
    ASSERT_EQ(::read(ready[0], &byte, 1), 1);
    ::close(ready[0]);
    ::kill(pid, sig);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << sig;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"mesh.obj"}) << sig;
    EXPECT_EQ(slurp(path), "old");
  }
}

// Replacing a file keeps its permissions; a link is written through, not
// replaced, and the temporary file goes beside the file it points to.
TEST(AtomicFile, KeepsPermissionsAndFollowsSymlinks) {
  namespace fs = std::filesystem;
  io_test::TempDir dir;
  const auto path = dir.path() / "private.obj";
  write_file_atomically(path, std::string_view("old"));
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  write_file_atomically(path, std::string_view("new"));
  EXPECT_EQ(slurp(path), "new");
  EXPECT_EQ(fs::status(path).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);

  fs::create_directory(dir.path() / "real");
  const auto real = dir.path() / "real" / "mesh.obj";
  write_file_atomically(real, std::string_view("first"));
  const auto link = dir.path() / "link.obj";
  fs::create_symlink(fs::path("real") / "mesh.obj", link);
  write_file_atomically(link, std::string_view("second"));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(slurp(real), "second");
  std::vector<std::string> in_real;
  for (const auto& e : fs::directory_iterator(dir.path() / "real"))
    in_real.push_back(e.path().filename().string());
  EXPECT_EQ(in_real, std::vector<std::string>{"mesh.obj"});
}

// From a review: the owner was copied after the mode, and chown clears the
// setuid and setgid bits, so 6755 became 755.
TEST(AtomicFile, KeepsSetuidAndSetgidBits) {
  io_test::TempDir dir;
  const auto path = dir.path() / "tool";
  write_file_atomically(path, std::string_view("old"));
  ::chmod(path.c_str(), 06755);
  write_file_atomically(path, std::string_view("new"));
  EXPECT_EQ(slurp(path), "new");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 06755u) << std::oct << st.st_mode;
}

// Not root: one's own file keeps the bits too; another user's file, which the
// writer cannot give back to its owner, becomes the writer's without them (as
// cp -p does), never setuid to the writer.
TEST(AtomicFile, SetuidBitsFollowTheOwnerWhenNotRoot) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to act as two other users";
  constexpr uid_t kWriter = 54321, kOther = 54322;
  io_test::TempDir dir;
  ::chmod(dir.path().c_str(), 0777);
  const auto own = dir.path() / "own", other = dir.path() / "other";
  for (const auto& [path, owner] : {std::pair{own, kWriter}, std::pair{other, kOther}}) {
    write_file_atomically(path, std::string_view("old"));
    ASSERT_EQ(::chown(path.c_str(), owner, owner), 0);
    ASSERT_EQ(::chmod(path.c_str(), 06755), 0);
  }
  EXPECT_EQ(in_child([&] {
              ASSERT_EQ(::setgid(kWriter), 0);
              ASSERT_EQ(::setuid(kWriter), 0);
              write_file_atomically(own, std::string_view("new"));
              write_file_atomically(other, std::string_view("new"), {.force = true});
            }),
            0);
  struct stat st {};
  ASSERT_EQ(::stat(own.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 06755u) << std::oct << st.st_mode;
  ASSERT_EQ(::stat(other.c_str(), &st), 0);
  EXPECT_EQ(slurp(other), "new");
  EXPECT_EQ(st.st_uid, kWriter);
  EXPECT_EQ(st.st_mode & 07777, 0755u) << std::oct << st.st_mode;
}

}  // namespace
}  // namespace delmesh
