#include "demix/io/checkpoint.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"
#include "demix/hdf5/hdf5_util.hpp"

namespace demix {

namespace {

constexpr int kVersion = 1;

using hdf5::Handle;

template <class T>
void put(hid_t f, const char* name, hid_t type, const std::vector<T>& v, hsize_t cols = 1) {
  const hsize_t dims[2] = {static_cast<hsize_t>(v.size()) / cols, cols};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t ds = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0 || (!v.empty() && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)) {
    H5Sclose(space);
    throw SimulationError(fmt::format("checkpoint: writing {} failed", name));
  }
  H5Dclose(ds);
  H5Sclose(space);
}

void put_vec3(hid_t f, const char* name, const std::vector<Vec3>& v) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const Vec3& x : v) flat.insert(flat.end(), {x.x, x.y, x.z});
  put(f, name, H5T_NATIVE_DOUBLE, flat, 3);
}

template <class T>
std::vector<T> get(hid_t f, const std::string& file, const char* name, hid_t type) {
  std::vector<T> v;
  hdf5::read_rows(f, fmt::format("checkpoint '{}'", file), name, type, 1, v);
  return v;
}

std::vector<Vec3> get_vec3(hid_t f, const std::string& file, const char* name) {
  std::vector<double> flat;
  hdf5::read_rows(f, fmt::format("checkpoint '{}'", file), name, H5T_NATIVE_DOUBLE, 3, flat);
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = {flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]};
  return v;
}

void put_meta(hid_t f, const CheckpointMeta& meta) {
  const hid_t g = H5Gcreate2(f, "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t space = H5Screate(H5S_SCALAR);
  auto attribute = [&](const std::string& name, hid_t type, const void* value) {
    const hid_t a = H5Acreate2(g, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    const bool ok = a >= 0 && H5Awrite(a, type, value) >= 0;
    if (a >= 0) H5Aclose(a);
    if (!ok) throw SimulationError(fmt::format("checkpoint: writing run/{} failed", name));
  };
  for (const auto& [name, v] : meta.ints) attribute(name, H5T_NATIVE_INT64, &v);
  for (const auto& [name, v] : meta.reals) attribute(name, H5T_NATIVE_DOUBLE, &v);
  H5Sclose(space);
  H5Gclose(g);
}

herr_t read_meta_attribute(hid_t g, const char* name, const H5A_info_t*, void* out) {
  auto& meta = *static_cast<CheckpointMeta*>(out);
  const hid_t a = H5Aopen(g, name, H5P_DEFAULT);
  if (a < 0) return -1;
  const hid_t type = H5Aget_type(a);
  const H5T_class_t cls = H5Tget_class(type);
  herr_t st = -1;
  if (cls == H5T_INTEGER) {
    std::int64_t v = 0;
    st = H5Aread(a, H5T_NATIVE_INT64, &v);
    meta.ints[name] = v;
  } else if (cls == H5T_FLOAT) {
    double v = 0.0;
    st = H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    meta.reals[name] = v;
  }
  H5Tclose(type);
  H5Aclose(a);
  return st < 0 ? -1 : 0;
}

CheckpointMeta get_meta(hid_t f, const std::string& file) {
  CheckpointMeta meta;
  if (H5Lexists(f, "run", H5P_DEFAULT) <= 0) return meta;
  const hid_t g = H5Gopen2(f, "run", H5P_DEFAULT);
  hsize_t idx = 0;
  const herr_t st = g >= 0 ? H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, &idx, read_meta_attribute, &meta) : -1;
  if (g >= 0) H5Gclose(g);
  if (st < 0) throw InputError(fmt::format("checkpoint '{}': group /run cannot be read (damaged file?)", file));
  return meta;
}

}  // namespace

void write_checkpoint(const Simulation& sim, const std::string& path, const CheckpointMeta& meta) {
  // A checkpoint is what a run falls back to: never one with a non-finite value in it.
  sim.check_finite();
  const std::string tmp = temp_path_for(path).string();
  try {
    Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (f.id() < 0) throw FileError(fmt::format("cannot create checkpoint '{}'", tmp));
    const Particles& p = sim.particles();
    const std::size_t n = p.n_owned;
    const EngineState s = sim.export_state();
    put(f.id(), "version", H5T_NATIVE_INT, std::vector<int>{kVersion});
    put(f.id(), "time", H5T_NATIVE_DOUBLE, std::vector<double>{s.time});
    put(f.id(), "counters", H5T_NATIVE_INT64, std::vector<std::int64_t>{s.step, s.rebuilds});
    put(f.id(), "id", H5T_NATIVE_INT64, std::vector<std::int64_t>(p.id.begin(), p.id.begin() + static_cast<long>(n)));
    put(f.id(), "species", H5T_NATIVE_INT,
        std::vector<int>(p.species.begin(), p.species.begin() + static_cast<long>(n)));
    put(f.id(), "motion", H5T_NATIVE_INT, std::vector<int>(p.motion.begin(), p.motion.begin() + static_cast<long>(n)));
    put(f.id(), "radius", H5T_NATIVE_DOUBLE,
        std::vector<double>(p.radius.begin(), p.radius.begin() + static_cast<long>(n)));
    put(f.id(), "mass", H5T_NATIVE_DOUBLE, std::vector<double>(p.mass.begin(), p.mass.begin() + static_cast<long>(n)));
    auto owned = [n](const std::vector<Vec3>& v) {
      return std::vector<Vec3>(v.begin(), v.begin() + static_cast<long>(n));
    };
    put_vec3(f.id(), "position", owned(p.pos));
    put_vec3(f.id(), "velocity", owned(p.vel));
    put_vec3(f.id(), "omega", owned(p.omega));
    put_vec3(f.id(), "force", owned(p.force));
    put_vec3(f.id(), "torque", owned(p.torque));
    put_vec3(f.id(), "x_at_build", s.x_at_build);
    put(f.id(), "spring_keys", H5T_NATIVE_UINT64, s.spring_keys);
    put_vec3(f.id(), "springs", s.springs);
    put_vec3(f.id(), "wall_springs", s.wall_springs);
    put_vec3(f.id(), "plane_points", s.walls.plane_points);
    put_vec3(f.id(), "plane_normals", s.walls.plane_normals);
    put_vec3(f.id(), "cylinder_points", s.walls.cylinder_points);
    put_vec3(f.id(), "cylinder_axes", s.walls.cylinder_axes);
    put_meta(f.id(), meta);
    if (H5Fflush(f.id(), H5F_SCOPE_GLOBAL) < 0) throw SimulationError("checkpoint: flush failed");
    if (!f.close()) throw SimulationError(fmt::format("checkpoint: closing {} failed", tmp));
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);  // a half-written checkpoint is never left behind
    throw;
  }
  publish(tmp, path);
}

CheckpointMeta read_checkpoint(Simulation& sim, const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(fmt::format("checkpoint '{}' does not exist", path));
  const hdf5::QuietErrors quiet;  // errors become InputError, not HDF5 stack dumps
  const Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (f.id() < 0) throw InputError(fmt::format("checkpoint '{}' is not a readable HDF5 file (truncated?)", path));
  const auto version = get<int>(f.id(), path, "version", H5T_NATIVE_INT);
  if (version.size() != 1 || version[0] != kVersion) {
    throw InputError(
        fmt::format("checkpoint '{}' has an unknown version; this demix reads version {}", path, kVersion));
  }
  const auto id = get<std::int64_t>(f.id(), path, "id", H5T_NATIVE_INT64);
  const auto species = get<int>(f.id(), path, "species", H5T_NATIVE_INT);
  const auto motion = get<int>(f.id(), path, "motion", H5T_NATIVE_INT);
  const auto radius = get<double>(f.id(), path, "radius", H5T_NATIVE_DOUBLE);
  const auto mass = get<double>(f.id(), path, "mass", H5T_NATIVE_DOUBLE);
  const auto pos = get_vec3(f.id(), path, "position");
  const auto vel = get_vec3(f.id(), path, "velocity");
  const auto omega = get_vec3(f.id(), path, "omega");
  const auto force = get_vec3(f.id(), path, "force");
  const auto torque = get_vec3(f.id(), path, "torque");
  const std::size_t n = id.size();
  for (std::size_t k : {species.size(), motion.size(), radius.size(), mass.size(), pos.size(), vel.size(), omega.size(),
                        force.size(), torque.size()}) {
    if (k != n) throw InputError(fmt::format("checkpoint '{}': particle arrays of different lengths", path));
  }
  if (sim.particles().size() != 0) throw InputError("read_checkpoint expects a simulation without particles");
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    p.add(id[i], species[i], radius[i], mass[i], pos[i], vel[i], omega[i], motion[i]);
    p.force[i] = force[i];
    p.torque[i] = torque[i];
  }
  EngineState s;
  s.time = get<double>(f.id(), path, "time", H5T_NATIVE_DOUBLE).at(0);
  const auto counters = get<std::int64_t>(f.id(), path, "counters", H5T_NATIVE_INT64);
  if (counters.size() != 2) throw InputError(fmt::format("checkpoint '{}': bad counters", path));
  s.step = counters[0];
  s.rebuilds = counters[1];
  s.x_at_build = get_vec3(f.id(), path, "x_at_build");
  s.spring_keys = get<std::uint64_t>(f.id(), path, "spring_keys", H5T_NATIVE_UINT64);
  s.springs = get_vec3(f.id(), path, "springs");
  s.wall_springs = get_vec3(f.id(), path, "wall_springs");
  s.walls.plane_points = get_vec3(f.id(), path, "plane_points");
  s.walls.plane_normals = get_vec3(f.id(), path, "plane_normals");
  s.walls.cylinder_points = get_vec3(f.id(), path, "cylinder_points");
  s.walls.cylinder_axes = get_vec3(f.id(), path, "cylinder_axes");
  if (s.springs.size() != s.spring_keys.size())
    throw InputError(fmt::format("checkpoint '{}': springs and keys differ in length", path));
  CheckpointMeta meta = get_meta(f.id(), path);
  sim.resume(std::move(p), s);
  return meta;
}

}  // namespace demix
