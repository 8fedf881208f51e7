#pragma once
// Special files for the output-path tests, made in a test's own temporary
// folder (never in /dev): a FIFO or socket with a reader thread, character
// device nodes, and what lstat says about a node before and after.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <thread>

namespace delmesh::test {

/// What lstat says about a directory entry: which node, of which kind.
struct Node {
  dev_t dev = 0;
  ino_t ino = 0;
  mode_t mode = 0;
  dev_t rdev = 0;
  bool operator==(const Node&) const = default;
};

/// lstat of `path` (a failed test and a zero Node if it fails).
Node node_of(const std::filesystem::path& path);

/// Everything readable from `fd` until end of file.
std::string read_all(int fd);

/// Reads the FIFO `path` in a thread, from construction until finish() (call
/// it once the writer under test is done); never stuck, also when no writer
/// came or one replaced the FIFO.
class FifoReader {
 public:
  explicit FifoReader(std::filesystem::path path);
  ~FifoReader() { (void)finish(); }
  FifoReader(const FifoReader&) = delete;
  FifoReader& operator=(const FifoReader&) = delete;
  /// Ends the reading; what was read.
  const std::string& finish();

 private:
  int read_fd_ = -1;
  int write_fd_ = -1;
  std::string data_;
  std::thread thread_;
};

/// A listening AF_UNIX stream socket bound at `path`; accepts one connection
/// in a thread and reads it to its end.
class SocketReader {
 public:
  explicit SocketReader(const std::filesystem::path& path);
  ~SocketReader() { (void)finish(); }
  SocketReader(const SocketReader&) = delete;
  SocketReader& operator=(const SocketReader&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }
  /// Stops waiting for a connection, waits for the reader; what it read.
  const std::string& finish();

 private:
  int listen_fd_ = -1;
  bool ok_ = false;
  std::string data_;
  std::thread thread_;
};

/// Makes a character device node at `node` with major 1 and `minor` (3: the
/// numbers of /dev/null, 7: of /dev/full) and checks that it opens. Returns
/// "" on success, else why not (not root, a nodev mount), for GTEST_SKIP.
std::string make_char_device(const std::filesystem::path& node, unsigned minor);

}  // namespace delmesh::test
