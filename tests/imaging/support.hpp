#pragma once
// Test support for the imaging tests: small snapshots.h5 files written with the HDF5 C API
// (layout of docs/file-formats.md), and temporary folders.
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "demix/imaging/synthetic.hpp"

namespace demix::imaging::imgtest {

/// A folder under the system temp dir, removed with its contents at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

/// One frame of a snapshot file (SI units).
struct SnapFrame {
  double time = 0.0;
  std::vector<int> species;
  std::vector<double> radius;
  std::vector<std::array<double, 3>> position;
  std::vector<int> motion;  ///< −1 free, ≥ 0 prescribed; empty: all free
};

/// Writes dir/snapshots.h5 in the layout of docs/file-formats.md (all datasets, chunked, gzip).
void write_snapshots(const std::filesystem::path& file, const std::vector<std::string>& species_names,
                     const std::vector<SnapFrame>& frames);

}  // namespace demix::imaging::imgtest
