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

using hdf5::Handle;

void read_vec3(hid_t group, const std::string& where, const char* name, std::size_t n, std::vector<Vec3>& out) {
  std::vector<double> buf;
  const std::size_t m = hdf5::read_rows(group, where, name, H5T_NATIVE_DOUBLE, 3, buf);
  if (m != n) throw InputError(fmt::format("{}: dataset '{}' has {} rows, expected {}", where, name, m, n));
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = {buf[3 * k], buf[3 * k + 1], buf[3 * k + 2]};
}

template <class T>
void read_column(hid_t group, const std::string& where, const char* name, hid_t type, std::size_t n,
                 std::vector<T>& out) {
  const std::size_t m = hdf5::read_rows(group, where, name, type, 1, out);
  if (m != n) throw InputError(fmt::format("{}: dataset '{}' has {} rows, expected {}", where, name, m, n));
}

std::vector<std::string> read_species_names(hid_t file, const std::string& path) {
  hdf5::Strings names = hdf5::read_strings(file, "species_names");
  if (!names.problem.empty()) throw InputError(fmt::format("{}: /species_names {}", path, names.problem));
  return std::move(names.values);
}

}  // namespace

Dataset read_snapshots(const std::string& path) {
  const hdf5::QuietErrors quiet;  // we report errors ourselves
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(fmt::format("{}: not an HDF5 file (or cannot be read)", path));
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw InputError(fmt::format("{}: cannot open", path));
  Dataset d;
  d.source = path;
  d.species_names = read_species_names(file.id(), path);
  if (H5Lexists(file.id(), "frames", H5P_DEFAULT) <= 0)
    throw InputError(fmt::format("{}: group /frames missing", path));
  Handle frames(H5Gopen2(file.id(), "frames", H5P_DEFAULT), H5Gclose);
  std::vector<std::string> names = hdf5::link_names(frames.id());
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const std::string where = fmt::format("{}: frame {}", path, name);
    Handle g(H5Gopen2(frames.id(), name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw InputError(where + ": not a group");
    Frame f;
    for (const char* attr : {"time", "step"}) {
      if (H5Aexists(g.id(), attr) <= 0) throw InputError(fmt::format("{}: attribute '{}' missing", where, attr));
    }
    {
      Handle a(H5Aopen(g.id(), "time", H5P_DEFAULT), H5Aclose);
      if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &f.time) < 0) throw InputError(where + ": attribute 'time' unreadable");
      Handle b(H5Aopen(g.id(), "step", H5P_DEFAULT), H5Aclose);
      long long st = 0;
      if (H5Aread(b.id(), H5T_NATIVE_LLONG, &st) < 0) throw InputError(where + ": attribute 'step' unreadable");
      f.step = st;
    }
    std::vector<long long> ids;
    const std::size_t n = hdf5::read_rows(g.id(), where, "id", H5T_NATIVE_LLONG, 1, ids);
    f.id.assign(ids.begin(), ids.end());
    read_column(g.id(), where, "species", H5T_NATIVE_INT, n, f.species);
    read_column(g.id(), where, "radius", H5T_NATIVE_DOUBLE, n, f.radius);
    if (H5Lexists(g.id(), "motion", H5P_DEFAULT) > 0) {
      read_column(g.id(), where, "motion", H5T_NATIVE_INT, n, f.motion);
    } else {
      f.motion.assign(n, -1);
    }
    read_vec3(g.id(), where, "position", n, f.pos);
    read_vec3(g.id(), where, "velocity", n, f.vel);
    if (H5Lexists(g.id(), "omega", H5P_DEFAULT) > 0) {
      read_vec3(g.id(), where, "omega", n, f.omega);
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
    if (H5Lexists(g.id(), "contacts", H5P_DEFAULT) > 0) {
      const std::string cw = where + "/contacts";
      Handle c(H5Gopen2(g.id(), "contacts", H5P_DEFAULT), H5Gclose);
      std::vector<long long> ii, jj;
      const std::size_t m = hdf5::read_rows(c.id(), cw, "id_i", H5T_NATIVE_LLONG, 1, ii);
      read_column(c.id(), cw, "id_j", H5T_NATIVE_LLONG, m, jj);
      std::vector<Vec3> force, branch, point;
      read_vec3(c.id(), cw, "force", m, force);
      read_vec3(c.id(), cw, "branch", m, branch);
      read_vec3(c.id(), cw, "point", m, point);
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
