#pragma once
// Files that are either absent, the old version or the new one, never half written: every output
// of demix (run directories, CSV tables, JSON reports, images, HDF5 files) is written under a
// temporary name in the target's folder and then renamed over the target, which POSIX makes
// atomic within one file system. A process killed in between leaves only a `*.tmp` file, which
// `demix resume` removes in a run directory. The data are flushed to the operating system before
// the rename, not fsync'ed to the disk: the guarantee is against a crashed or killed process, not
// against a crashed machine.
#include <filesystem>
#include <string_view>

namespace demix {

/// The temporary name under which `target` is written before it is published: in the same
/// folder, named after the target, with a suffix unique to this process and call,
/// DIR/NAME.<pid>-<n>.tmp (so that two writers of one target never share a temporary file).
[[nodiscard]] std::filesystem::path temp_path_for(const std::filesystem::path& target);

/// Renames the finished temporary file `temp` over `target`. On failure removes `temp` and throws
/// FileError naming `target` and the operating system's reason.
void publish(const std::filesystem::path& temp, const std::filesystem::path& target);

/// Writes `contents` to `path` atomically: to temp_path_for(path), flushed and closed, then
/// published. On any failure the temporary file is removed and FileError names `path` and the
/// operating system's reason (e.g. "No such file or directory" for a missing folder).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace demix
