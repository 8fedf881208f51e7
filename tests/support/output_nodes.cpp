#include "support/output_nodes.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include <gtest/gtest.h>

namespace delmesh::test {

namespace fs = std::filesystem;

Node node_of(const fs::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    ADD_FAILURE() << path << ": " << std::strerror(errno);
    return {};
  }
  return {st.st_dev, st.st_ino, st.st_mode, st.st_rdev};
}

std::string read_all(int fd) {
  std::string data;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return data;
    data.append(buf, static_cast<std::size_t>(n));
  }
}

FifoReader::FifoReader(fs::path path) {
  // Both ends held here (not passed on to a child): the reader blocks for data
  // rather than seeing an end before any writer came, and the end comes when
  // finish() lets go of its own write end, after the writer under test.
  read_fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  write_fd_ = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (read_fd_ < 0 || write_fd_ < 0) {
    ADD_FAILURE() << path << ": cannot open the FIFO: " << std::strerror(errno);
    return;
  }
  (void)::fcntl(read_fd_, F_SETFL, ::fcntl(read_fd_, F_GETFL) & ~O_NONBLOCK);
  thread_ = std::thread([this] { data_ = read_all(read_fd_); });
}

const std::string& FifoReader::finish() {
  if (write_fd_ >= 0) ::close(std::exchange(write_fd_, -1));
  if (thread_.joinable()) thread_.join();
  if (read_fd_ >= 0) ::close(std::exchange(read_fd_, -1));
  return data_;
}

SocketReader::SocketReader(const fs::path& path) {
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  path.native().copy(address.sun_path, sizeof(address.sun_path) - 1);
  ok_ = listen_fd_ >= 0 &&
        ::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0 &&
        ::listen(listen_fd_, 1) == 0;
  if (!ok_) return;
  thread_ = std::thread([this] {
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) return;
    data_ = read_all(fd);
    ::close(fd);
  });
}

const std::string& SocketReader::finish() {
  if (thread_.joinable()) {
    ::shutdown(listen_fd_, SHUT_RDWR);  // wakes an accept still waiting
    thread_.join();
  }
  if (listen_fd_ >= 0) ::close(std::exchange(listen_fd_, -1));
  return data_;
}

std::string make_char_device(const fs::path& node, unsigned minor) {
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, minor)) != 0)
    return std::string("mknod: ") + std::strerror(errno) + " (needs root)";
  const int fd = ::open(node.c_str(), O_WRONLY);
  if (fd < 0) return std::string("open: ") + std::strerror(errno) + " (a nodev mount?)";
  ::close(fd);
  return {};
}

}  // namespace delmesh::test
