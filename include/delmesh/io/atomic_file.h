#pragma once
/// \file
/// Writing a file so that readers see either the old contents or the complete
/// new contents, never a partial file. write_mesh uses it; the CLI uses it for
/// its stats files too.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace delmesh {

/// Writes `path` atomically. `write` fills a binary std::ostream that goes to a
/// temporary file `.<name>.tmp-<pid>-<random>` in the same folder as `path`;
/// when `write` returns and every byte reached the file, the temporary file is
/// closed and renamed onto `path` (replacing any existing file, which is
/// otherwise left untouched). An existing file's permission bits are kept. If
/// `path` is a symbolic link, the file it points to is the one replaced (the
/// temporary file goes beside it), and the link stays. The data is not
/// fsynced: this protects against the program failing half way, not against
/// power loss.
///
/// On any failure, including an exception thrown by `write` (which is
/// rethrown as is), the temporary file is removed and `path` is unchanged.
/// \throws IoError if the temporary file cannot be created (e.g. the folder
///   does not exist or is not writable), written, closed or renamed; the
///   message names `path` and the system's reason.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

/// Same, for contents already in memory.
/// \throws IoError as above.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

/// Removes the temporary files of the atomic writes in progress (up to eight at
/// once), so that a program killed by a signal leaves none behind. Only for a
/// signal handler that then ends the process: it is async-signal-safe (no heap,
/// no locks, `unlink` only), and the interrupted writes cannot finish. The
/// library installs no handler; the `delmesh` program does, for SIGINT,
/// SIGTERM, SIGHUP and SIGPIPE.
void remove_pending_temporary_files() noexcept;

}  // namespace delmesh
