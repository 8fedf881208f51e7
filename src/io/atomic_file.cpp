#include "delmesh/io/atomic_file.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <streambuf>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "delmesh/core/errors.h"

namespace delmesh {

namespace {

// `.<name>.tmp-<pid>-<random>` beside the target: same folder, so the rename
// stays within one file system and is atomic.
std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  std::random_device device;
  std::uniform_int_distribution<unsigned long long> dist;
  // The suffix adds about 30 bytes: a name near NAME_MAX (255) is shortened,
  // so that every name that can be written can be written atomically.
  std::string base = target.filename().string();
  if (base.size() > 160) base.resize(160);
  const std::string name = fmt::format(".{}.tmp-{}-{:016x}", base,
                                       static_cast<long long>(::getpid()), dist(device));
  return target.parent_path() / name;
}

// The temporary files of writes in progress, for remove_pending_temporary_files
// in a signal handler: fixed slots of plain characters and lock-free flags, so
// that the handler needs neither the heap nor a lock. A writer claims a slot
// (`claimed`), fills in the path, then publishes it (`live`).
struct PendingSlot {
  std::atomic<bool> claimed{false};
  std::atomic<bool> live{false};
  std::array<char, 4096> path{};
};
std::array<PendingSlot, 8> pending_slots;
static_assert(std::atomic<bool>::is_always_lock_free);

int register_pending(const std::filesystem::path& path) {
  const std::string& s = path.native();
  if (s.size() >= PendingSlot{}.path.size()) return -1;
  for (std::size_t i = 0; i < pending_slots.size(); ++i) {
    PendingSlot& slot = pending_slots[i];
    if (slot.claimed.exchange(true)) continue;
    s.copy(slot.path.data(), s.size());
    slot.path[s.size()] = '\0';
    slot.live.store(true, std::memory_order_release);
    return static_cast<int>(i);
  }
  return -1;  // more writes at once than slots: that one is not cleaned on a signal
}

void unregister_pending(int index) {
  if (index < 0) return;
  PendingSlot& slot = pending_slots[static_cast<std::size_t>(index)];
  slot.live.store(false, std::memory_order_release);
  slot.claimed.store(false, std::memory_order_release);
}

namespace fs = std::filesystem;

[[noreturn]] void refuse(const fs::path& path, std::string_view why) {
  throw InputError(fmt::format("{}: cannot write: {}", path.string(), why));
}

std::string system_reason(int error) {
  return std::strerror(error);
}

// `/dev/stdout`, `/dev/stderr`, `/dev/fd/N`, `/proc/self/fd/N` as given: the
// descriptor N, else -1. Opening them would reopen what the descriptor refers
// to (from offset 0 for a file, losing an append); a shell writes to N itself.
int named_descriptor(const fs::path& path) {
  const std::string s = path.lexically_normal().string();
  if (s == "/dev/stdout") return 1;
  if (s == "/dev/stderr") return 2;
  for (const std::string_view prefix :
       {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/")}) {
    if (s.size() <= prefix.size() || s.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = s.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoi(digits);
  }
  return -1;
}

// For a path that does not exist: why (its folder is missing or no folder).
[[noreturn]] void refuse_missing_folder(const fs::path& path) {
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  struct stat st {};
  if (::stat(parent.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    refuse(path, fmt::format("{} is not a folder", parent.string()));
  const int error = errno;
  if (error == ELOOP) refuse(path, fmt::format("a loop of symbolic links in {}", parent.string()));
  if (error == ENOENT) refuse(path, fmt::format("the folder {} does not exist", parent.string()));
  refuse(path, system_reason(error));
}

bool is_write_protected(const fs::path& file, const struct stat& st) {
  if ((st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0) return true;
  return ::faccessat(AT_FDCWD, file.c_str(), W_OK, AT_EACCESS) != 0 && errno == EACCES;
}

// An output stream over a descriptor (a device, FIFO, socket, stdout): 64 KiB
// buffered, write(2) retried on EINTR and short writes; the first error is kept.
class DescriptorBuffer final : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  [[nodiscard]] int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    while (error_ == 0 && p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? errno : EIO;
        break;
      }
      p += n;
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }
  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

// Closes a descriptor this file opened.
struct OwnedDescriptor {
  int fd = -1;
  OwnedDescriptor() = default;
  OwnedDescriptor(const OwnedDescriptor&) = delete;
  OwnedDescriptor& operator=(const OwnedDescriptor&) = delete;
  ~OwnedDescriptor() {
    if (fd >= 0) (void)::close(fd);
  }
};

// A device or FIFO is opened without O_CREAT (a node gone meanwhile is an
// error, never a new regular file) and without O_TRUNC; a socket is connected to.
void open_stream(const fs::path& path, OwnedDescriptor& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) {
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    if (path.native().size() >= sizeof(address.sun_path))
      throw IoError(fmt::format("{}: cannot connect to the socket: path too long", path.string()));
    path.native().copy(address.sun_path, path.native().size());
    out.fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (out.fd < 0 ||
        ::connect(out.fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      throw IoError(
          fmt::format("{}: cannot connect to the socket: {}", path.string(), system_reason(errno)));
    }
    return;
  }
  do {
    out.fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  } while (out.fd < 0 && errno == EINTR);  // a FIFO's open waits for a reader
  if (out.fd < 0) {
    throw IoError(
        fmt::format("{}: cannot open for writing: {}", path.string(), system_reason(errno)));
  }
  if (::fstat(out.fd, &st) != 0 || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)))
    refuse(path, "it changed into something other than a device or FIFO while being opened");
}

void write_to_descriptor(const fs::path& path, int fd,
                         const std::function<void(std::ostream&)>& write) {
  DescriptorBuffer buffer(fd);
  std::ostream stream(&buffer);
  write(stream);
  stream.flush();
  if (!stream || buffer.error() != 0) {
    throw IoError(fmt::format("{}: write failed: {}", path.string(),
                              system_reason(buffer.error() != 0 ? buffer.error() : EIO)));
  }
}

// Closes a descriptor the writer opened; a failure counts as a failed write
// (NFS, say, may report one only here).
void close_output(const fs::path& path, OwnedDescriptor& fd) {
  if (::close(std::exchange(fd.fd, -1)) != 0 && errno != EINTR)
    throw IoError(
        fmt::format("{}: write failed on close: {}", path.string(), system_reason(errno)));
}

#if defined(__linux__) && defined(O_TMPFILE)
#define DELMESH_UNNAMED_TEMPORARY 1
std::string descriptor_link(int fd) {
  return fmt::format("/proc/self/fd/{}", fd);
}
#endif

// The file that becomes the target, created in the target's folder (so that
// the rename stays within one file system and is atomic). On Linux it starts
// unnamed (O_TMPFILE), so that nothing is left of it whatever ends the
// process, SIGKILL included; it gets its temporary name only for the instant
// between linkat and the rename. Without O_TMPFILE (another system, an old
// kernel, a file system such as NFS) it is named from the start, removed on
// failure and, through remove_pending_temporary_files, on the signals the
// program handles. Never throws but from name() and close().
class TemporaryFile {
 public:
  explicit TemporaryFile(const fs::path& target) : name_(temporary_path_for(target)) {
#ifdef DELMESH_UNNAMED_TEMPORARY
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    fd_.fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    // Naming it takes its link in /proc; without /proc, a named file.
    if (fd_.fd >= 0 && ::access(descriptor_link(fd_.fd).c_str(), F_OK) != 0) {
      (void)::close(std::exchange(fd_.fd, -1));
      errno = EOPNOTSUPP;
    }
    if (fd_.fd >= 0) return;
    open_error_ = errno;
    if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL && errno != ENOENT) return;
#endif
    slot_ = register_pending(name_);
    fd_.fd = ::open(name_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOCTTY, 0666);
    open_error_ = fd_.fd >= 0 ? 0 : errno;
    named_ = fd_.fd >= 0;
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (named_ && !released_) (void)::unlink(name_.c_str());
    unregister_pending(slot_);
  }
  // The open file, or -1 when it could not be created (errno in open_error()).
  [[nodiscard]] int fd() const {
    return fd_.fd;
  }
  [[nodiscard]] int open_error() const {
    return open_error_;
  }

  // Its name, given now if it has none (registered first, so that a signal
  // between linkat and the rename removes it).
  const fs::path& name([[maybe_unused]] const fs::path& path) {
#ifdef DELMESH_UNNAMED_TEMPORARY
    if (!named_) {
      slot_ = register_pending(name_);
      if (::linkat(AT_FDCWD, descriptor_link(fd_.fd).c_str(), AT_FDCWD, name_.c_str(),
                   AT_SYMLINK_FOLLOW) != 0) {
        throw IoError(fmt::format("{}: cannot name the temporary file in the target folder: {}",
                                  path.string(), system_reason(errno)));
      }
      named_ = true;
    }
#endif
    return name_;
  }
  void close(const fs::path& path) {
    close_output(path, fd_);
  }
  // After the rename: the name is the target's now, not to be removed.
  void release() {
    released_ = true;
    unregister_pending(std::exchange(slot_, -1));
  }

 private:
  fs::path name_;
  OwnedDescriptor fd_;
  int open_error_ = 0;
  int slot_ = -1;
  bool named_ = false;
  bool released_ = false;
};

// An existing target's owner, where the process may (root), as install and
// rsync do (elsewhere the file becomes the writer's, as any rewrite would),
// then its mode. In that order: chown clears the setuid and setgid bits. They
// are kept only with the owner and group they belong to, as cp -p does.
void copy_owner_and_mode(int fd, const fs::path& target) {
  struct stat old {};
  if (::stat(target.c_str(), &old) != 0 || !S_ISREG(old.st_mode)) return;
  (void)::fchown(fd, old.st_uid, old.st_gid);
  mode_t mode = old.st_mode & 07777;
  struct stat now {};
  if (::fstat(fd, &now) == 0) {
    if (now.st_uid != old.st_uid) mode &= ~mode_t{S_ISUID};
    if (now.st_gid != old.st_gid) mode &= ~mode_t{S_ISGID};
  }
  (void)::fchmod(fd, mode);
}

void write_through_temporary(const fs::path& path, const OutputTarget& target,
                             const std::function<void(std::ostream&)>& write) {
  TemporaryFile temp(target.file);
  if (temp.fd() < 0) {
    throw IoError(fmt::format("{}: cannot create a temporary file in the target folder: {}",
                              path.string(), system_reason(temp.open_error())));
  }
  write_to_descriptor(path, temp.fd(), write);  // an exception leaves through ~TemporaryFile
  copy_owner_and_mode(temp.fd(), target.file);
  const fs::path& name = temp.name(path);
  temp.close(path);
  // Shrinks the window in which a node put there meanwhile would be renamed over.
  struct stat now {};
  if (::lstat(target.file.c_str(), &now) == 0 && !S_ISREG(now.st_mode))
    refuse(path, "it is no longer a regular file; not replaced");
  std::error_code ec;
  fs::rename(name, target.file, ec);
  if (ec) {
    throw IoError(fmt::format("{}: cannot rename the temporary file onto it: {}", path.string(),
                              ec.message()));
  }
  temp.release();
}

}  // namespace

OutputTarget classify_output_path(const std::filesystem::path& path) {
  OutputTarget target;
  target.file = path;
  if (path.empty()) refuse(path, "empty path");
  if (const int fd = named_descriptor(path); fd >= 0) {
    struct stat st {};
    if (::fstat(fd, &st) != 0) refuse(path, fmt::format("descriptor {} is not open", fd));
    target.kind = OutputKind::descriptor;
    target.descriptor = fd;
    return target;
  }
  struct stat link {};
  if (::lstat(path.c_str(), &link) != 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR) {
      if (error == ENOTDIR ||
          ::access(path.parent_path().empty() ? "." : path.parent_path().c_str(), F_OK) != 0)
        refuse_missing_folder(path);
      if (path.filename().empty() || path.filename() == "." || path.filename() == "..")
        refuse(path, "not a file name");
      return target;  // new_file
    }
    if (error == ELOOP) refuse(path, "a loop of symbolic links in its folder");
    refuse(path, system_reason(error));
  }
  struct stat st = link;
  if (S_ISLNK(link.st_mode) && ::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    std::error_code ec;
    const fs::path to = fs::read_symlink(path, ec);
    if (error == ENOENT)
      refuse(path, fmt::format("a dangling symbolic link (to {}); nothing is created through it",
                               to.string()));
    if (error == ELOOP) refuse(path, "a loop of symbolic links");
    refuse(path, system_reason(error));
  }
  if (S_ISREG(st.st_mode)) {
    target.kind = OutputKind::regular_file;
    if (S_ISLNK(link.st_mode)) {
      std::error_code ec;
      target.file = fs::canonical(path, ec);
      if (ec) refuse(path, ec.message());
    }
    target.write_protected = is_write_protected(target.file, st);
    return target;
  }
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode)) {
    target.kind = OutputKind::stream;
    return target;
  }
  if (S_ISDIR(st.st_mode)) refuse(path, "is a directory");
  if (S_ISBLK(st.st_mode)) refuse(path, "a block device (a disk is never written to)");
  refuse(path, "not a regular file, character device, FIFO or socket");
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write,
                           const OutputOptions& options) {
  const OutputTarget target = classify_output_path(path);
  switch (target.kind) {
    case OutputKind::descriptor: {
      write_to_descriptor(path, target.descriptor, write);
      return;
    }
    case OutputKind::stream: {
      OwnedDescriptor fd;
      open_stream(path, fd);
      write_to_descriptor(path, fd.fd, write);
      close_output(path, fd);
      return;
    }
    case OutputKind::regular_file:
      if (target.write_protected && !options.force)
        refuse(path, "the file is write-protected; not replaced without force");
      [[fallthrough]];
    case OutputKind::new_file:
      write_through_temporary(path, target, write);
      return;
  }
}

void remove_pending_temporary_files() noexcept {
  for (const PendingSlot& slot : pending_slots)
    if (slot.live.load(std::memory_order_acquire)) (void)::unlink(slot.path.data());
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents,
                           const OutputOptions& options) {
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
      },
      options);
}

}  // namespace delmesh
