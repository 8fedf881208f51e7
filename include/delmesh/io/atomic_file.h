#pragma once
/// \file
/// Writing an output path without harming what is not ours: a regular file is
/// written so that readers see either the old contents or the complete new
/// contents, never a partial file; a device, FIFO or socket is written in
/// place and never replaced; anything else is refused. write_mesh uses it; the
/// CLI uses it for its other output files too.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace delmesh {

/// How an output path is written (classify_output_path).
enum class OutputKind {
  /// Nothing there yet, in an existing folder: a temporary file beside it is
  /// renamed onto the path.
  new_file,
  /// An existing regular file, named directly or through symbolic links: the
  /// file the links lead to is replaced the same way; the links stay.
  regular_file,
  /// A character device, FIFO or socket, directly or through links: opened and
  /// written in place (a socket: connected to, as a stream); never renamed
  /// over, truncated or created.
  stream,
  /// `/dev/stdout`, `/dev/stderr`, `/dev/fd/N` or `/proc/self/fd/N` as given:
  /// written to the process's open descriptor N itself, as a shell redirection
  /// does, so that an append or a pipe behind it is honoured.
  descriptor,
};

/// What classify_output_path finds.
struct OutputTarget {
  OutputKind kind = OutputKind::new_file;
  /// new_file and regular_file: the file that is created or replaced, every
  /// symbolic link resolved (its folder receives the temporary file).
  /// stream and descriptor: the path as given.
  std::filesystem::path file;
  int descriptor = -1;  ///< the descriptor N (descriptor only)
  /// regular_file only: the caller may not write it (access(2)), or its mode
  /// has no write bit at all (which the kernel ignores for root). Such a file
  /// is replaced only with OutputOptions::force, as `mv` and `rm` ask first.
  bool write_protected = false;
};

/// Options of write_file_atomically.
struct OutputOptions {
  /// Replace a write-protected regular file (OutputTarget::write_protected)
  /// too; its permission bits are kept. Default: refuse it.
  bool force = false;
};

/// Looks at `path` without changing anything and says how it would be written.
/// \throws InputError (nothing is written then) naming `path` and why, for a
///   path that is refused: a directory, a dangling symbolic link (nothing is
///   created through it, as `cp` refuses), a loop of symbolic links, a block
///   device or another kind of file, a missing folder or one that is not a
///   folder, an empty file name, `/dev/fd/N` for a descriptor that is not
///   open. Write protection is reported, not refused, here.
OutputTarget classify_output_path(const std::filesystem::path& path);

/// Writes `path` as classify_output_path says. `write` fills a binary
/// std::ostream.
///
/// new_file, regular_file: the stream goes to a temporary file in the folder
/// of OutputTarget::file; when `write` returns and every byte reached it, it
/// is closed and renamed onto that file (an existing file is otherwise left
/// untouched; the new one gets its owner where the process may, then its
/// permission bits, setuid and setgid only where the owner and group were
/// kept). On Linux the temporary file has no name while it is written
/// (O_TMPFILE), so that a process ended by any signal, SIGKILL included,
/// leaves nothing behind; it is named `.<name>.tmp-<pid>-<random>` only just
/// before the rename. Where the file system cannot do that, and on other
/// systems, it has that name from the start (see
/// remove_pending_temporary_files). Just before the rename the target is
/// looked at again: if it is no longer absent or a regular file, nothing is
/// renamed. On any failure, including an exception thrown by `write`
/// (rethrown as is), the temporary file is removed and the target is
/// unchanged. The data is not fsynced: this protects against the program
/// failing half way, not against power loss.
///
/// stream, descriptor: the bytes go straight to the device, FIFO, socket or
/// descriptor (opening a FIFO waits for a reader, as any writer does); what
/// was sent before a failure cannot be taken back.
/// \throws InputError as classify_output_path, and for a write-protected
///   file without `options.force` (nothing written).
/// \throws IoError if the temporary file cannot be created (e.g. the folder is
///   not writable), or anything cannot be opened, written, closed or renamed;
///   the message names `path` and the system's reason.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write,
                           const OutputOptions& options = {});

/// Same, for contents already in memory.
/// \throws InputError, IoError as above.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents,
                           const OutputOptions& options = {});

/// Removes the named temporary files of the atomic writes in progress (up to
/// eight at once), so that a program killed by a signal leaves none behind:
/// those written without O_TMPFILE, and any caught between being named and
/// renamed. Only for a signal handler that then ends the process: it is
/// async-signal-safe (no heap, no locks, `unlink` only), and the interrupted
/// writes cannot finish. The library installs no handler; the `delmesh`
/// program does, for SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ, SIGALRM,
/// SIGUSR1 and SIGUSR2.
void remove_pending_temporary_files() noexcept;

}  // namespace delmesh
