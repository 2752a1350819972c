#include "demix/hdf5/hdf5_util.hpp"

#include <cstring>

namespace demix::hdf5 {

namespace {

herr_t append_name(hid_t, const char* name, const H5L_info_t*, void* names) {
  static_cast<std::vector<std::string>*>(names)->emplace_back(name);
  return 0;
}

/// A C string type of `size` bytes (H5T_VARIABLE: variable length) in the character set of
/// `stored` (ASCII or UTF-8, as the file holds it: h5py writes UTF-8).
Handle string_type_like(hid_t stored, std::size_t size) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.id(), size);
  H5Tset_cset(t.id(), H5Tget_cset(stored));
  return t;
}

}  // namespace

std::vector<std::string> link_names(hid_t group) {
  std::vector<std::string> names;
  hsize_t index = 0;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, append_name, &names);
  return names;
}

std::string read_string_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return {};
  Handle a(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return {};
  Handle stored(H5Aget_type(a.id()), H5Tclose);
  if (!stored.valid() || H5Tget_class(stored.id()) != H5T_STRING) return {};
  if (H5Tis_variable_str(stored.id()) > 0) {
    const Handle memory = string_type_like(stored.id(), H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(a.id(), memory.id(), &s) < 0 || s == nullptr) return {};
    std::string out(s);
    H5free_memory(s);
    return out;
  }
  const std::size_t n = H5Tget_size(stored.id());
  std::string buf(n, '\0');
  const Handle memory = string_type_like(stored.id(), n);
  if (H5Aread(a.id(), memory.id(), buf.data()) < 0) return {};
  buf.resize(strnlen(buf.c_str(), n));
  return buf;
}

Strings read_strings(hid_t location, const char* name) {
  Strings out;
  if (H5Lexists(location, name, H5P_DEFAULT) <= 0) {
    out.problem = "missing";
    return out;
  }
  Handle d(H5Dopen2(location, name, H5P_DEFAULT), H5Dclose);
  Handle stored(d.valid() ? H5Dget_type(d.id()) : -1, H5Tclose);
  Handle space(d.valid() ? H5Dget_space(d.id()) : -1, H5Sclose);
  if (!stored.valid() || !space.valid() || H5Tget_class(stored.id()) != H5T_STRING ||
      H5Sget_simple_extent_ndims(space.id()) != 1) {
    out.problem = "is not a one-dimensional string dataset";
    return out;
  }
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.id(), &n, nullptr);
  const std::size_t count = static_cast<std::size_t>(n);
  if (H5Tis_variable_str(stored.id()) > 0) {
    std::vector<char*> s(count, nullptr);
    const Handle memory = string_type_like(stored.id(), H5T_VARIABLE);
    if (count > 0 && H5Dread(d.id(), memory.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) {
      out.problem = "cannot be read (damaged file?)";
      return out;
    }
    for (char* c : s) out.values.emplace_back(c ? c : "");
    if (count > 0) H5Dvlen_reclaim(memory.id(), space.id(), H5P_DEFAULT, s.data());
    return out;
  }
  const std::size_t len = H5Tget_size(stored.id());
  std::vector<char> buf(count * len, '\0');
  const Handle memory = string_type_like(stored.id(), len);
  if (count > 0 && H5Dread(d.id(), memory.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
    out.problem = "cannot be read (damaged file?)";
    return out;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const char* p = buf.data() + i * len;
    out.values.emplace_back(p, strnlen(p, len));
  }
  return out;
}

RowShape row_shape(hid_t group, const std::string& where, const char* name) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) throw InputError(where + ": dataset '" + name + "' is missing");
  RowShape shape{Handle(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose)};
  if (!shape.dataset.valid()) throw InputError(where + ": dataset '" + name + "' cannot be opened");
  const Handle space(H5Dget_space(shape.dataset.id()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.id()) : -1;
  if (rank < 1 || rank > 2) throw InputError(where + ": dataset '" + name + "' has rank " + std::to_string(rank));
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space.id(), dims, nullptr);
  shape.rows = static_cast<std::size_t>(dims[0]);
  shape.cols = static_cast<std::size_t>(dims[1]);
  return shape;
}

void read_all(const RowShape& shape, const std::string& where, const char* name, hid_t memory_type, void* out) {
  if (shape.rows * shape.cols == 0) return;
  if (H5Dread(shape.dataset.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
    throw InputError(where + ": dataset '" + name + "' cannot be read (damaged file?)");
  }
}

}  // namespace demix::hdf5
