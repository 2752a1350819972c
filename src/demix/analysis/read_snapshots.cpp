// Reader for our snapshots.h5 (docs/file-formats.md).
#include <fmt/format.h>
#include <hdf5.h>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"
#include "demix/hdf5/hdf5_util.hpp"

namespace demix::analysis {

namespace {

/// Closes an HDF5 handle when it leaves scope.
struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t h, herr_t (*c)(hid_t)) : id(h), close(c) {}
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

/// Reads dataset `name` of shape (n) or (n, cols) into out; returns n.
template <class T>
hsize_t read_array(hid_t group, const std::string& where, const char* name, hid_t mem_type, hsize_t cols,
                   std::vector<T>& out) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) throw InputError(fmt::format("{}: dataset '{}' missing", where, name));
  Handle ds(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (ds.id < 0) throw InputError(fmt::format("{}: cannot open dataset '{}'", where, name));
  Handle space(H5Dget_space(ds.id), H5Sclose);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) throw InputError(fmt::format("{}: dataset '{}' has rank {}", where, name, rank));
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  const hsize_t c = rank == 2 ? dims[1] : 1;
  if (c != cols) throw InputError(fmt::format("{}: dataset '{}' has {} columns, expected {}", where, name, c, cols));
  out.resize(static_cast<std::size_t>(dims[0] * cols));
  if (dims[0] > 0 && H5Dread(ds.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(fmt::format("{}: dataset '{}' cannot be read (damaged file?)", where, name));
  return dims[0];
}

void read_vec3(hid_t group, const std::string& where, const char* name, std::size_t n, std::vector<Vec3>& out) {
  std::vector<double> buf;
  const hsize_t m = read_array(group, where, name, H5T_NATIVE_DOUBLE, 3, buf);
  if (m != n) throw InputError(fmt::format("{}: dataset '{}' has {} rows, expected {}", where, name, m, n));
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = {buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]};
}

template <class T>
void read_column(hid_t group, const std::string& where, const char* name, hid_t type, std::size_t n,
                 std::vector<T>& out) {
  const hsize_t m = read_array(group, where, name, type, 1, out);
  if (m != n) throw InputError(fmt::format("{}: dataset '{}' has {} rows, expected {}", where, name, m, n));
}

std::vector<std::string> read_strings(hid_t file, const std::string& path) {
  const std::string where = fmt::format("{}: /species_names", path);
  if (H5Lexists(file, "species_names", H5P_DEFAULT) <= 0) throw InputError(where + " missing");
  Handle ds(H5Dopen2(file, "species_names", H5P_DEFAULT), H5Dclose);
  Handle type(H5Dget_type(ds.id), H5Tclose);
  Handle space(H5Dget_space(ds.id), H5Sclose);
  if (ds.id < 0 || type.id < 0 || H5Tget_class(type.id) != H5T_STRING)
    throw InputError(where + " is not a string dataset");
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  std::vector<std::string> names;
  if (n <= 0) return names;
  if (H5Tis_variable_str(type.id) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id, H5T_VARIABLE);
    std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
    if (H5Dread(ds.id, mem.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      throw InputError(where + " cannot be read");
    for (char* s : buf) names.emplace_back(s ? s : "");
    H5Dvlen_reclaim(mem.id, space.id, H5P_DEFAULT, buf.data());
  } else {
    const std::size_t len = H5Tget_size(type.id);
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id, len);
    std::vector<char> buf(static_cast<std::size_t>(n) * len, '\0');
    if (H5Dread(ds.id, mem.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      throw InputError(where + " cannot be read");
    for (hssize_t k = 0; k < n; ++k) {
      const char* s = &buf[static_cast<std::size_t>(k) * len];
      names.emplace_back(s, strnlen(s, len));
    }
  }
  return names;
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

Dataset read_snapshots(const std::string& path) {
  const hdf5::QuietErrors quiet;  // we report errors ourselves
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(fmt::format("{}: not an HDF5 file (or cannot be read)", path));
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file.id < 0) throw InputError(fmt::format("{}: cannot open", path));
  Dataset d;
  d.source = path;
  d.species_names = read_strings(file.id, path);
  if (H5Lexists(file.id, "frames", H5P_DEFAULT) <= 0) throw InputError(fmt::format("{}: group /frames missing", path));
  Handle frames(H5Gopen2(file.id, "frames", H5P_DEFAULT), H5Gclose);
  std::vector<std::string> names;
  H5Literate(frames.id, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const std::string where = fmt::format("{}: frame {}", path, name);
    Handle g(H5Gopen2(frames.id, name.c_str(), H5P_DEFAULT), H5Gclose);
    if (g.id < 0) throw InputError(where + ": not a group");
    Frame f;
    for (const char* attr : {"time", "step"}) {
      if (H5Aexists(g.id, attr) <= 0) throw InputError(fmt::format("{}: attribute '{}' missing", where, attr));
    }
    {
      Handle a(H5Aopen(g.id, "time", H5P_DEFAULT), H5Aclose);
      if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &f.time) < 0) throw InputError(where + ": attribute 'time' unreadable");
      Handle b(H5Aopen(g.id, "step", H5P_DEFAULT), H5Aclose);
      long long st = 0;
      if (H5Aread(b.id, H5T_NATIVE_LLONG, &st) < 0) throw InputError(where + ": attribute 'step' unreadable");
      f.step = st;
    }
    std::vector<long long> ids;
    const hsize_t n = read_array(g.id, where, "id", H5T_NATIVE_LLONG, 1, ids);
    f.id.assign(ids.begin(), ids.end());
    read_column(g.id, where, "species", H5T_NATIVE_INT, n, f.species);
    read_column(g.id, where, "radius", H5T_NATIVE_DOUBLE, n, f.radius);
    if (H5Lexists(g.id, "motion", H5P_DEFAULT) > 0) {
      read_column(g.id, where, "motion", H5T_NATIVE_INT, n, f.motion);
    } else {
      f.motion.assign(n, -1);
    }
    read_vec3(g.id, where, "position", n, f.pos);
    read_vec3(g.id, where, "velocity", n, f.vel);
    if (H5Lexists(g.id, "omega", H5P_DEFAULT) > 0) {
      read_vec3(g.id, where, "omega", n, f.omega);
    } else {
      f.omega.assign(n, Vec3{});
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (f.species[k] < 0 || static_cast<std::size_t>(f.species[k]) >= d.species_names.size())
        throw InputError(fmt::format("{}: particle {} has species {} (file names {} species)", where, f.id[k],
                                     f.species[k], d.species_names.size()));
      if (!(f.radius[k] > 0) || !std::isfinite(f.radius[k]))
        throw InputError(fmt::format("{}: particle {} has radius {}", where, f.id[k], f.radius[k]));
    }
    if (H5Lexists(g.id, "contacts", H5P_DEFAULT) > 0) {
      const std::string cw = where + "/contacts";
      Handle c(H5Gopen2(g.id, "contacts", H5P_DEFAULT), H5Gclose);
      std::vector<long long> ii, jj;
      const hsize_t m = read_array(c.id, cw, "id_i", H5T_NATIVE_LLONG, 1, ii);
      read_column(c.id, cw, "id_j", H5T_NATIVE_LLONG, m, jj);
      std::vector<Vec3> force, branch, point;
      read_vec3(c.id, cw, "force", m, force);
      read_vec3(c.id, cw, "branch", m, branch);
      read_vec3(c.id, cw, "point", m, point);
      f.has_contacts = true;
      f.contacts.resize(m);
      for (std::size_t k = 0; k < m; ++k) f.contacts[k] = {ii[k], jj[k], force[k], branch[k], point[k]};
    }
    d.frames.push_back(std::move(f));
  }
  if (d.frames.empty()) throw InputError(fmt::format("{}: no frames", path));
  return d;
}

}  // namespace demix::analysis
