// write_file_atomically on regular files: all or nothing, and no temporary
// file left behind (other kinds of target: atomic_file_targets_test.cpp).

#include "delmesh/io/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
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

// What a signal handler calls: the temporary file of the write in progress
// goes (the rename then fails), the target keeps its old contents.
TEST(AtomicFile, PendingTemporaryFilesCanBeRemoved) {
  io_test::TempDir dir;
  const auto path = dir.path() / "mesh.obj";
  write_file_atomically(path, std::string_view("old"));
  EXPECT_THROW(write_file_atomically(path,
                                     [&](std::ostream& out) {
                                       out << "partial" << std::flush;
                                       EXPECT_EQ(dir.entries().size(), 2u);  // target + temporary
                                       remove_pending_temporary_files();
                                       EXPECT_EQ(dir.entries(), std::vector<std::string>{"mesh.obj"});
                                     }),
               IoError);
  EXPECT_EQ(slurp(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"mesh.obj"});
  // Finished writes are no longer pending.
  write_file_atomically(path, std::string_view("new"));
  remove_pending_temporary_files();
  EXPECT_EQ(slurp(path), "new");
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

}  // namespace
}  // namespace delmesh
