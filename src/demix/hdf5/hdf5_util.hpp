#pragma once
// What the HDF5 code of demix shares (demix_hdf5, header only; used by demix_io, demix_analysis and
// demix_imaging): the guard that keeps HDF5's own error printing quiet while demix probes a file
// that may be missing, truncated or damaged and reports the problem itself as an InputError.
#include <hdf5.h>

namespace demix::hdf5 {

/// Silences HDF5's automatic error-stack printing for the guard's lifetime and restores the
/// handler that was installed before (guards nest: each restores what it found).
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &handler_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, handler_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t handler_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace demix::hdf5
