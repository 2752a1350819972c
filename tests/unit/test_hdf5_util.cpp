// The HDF5 helpers (hdf5/hdf5_util.hpp). The quiet-error guard: while it lives, a failed HDF5
// call prints nothing; afterwards the handler found before is back, also when guards nest. The
// handle closes what it holds; the readers return what a file written here holds (fixed and
// variable-length strings, UTF-8 included; numeric tables of one and three columns) and name the
// dataset and what is wrong with it otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "demix/core/error.hpp"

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

/// A scratch HDF5 file (removed at the end) with the datasets and attributes the readers meet.
class Hdf5File : public testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() / ("demix_hdf5_util_" + std::to_string(getpid()) + ".h5");
    file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(file_, 0);
  }
  void TearDown() override {
    H5Fclose(file_);
    std::filesystem::remove(path_);
  }
  /// A (rows × cols) double dataset holding 0, 1, 2, … (rank 1 when cols = 0).
  void put_doubles(const char* name, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    std::vector<double> v(rows * (cols ? cols : 1));
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<double>(k);
    const hid_t space = H5Screate_simple(cols ? 2 : 1, dims, nullptr);
    const hid_t ds = H5Dcreate2(file_, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (!v.empty()) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(ds);
    H5Sclose(space);
  }
  /// A string dataset, fixed length (`size` bytes) or variable length (size 0), in UTF-8.
  void put_strings(const char* name, const std::vector<std::string>& values, std::size_t size) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, size ? size : H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const hsize_t n = values.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t ds = H5Dcreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (size) {
      std::vector<char> buf(values.size() * size, '\0');
      for (std::size_t k = 0; k < values.size(); ++k) values[k].copy(&buf[k * size], size);
      H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    } else {
      std::vector<const char*> ptr;
      for (const std::string& v : values) ptr.push_back(v.c_str());
      H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptr.data());
    }
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(type);
  }
  std::filesystem::path path_;
  hid_t file_ = -1;
};

TEST_F(Hdf5File, HandleClosesWhatItHoldsAndSaysWhetherClosingWorked) {
  hid_t id = -1;
  {
    const demix::hdf5::Handle g(H5Gcreate2(file_, "g", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    ASSERT_TRUE(g.valid());
    id = g.id();
    EXPECT_GT(H5Iis_valid(id), 0);
  }
  EXPECT_LE(H5Iis_valid(id), 0) << "the group is still open after its handle left scope";
  demix::hdf5::Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  EXPECT_TRUE(s.close());
  EXPECT_FALSE(s.valid());
  const demix::hdf5::QuietErrors quiet;
  demix::hdf5::Handle failed(H5Gopen2(file_, "no such group", H5P_DEFAULT), H5Gclose);
  EXPECT_FALSE(failed.valid());
  EXPECT_TRUE(failed.close()) << "a failed open holds nothing to close";
}

TEST_F(Hdf5File, LinkNamesAreInNameOrder) {
  for (const char* name : {"000002", "000000", "000001"}) {
    H5Gclose(H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  }
  EXPECT_EQ(demix::hdf5::link_names(file_), (std::vector<std::string>{"000000", "000001", "000002"}));
}

TEST_F(Hdf5File, StringsOfFixedAndVariableLengthReadBackAndProblemsAreNamed) {
  const std::vector<std::string> names{"2mm", "3mm", "gl\u00e4s"};  // one non-ASCII name (h5py writes UTF-8)
  put_strings("fixed", names, 8);
  put_strings("variable", names, 0);
  put_doubles("numbers", 3, 0);
  EXPECT_EQ(demix::hdf5::read_strings(file_, "fixed").values, names);
  EXPECT_EQ(demix::hdf5::read_strings(file_, "variable").values, names);
  EXPECT_EQ(demix::hdf5::read_strings(file_, "absent").problem, "missing");
  const demix::hdf5::Strings numbers = demix::hdf5::read_strings(file_, "numbers");
  EXPECT_TRUE(numbers.values.empty());
  EXPECT_EQ(numbers.problem, "is not a one-dimensional string dataset");

  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(file_, "format", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* value = "demix-snapshots";
  H5Awrite(a, type, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  EXPECT_EQ(demix::hdf5::read_string_attribute(file_, "format"), "demix-snapshots");
  EXPECT_EQ(demix::hdf5::read_string_attribute(file_, "absent"), "");
}

TEST_F(Hdf5File, RowsReadBackWithTheirShapeAndMismatchesNameTheDataset) {
  put_doubles("column", 4, 0);
  put_doubles("vectors", 2, 3);
  put_doubles("empty", 0, 3);
  std::vector<double> v;
  EXPECT_EQ(demix::hdf5::read_rows(file_, "f", "column", H5T_NATIVE_DOUBLE, 1, v), 4u);
  EXPECT_EQ(v, (std::vector<double>{0, 1, 2, 3}));
  std::vector<std::int64_t> ints;
  EXPECT_EQ(demix::hdf5::read_rows(file_, "f", "column", H5T_NATIVE_INT64, 1, ints), 4u);  // converted by HDF5
  EXPECT_EQ(ints, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(demix::hdf5::read_rows(file_, "f", "vectors", H5T_NATIVE_DOUBLE, 3, v), 2u);
  EXPECT_EQ(v, (std::vector<double>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(demix::hdf5::read_rows(file_, "f", "empty", H5T_NATIVE_DOUBLE, 3, v), 0u);
  EXPECT_TRUE(v.empty());
  const demix::hdf5::QuietErrors quiet;
  auto message = [&](const char* name, std::size_t cols) {
    try {
      demix::hdf5::read_rows(file_, "run.h5 frame 000003", name, H5T_NATIVE_DOUBLE, cols, v);
    } catch (const demix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("vectors", 1), "run.h5 frame 000003: dataset 'vectors' has 3 columns, expected 1");
  EXPECT_EQ(message("column", 3), "run.h5 frame 000003: dataset 'column' has 1 columns, expected 3");
  EXPECT_EQ(message("absent", 1), "run.h5 frame 000003: dataset 'absent' is missing");
}

}  // namespace
