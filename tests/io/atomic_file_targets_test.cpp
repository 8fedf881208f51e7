// write_file_atomically on every kind of target: regular files (directly or
// through links) are replaced by rename; devices, FIFOs, sockets and open
// descriptors are written in place and stay what they were; directories,
// dangling links, link loops and block devices are refused with nothing
// written; a write-protected file needs force. Device nodes are made with
// mknod in a temporary folder (skipped when that is not allowed), never /dev.

#include "delmesh/io/atomic_file.h"

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "delmesh/core/errors.h"
#include "io/io_test_util.h"
#include "support/output_nodes.h"

namespace delmesh {
namespace {

namespace fs = std::filesystem;
using test::FifoReader;
using test::make_char_device;
using test::Node;
using test::node_of;
using test::read_all;
using test::SocketReader;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> sorted_entries(const io_test::TempDir& dir) {
  std::vector<std::string> names = dir.entries();
  std::sort(names.begin(), names.end());
  return names;
}

// The message of the InputError that writing `path` throws ("" if none).
std::string refusal(const fs::path& path) {
  try {
    write_file_atomically(path, std::string_view("data"));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << ": not refused";
  return {};
}

TEST(AtomicFileTargets, NewAndExistingRegularFiles) {
  io_test::TempDir dir;
  const fs::path path = dir.path() / "out.txt";
  EXPECT_EQ(classify_output_path(path).kind, OutputKind::new_file);
  write_file_atomically(path, std::string_view("first"));
  EXPECT_EQ(slurp(path), "first");
  EXPECT_EQ(classify_output_path(path).kind, OutputKind::regular_file);
  EXPECT_FALSE(classify_output_path(path).write_protected);
  write_file_atomically(path, std::string_view("second"));
  EXPECT_EQ(slurp(path), "second");
  EXPECT_TRUE(S_ISREG(node_of(path).mode));
  EXPECT_EQ(sorted_entries(dir), std::vector<std::string>{"out.txt"});
}

// The links stay links (same inode); the file at the end of the chain gets
// the contents; the temporary file went beside it and is gone.
TEST(AtomicFileTargets, LinksToARegularFileAreWrittenThrough) {
  io_test::TempDir dir;
  fs::create_directory(dir.path() / "real");
  const fs::path real = dir.path() / "real" / "mesh.obj";
  write_file_atomically(real, std::string_view("old"));
  const fs::path link = dir.path() / "link.obj", link2 = dir.path() / "link2.obj";
  fs::create_symlink(fs::path("real") / "mesh.obj", link);
  fs::create_symlink("link.obj", link2);
  const Node link_before = node_of(link), link2_before = node_of(link2);

  const OutputTarget target = classify_output_path(link2);
  EXPECT_EQ(target.kind, OutputKind::regular_file);
  EXPECT_EQ(target.file, fs::canonical(real));
  write_file_atomically(link2, std::string_view("through two links"));
  EXPECT_EQ(slurp(real), "through two links");
  write_file_atomically(link, std::string_view("through one link"));
  EXPECT_EQ(slurp(real), "through one link");

  EXPECT_EQ(node_of(link), link_before);
  EXPECT_EQ(node_of(link2), link2_before);
  EXPECT_EQ(sorted_entries(dir), (std::vector<std::string>{"link.obj", "link2.obj", "real"}));
  std::vector<std::string> in_real;
  for (const auto& e : fs::directory_iterator(dir.path() / "real"))
    in_real.push_back(e.path().filename().string());
  EXPECT_EQ(in_real, std::vector<std::string>{"mesh.obj"});
}

TEST(AtomicFileTargets, DanglingLinkIsRefusedAndNothingCreated) {
  io_test::TempDir dir;
  const fs::path link = dir.path() / "out.obj";
  fs::create_symlink("missing.obj", link);
  const Node before = node_of(link);
  const std::string message = refusal(link);
  EXPECT_NE(message.find("dangling"), std::string::npos) << message;
  EXPECT_NE(message.find(link.string()), std::string::npos) << message;
  EXPECT_EQ(node_of(link), before);
  EXPECT_EQ(fs::read_symlink(link), "missing.obj");
  EXPECT_EQ(sorted_entries(dir), std::vector<std::string>{"out.obj"});  // no missing.obj
}

TEST(AtomicFileTargets, LinkLoopIsRefused) {
  io_test::TempDir dir;
  const fs::path a = dir.path() / "a.obj", b = dir.path() / "b.obj";
  fs::create_symlink("b.obj", a);
  fs::create_symlink("a.obj", b);
  const Node a_before = node_of(a), b_before = node_of(b);
  const std::string message = refusal(a);
  EXPECT_NE(message.find("loop"), std::string::npos) << message;
  EXPECT_EQ(node_of(a), a_before);
  EXPECT_EQ(node_of(b), b_before);
  EXPECT_EQ(sorted_entries(dir), (std::vector<std::string>{"a.obj", "b.obj"}));
}

TEST(AtomicFileTargets, DirectoryIsRefused) {
  io_test::TempDir dir;
  const fs::path sub = dir.path() / "sub";
  fs::create_directory(sub);
  const Node before = node_of(sub);
  EXPECT_NE(refusal(sub).find("is a directory"), std::string::npos);
  const fs::path link = dir.path() / "to-sub";
  fs::create_symlink("sub", link);
  EXPECT_NE(refusal(link).find("is a directory"), std::string::npos);
  EXPECT_EQ(node_of(sub), before);
  EXPECT_TRUE(fs::is_empty(sub));
  EXPECT_EQ(sorted_entries(dir), (std::vector<std::string>{"sub", "to-sub"}));
}

TEST(AtomicFileTargets, FifoIsWrittenInPlace) {
  io_test::TempDir dir;
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const fs::path link = dir.path() / "pipe.json";
  fs::create_symlink("pipe", link);
  const Node before = node_of(fifo), link_before = node_of(link);
  EXPECT_EQ(classify_output_path(link).kind, OutputKind::stream);

  const std::string big(300000, 'x');  // more than a pipe holds: the reader must drain it
  {
    FifoReader reader(fifo);
    write_file_atomically(fifo, big);
    EXPECT_EQ(reader.finish(), big);
  }
  {
    FifoReader reader(fifo);
    write_file_atomically(link, std::string_view("through the link"));
    EXPECT_EQ(reader.finish(), "through the link");
  }
  EXPECT_EQ(node_of(fifo), before);
  EXPECT_TRUE(S_ISFIFO(node_of(fifo).mode));
  EXPECT_EQ(node_of(link), link_before);
  EXPECT_EQ(sorted_entries(dir), (std::vector<std::string>{"pipe", "pipe.json"}));
}

TEST(AtomicFileTargets, SocketIsConnectedToAndWritten) {
  io_test::TempDir dir;
  const fs::path sock = dir.path() / "sock";
  SocketReader reader(sock);
  ASSERT_TRUE(reader.ok()) << std::strerror(errno);
  const Node before = node_of(sock);
  EXPECT_EQ(classify_output_path(sock).kind, OutputKind::stream);
  write_file_atomically(sock, std::string_view("{\"a\": 1}\n"));
  EXPECT_EQ(reader.finish(), "{\"a\": 1}\n");
  EXPECT_EQ(node_of(sock), before);
  EXPECT_TRUE(S_ISSOCK(node_of(sock).mode));
  EXPECT_EQ(sorted_entries(dir), std::vector<std::string>{"sock"});
}

TEST(AtomicFileTargets, CharacterDevicesAreWrittenNeverReplaced) {
  io_test::TempDir dir;
  const fs::path null = dir.path() / "null", full = dir.path() / "full";
  if (const std::string why = make_char_device(null, 3); !why.empty()) GTEST_SKIP() << why;
  if (const std::string why = make_char_device(full, 7); !why.empty()) GTEST_SKIP() << why;
  const fs::path link = dir.path() / "stats.json";
  fs::create_symlink("null", link);
  const Node null_before = node_of(null), full_before = node_of(full), link_before = node_of(link);
  EXPECT_EQ(classify_output_path(null).kind, OutputKind::stream);
  EXPECT_EQ(classify_output_path(link).kind, OutputKind::stream);

  write_file_atomically(null, std::string(200000, 'n'));
  write_file_atomically(link, std::string_view("through the link"));
  try {
    write_file_atomically(full, std::string_view("no room"));
    ADD_FAILURE() << "writing the full device did not fail";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(full.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(node_of(null), null_before);
  EXPECT_EQ(node_of(full), full_before);
  EXPECT_EQ(node_of(link), link_before);
  EXPECT_TRUE(S_ISCHR(node_of(null).mode));
  EXPECT_EQ(node_of(null).rdev, makedev(1, 3));
  EXPECT_EQ(sorted_entries(dir), (std::vector<std::string>{"full", "null", "stats.json"}));
}

TEST(AtomicFileTargets, BlockDeviceIsRefusedUnopened) {
  io_test::TempDir dir;
  const fs::path node = dir.path() / "disk";
  if (::mknod(node.c_str(), S_IFBLK | 0600, makedev(7, 200)) != 0)
    GTEST_SKIP() << "mknod: " << std::strerror(errno) << " (needs root)";
  const Node before = node_of(node);
  EXPECT_NE(refusal(node).find("block device"), std::string::npos);
  EXPECT_EQ(node_of(node), before);
  EXPECT_EQ(sorted_entries(dir), std::vector<std::string>{"disk"});
}

// /dev/fd/N goes to the open descriptor N itself, which stays open (the
// writer does not close what it did not open).
TEST(AtomicFileTargets, NamedDescriptorIsWrittenInPlace) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const fs::path path = "/dev/fd/" + std::to_string(fds[1]);
  const OutputTarget target = classify_output_path(path);
  EXPECT_EQ(target.kind, OutputKind::descriptor);
  EXPECT_EQ(target.descriptor, fds[1]);
  write_file_atomically(path, std::string_view("one "));
  write_file_atomically("/proc/self/fd/" + std::to_string(fds[1]), std::string_view("two"));
  ::close(fds[1]);
  EXPECT_EQ(read_all(fds[0]), "one two");
  ::close(fds[0]);
  EXPECT_THROW((void)classify_output_path(path), InputError);  // closed now
}

TEST(AtomicFileTargets, WriteProtectedFileNeedsForce) {
  io_test::TempDir dir;
  const fs::path path = dir.path() / "keep.obj";
  write_file_atomically(path, std::string_view("original"));
  fs::permissions(path, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const fs::path link = dir.path() / "link.obj";
  fs::create_symlink("keep.obj", link);
  EXPECT_TRUE(classify_output_path(path).write_protected);
  EXPECT_TRUE(classify_output_path(link).write_protected);

  for (const fs::path& p : {path, link}) {
    const std::string message = refusal(p);
    EXPECT_NE(message.find("write-protected"), std::string::npos) << message;
    EXPECT_EQ(slurp(path), "original");
  }
  write_file_atomically(link, std::string_view("forced"), {.force = true});
  EXPECT_EQ(slurp(path), "forced");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(fs::status(path).permissions(),
            fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  EXPECT_EQ(sorted_entries(dir), (std::vector<std::string>{"keep.obj", "link.obj"}));
}

TEST(AtomicFileTargets, MissingOrNonFolderParentIsRefused) {
  io_test::TempDir dir;
  const fs::path missing = dir.path() / "missing" / "x.obj";
  const std::string message = refusal(missing);
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
  write_file_atomically(dir.path() / "file", std::string_view("x"));
  EXPECT_NE(refusal(dir.path() / "file" / "x.obj").find("is not a folder"), std::string::npos);
  EXPECT_EQ(sorted_entries(dir), std::vector<std::string>{"file"});
}

}  // namespace
}  // namespace delmesh
