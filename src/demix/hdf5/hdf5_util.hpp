#pragma once
// What the HDF5 code of demix shares (demix_hdf5; used by demix_io, demix_analysis and
// demix_imaging): identifiers closed at scope exit, the guard that keeps HDF5's own error printing
// quiet while demix probes a file that may be missing, truncated or damaged (and reports the
// problem itself as an InputError naming the file and the dataset), and the readers of names,
// strings and numeric tables that the snapshot and checkpoint readers have in common.
#include <hdf5.h>

#include <cstddef>
#include <string>
#include <vector>

#include "demix/core/error.hpp"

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

/// An HDF5 identifier (file, group, dataset, dataspace, type, attribute, property list) that is
/// closed with its close function when the handle leaves scope. A negative identifier (a failed
/// open or create) is held but never closed: test it with valid().
class Handle {
 public:
  using Close = herr_t (*)(hid_t);
  Handle(hid_t id, Close closer) : id_(id), close_(closer) {}
  ~Handle() {
    if (id_ >= 0 && close_) close_(id_);
  }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&&) = delete;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and reports whether the close succeeded (a file's close is where HDF5 writes
  /// what it has buffered: writers check it).
  bool close() {
    const bool ok = id_ < 0 || !close_ || close_(id_) >= 0;
    id_ = -1;
    return ok;
  }

 private:
  hid_t id_;
  Close close_;
};

/// The names of the links in `group`, in increasing name order (the frames of a snapshot file).
std::vector<std::string> link_names(hid_t group);

/// The value of the string attribute `name` of `object` (fixed or variable length, ASCII or
/// UTF-8 as h5py writes it); "" when it does not exist or is not a string.
std::string read_string_attribute(hid_t object, const char* name);

/// The strings of the one-dimensional string dataset `name` under `location`.
struct Strings {
  std::vector<std::string> values;
  /// Why none could be read: "missing", "is not a one-dimensional string dataset" or "cannot be
  /// read (damaged file?)"; empty when `values` holds the dataset.
  std::string problem;
};
Strings read_strings(hid_t location, const char* name);

/// An open numeric dataset of shape (rows) or (rows, cols) (read_rows' first half).
struct RowShape {
  Handle dataset;
  std::size_t rows = 0, cols = 1;
};
/// Opens dataset `name` and reads its shape; InputError when it is missing, cannot be opened or
/// has a rank other than 1 or 2.
RowShape row_shape(hid_t group, const std::string& where, const char* name);
/// Reads the whole dataset into `out` (rows × cols values of `memory_type`); InputError if HDF5
/// cannot (a damaged or truncated file).
void read_all(const RowShape& shape, const std::string& where, const char* name, hid_t memory_type, void* out);

/// Reads the numeric dataset `name` under `group`, of shape (n) when cols = 1 or (n, cols), into
/// `out` converted to `memory_type`; returns n. InputError "<where>: dataset '<name>' …" when it
/// is missing, has another rank or column count, or cannot be read.
template <class T>
std::size_t read_rows(hid_t group, const std::string& where, const char* name, hid_t memory_type, std::size_t cols,
                      std::vector<T>& out) {
  const RowShape shape = row_shape(group, where, name);
  if (shape.cols != cols) {
    throw InputError(where + ": dataset '" + name + "' has " + std::to_string(shape.cols) + " columns, expected " +
                     std::to_string(cols));
  }
  out.resize(shape.rows * cols);
  read_all(shape, where, name, memory_type, out.data());
  return shape.rows;
}

}  // namespace demix::hdf5
