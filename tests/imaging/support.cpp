#include "support.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "demix/imaging/purging_fit.hpp"

namespace demix::imaging::imgtest {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& tag) {
  static int counter = 0;
  path_ = fs::temp_directory_path() /
          ("demix-imaging-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

namespace {

template <class T>
void write_dataset(hid_t group, const char* name, hid_t file_type, hid_t mem_type, const std::vector<T>& data,
                   hsize_t rows, hsize_t cols) {
  const int rank = cols > 1 ? 2 : 1;
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  if (rows > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, 4096), cols};
    H5Pset_chunk(plist, rank, chunk);
    H5Pset_deflate(plist, 4);
  }
  const hid_t d = H5Dcreate2(group, name, file_type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("cannot create test dataset");
  if (rows > 0) H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(d);
  H5Pclose(plist);
  H5Sclose(space);
}

}  // namespace

void write_snapshots(const fs::path& file, const std::vector<std::string>& species_names,
                     const std::vector<SnapFrame>& frames) {
  const hid_t f = H5Fcreate(file.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot create test snapshot file");
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, H5T_VARIABLE);
  {
    const char* fmt = "demix-snapshots";
    const hid_t a = H5Acreate2(f, "format", str, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, str, &fmt);
    H5Aclose(a);
    const int version = 1;
    const hid_t b = H5Acreate2(f, "version", H5T_STD_I32LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(b, H5T_NATIVE_INT, &version);
    H5Aclose(b);
  }
  {
    std::vector<const char*> names;
    for (const std::string& s : species_names) names.push_back(s.c_str());
    const hsize_t n = names.size();
    const hid_t sp = H5Screate_simple(1, &n, nullptr);
    const hid_t d = H5Dcreate2(f, "species_names", str, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, str, H5S_ALL, H5S_ALL, H5P_DEFAULT, names.data());
    H5Dclose(d);
    H5Sclose(sp);
  }
  const hid_t frames_g = H5Gcreate2(f, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const SnapFrame& fr = frames[i];
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", i);
    const hid_t g = H5Gcreate2(frames_g, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t ta = H5Acreate2(g, "time", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(ta, H5T_NATIVE_DOUBLE, &fr.time);
    H5Aclose(ta);
    const long long step = static_cast<long long>(std::llround(fr.time / 1e-5));
    const hid_t sa = H5Acreate2(g, "step", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(sa, H5T_NATIVE_LLONG, &step);
    H5Aclose(sa);
    const std::size_t n = fr.species.size();
    std::vector<long long> id(n);
    const std::vector<int> motion = fr.motion.empty() ? std::vector<int>(n, -1) : fr.motion;
    std::vector<double> pos(3 * n), zeros(3 * n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      id[k] = static_cast<long long>(k);
      for (std::size_t c = 0; c < 3; ++c) pos[3 * k + c] = fr.position[k][c];
    }
    write_dataset(g, "id", H5T_STD_I64LE, H5T_NATIVE_LLONG, id, n, 1);
    write_dataset(g, "species", H5T_STD_I32LE, H5T_NATIVE_INT, fr.species, n, 1);
    write_dataset(g, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, fr.radius, n, 1);
    write_dataset(g, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, pos, n, 3);
    write_dataset(g, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, zeros, n, 3);
    write_dataset(g, "omega", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, zeros, n, 3);
    write_dataset(g, "motion", H5T_STD_I32LE, H5T_NATIVE_INT, motion, n, 1);
    H5Gclose(g);
  }
  H5Gclose(frames_g);
  H5Tclose(str);
  H5Sclose(scalar);
  H5Fclose(f);
}

}  // namespace demix::imaging::imgtest
