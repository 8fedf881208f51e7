#include "delmesh/io/atomic_file.h"

#include <unistd.h>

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

// Removes the temporary file unless released; never throws.
class TemporaryFile {
public:
  explicit TemporaryFile(std::filesystem::path path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!released_) {
      std::error_code ignored;
      std::filesystem::remove(path_, ignored);
    }
  }
  const std::filesystem::path& path() const { return path_; }
  void release() { released_ = true; }

private:
  std::filesystem::path path_;
  bool released_ = false;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  if (path.filename().empty()) throw IoError(fmt::format("{}: not a file name", path.string()));
  TemporaryFile temp(temporary_path_for(path));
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
  std::error_code ec;
  std::filesystem::rename(temp.path(), path, ec);
  if (ec) {
    throw IoError(fmt::format("{}: cannot rename the temporary file onto it: {}", path.string(),
                              ec.message()));
  }
  temp.release();
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  });
}

}  // namespace delmesh
