#include "demix/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <string>
#include <system_error>

#include "demix/core/error.hpp"

namespace demix {

namespace fs = std::filesystem;

namespace {

std::string os_reason(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void fail(const fs::path& target, const std::string& what, int err) {
  throw FileError("cannot write '" + target.string() + "': " + what + os_reason(err));
}

/// Writes all of `data` to the open file `fd`; false (errno set) on failure.
bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

fs::path temp_path_for(const fs::path& target) {
  static std::atomic<unsigned long> counter{0};
  const unsigned long n = counter.fetch_add(1, std::memory_order_relaxed);
  return target.parent_path() /
         (target.filename().string() + "." + std::to_string(::getpid()) + "-" + std::to_string(n) + ".tmp");
}

void publish(const fs::path& temp, const fs::path& target) {
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (!ec) return;
  std::error_code ignored;
  fs::remove(temp, ignored);
  throw FileError("cannot write '" + target.string() + "': renaming '" + temp.string() +
                  "' into place failed: " + ec.message());
}

void write_file_atomically(const fs::path& path, std::string_view contents) {
  const fs::path tmp = temp_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "", errno);
  const bool written = write_all(fd, contents);
  const int write_errno = errno;
  const bool closed = ::close(fd) == 0;  // close reports delayed write errors (NFS, disk full)
  const int close_errno = errno;
  if (!written || !closed) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(path, "writing '" + tmp.string() + "' failed: ", written ? close_errno : write_errno);
  }
  publish(tmp, path);
}

}  // namespace demix
