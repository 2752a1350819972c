// The HDF5 quiet-error guard (hdf5/hdf5_util.hpp): while it lives, a failed HDF5 call prints
// nothing; afterwards the handler found before is back, also when guards nest.
#include <gtest/gtest.h>

#include <string>

#include "demix/hdf5/hdf5_util.hpp"

namespace {

H5E_auto2_t current_handler() {
  H5E_auto2_t f = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &f, &data);
  return f;
}

/// Opens a file that does not exist and returns what HDF5 printed on standard error.
std::string stderr_of_failed_open() {
  testing::internal::CaptureStderr();
  const hid_t f = H5Fopen("/nonexistent/demix-test.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_LT(f, 0);
  return testing::internal::GetCapturedStderr();
}

TEST(Hdf5QuietErrors, SilencesAFailedCallAndRestoresThePrinterAfterwards) {
  const H5E_auto2_t before = current_handler();
  ASSERT_NE(before, nullptr) << "HDF5 prints its error stack by default";
  EXPECT_FALSE(stderr_of_failed_open().empty()) << "without the guard HDF5 prints the failure";
  {
    const demix::hdf5::QuietErrors quiet;
    EXPECT_EQ(current_handler(), nullptr);
    EXPECT_EQ(stderr_of_failed_open(), "");
  }
  EXPECT_EQ(current_handler(), before);
  EXPECT_FALSE(stderr_of_failed_open().empty());
}

TEST(Hdf5QuietErrors, NestedGuardsRestoreWhatEachFound) {
  const H5E_auto2_t before = current_handler();
  {
    const demix::hdf5::QuietErrors outer;
    {
      const demix::hdf5::QuietErrors inner;
      EXPECT_EQ(current_handler(), nullptr);
    }
    EXPECT_EQ(current_handler(), nullptr) << "the inner guard must restore the outer guard's silence";
    EXPECT_EQ(stderr_of_failed_open(), "");
  }
  EXPECT_EQ(current_handler(), before);
}

}  // namespace
