#include "delmesh/io/atomic_file.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "delmesh/core/errors.h"

namespace delmesh {

namespace {

// `.<name>.tmp-<pid>-<random>` beside the target: same folder, so the rename
// stays within one file system and is atomic.
std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  std::random_device device;
  std::uniform_int_distribution<unsigned long long> dist;
  const std::string name = fmt::format(".{}.tmp-{}-{:016x}", target.filename().string(),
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

// Removes the temporary file unless released; never throws.
class TemporaryFile {
public:
  explicit TemporaryFile(std::filesystem::path path)
      : path_(std::move(path)), slot_(register_pending(path_)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!released_) {
      std::error_code ignored;
      std::filesystem::remove(path_, ignored);
    }
    unregister_pending(slot_);
  }
  const std::filesystem::path& path() const { return path_; }
  // After the rename: the path is the target's now, not to be removed.
  void release() {
    released_ = true;
    unregister_pending(slot_);
    slot_ = -1;
  }

private:
  std::filesystem::path path_;
  int slot_ = -1;
  bool released_ = false;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  if (path.filename().empty()) throw IoError(fmt::format("{}: not a file name", path.string()));
  // Write where a symbolic link points, as writing through it would, rather
  // than replace the link; and keep an existing file's permissions.
  std::error_code ec;
  fs::path target = path;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path resolved = fs::weakly_canonical(path, ec);
    if (!ec && !resolved.filename().empty()) target = resolved;
  }
  const fs::file_status existing = fs::status(target, ec);
  TemporaryFile temp(temporary_path_for(target));
  {
    std::ofstream stream(temp.path(), std::ios::binary | std::ios::trunc);
    if (!stream) {
      const int error = errno;
      throw IoError(fmt::format("{}: cannot create a temporary file in the target folder: {}",
                                path.string(), std::strerror(error)));
    }
    write(stream);  // an exception leaves through ~TemporaryFile, which removes the file
    stream.flush();
    if (!stream) {
      const int error = errno;
      throw IoError(fmt::format("{}: write failed: {}", path.string(), std::strerror(error)));
    }
    stream.close();
    if (!stream) {
      const int error = errno;
      throw IoError(fmt::format("{}: write failed on close: {}", path.string(),
                                std::strerror(error)));
    }
  }
  if (fs::is_regular_file(existing)) fs::permissions(temp.path(), existing.permissions(), ec);
  ec.clear();
  fs::rename(temp.path(), target, ec);
  if (ec) {
    throw IoError(fmt::format("{}: cannot rename the temporary file onto it: {}", path.string(),
                              ec.message()));
  }
  temp.release();
}

void remove_pending_temporary_files() noexcept {
  for (const PendingSlot& slot : pending_slots)
    if (slot.live.load(std::memory_order_acquire)) (void)::unlink(slot.path.data());
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  });
}

}  // namespace delmesh
