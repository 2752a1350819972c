#pragma once
// Scratch paths of the tests: one per process, so that test runs of several checkouts (or of the
// plain and the sanitizer build) on one machine never share a directory.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace demix::test_support {

/// The system temporary directory / "<name>-<pid>".
inline std::filesystem::path unique_temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
}

}  // namespace demix::test_support
