#include "demix/io/snapshot_writer.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>
#include <hdf5.h>

#include "demix/core/error.hpp"

namespace demix {

namespace {

void check(herr_t status, const char* what) {
  if (status < 0) throw SimulationError(fmt::format("HDF5: {} failed", what));
}

/// Writes a chunked, gzip-compressed dataset of shape (n) or (n, 3).
template <class T>
void write_dataset(hid_t group, const char* name, hid_t type, const T* data, hsize_t n, hsize_t cols) {
  const hsize_t dims[2] = {n, cols};
  const int rank = cols == 1 ? 1 : 2;
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  if (n > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(n, 65536), cols};
    H5Pset_chunk(plist, rank, chunk);
    H5Pset_shuffle(plist);
    H5Pset_deflate(plist, 4);
  }
  const hid_t ds = H5Dcreate2(group, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  if (ds < 0) throw SimulationError(fmt::format("HDF5: cannot create dataset {}", name));
  if (n > 0) check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  H5Dclose(ds);
  H5Pclose(plist);
  H5Sclose(space);
}

void write_attribute(hid_t obj, const char* name, hid_t type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, type, value), name);
  H5Aclose(a);
  H5Sclose(space);
}

void write_string_attribute(hid_t obj, const char* name, const std::string& v) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, v.size() + 1);
  write_attribute(obj, name, type, v.c_str());
  H5Tclose(type);
}

}  // namespace

SnapshotWriter::SnapshotWriter(const std::string& dir, const std::vector<std::string>& species_names) : dir_(dir) {
  const std::string tmp = (std::filesystem::path(dir) / "snapshots.h5.tmp").string();
  const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw InputError(fmt::format("cannot create '{}'", tmp));
  file_ = f;
  write_string_attribute(f, "format", "demix-snapshots");
  const int version = 1;
  write_attribute(f, "version", H5T_NATIVE_INT, &version);
  // Species names as a fixed-length string dataset.
  std::size_t len = 1;
  for (const auto& s : species_names) len = std::max(len, s.size() + 1);
  std::vector<char> buf(species_names.size() * len, '\0');
  for (std::size_t k = 0; k < species_names.size(); ++k) species_names[k].copy(&buf[k * len], len - 1);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, len);
  write_dataset(f, "species_names", type, buf.data(), species_names.size(), 1);
  H5Tclose(type);
  const hid_t g = H5Gcreate2(f, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
}

SnapshotWriter::~SnapshotWriter() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));  // abandoned: leaves the .tmp file
}

void SnapshotWriter::write(const Particles& p, double time, long long step) {
  const hid_t f = static_cast<hid_t>(file_);
  const std::string name = fmt::format("frames/{:06d}", frames_);
  const hid_t g = H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  write_attribute(g, "time", H5T_NATIVE_DOUBLE, &time);
  const long long st = step;
  write_attribute(g, "step", H5T_NATIVE_LLONG, &st);
  const hsize_t n = p.n_owned;
  write_dataset(g, "id", H5T_NATIVE_INT64, p.id.data(), n, 1);
  write_dataset(g, "species", H5T_NATIVE_INT, p.species.data(), n, 1);
  write_dataset(g, "motion", H5T_NATIVE_INT, p.motion.data(), n, 1);
  write_dataset(g, "radius", H5T_NATIVE_DOUBLE, p.radius.data(), n, 1);
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  write_dataset(g, "position", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(p.pos.data()), n, 3);
  write_dataset(g, "velocity", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(p.vel.data()), n, 3);
  write_dataset(g, "omega", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(p.omega.data()), n, 3);
  H5Gclose(g);
  check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  times_.push_back(time);
  counts_.push_back(p.n_owned);
  ++frames_;
}

void SnapshotWriter::write(const Simulation& sim, bool with_contacts) {
  write(sim.particles, sim.time(), sim.step_count());
  if (!with_contacts) return;
  // A pair through a periodic image is listed by both owners: keep the record with id_i < id_j.
  std::vector<std::int64_t> id_i, id_j;
  std::vector<Vec3> force, branch, point;
  for (const ContactRecord& c : sim.contacts()) {
    if (c.id_j >= 0 && c.j >= sim.particles.n_owned && c.id_i > c.id_j) continue;
    id_i.push_back(c.id_i);
    id_j.push_back(c.id_j);
    force.push_back(c.force);
    branch.push_back(c.branch);
    point.push_back(c.point);
  }
  const hid_t f = static_cast<hid_t>(file_);
  const std::string name = fmt::format("frames/{:06d}/contacts", frames_ - 1);
  const hid_t g = H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = id_i.size();
  write_dataset(g, "id_i", H5T_NATIVE_INT64, id_i.data(), n, 1);
  write_dataset(g, "id_j", H5T_NATIVE_INT64, id_j.data(), n, 1);
  write_dataset(g, "force", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(force.data()), n, 3);
  write_dataset(g, "branch", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(branch.data()), n, 3);
  write_dataset(g, "point", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(point.data()), n, 3);
  H5Gclose(g);
  check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
}

void SnapshotWriter::close() {
  if (file_ < 0) return;
  H5Fclose(static_cast<hid_t>(file_));
  file_ = -1;
  namespace fs = std::filesystem;
  fs::rename(fs::path(dir_) / "snapshots.h5.tmp", fs::path(dir_) / "snapshots.h5");
  // XDMF: a temporal collection of polyvertex grids pointing into snapshots.h5.
  const std::string tmp = (fs::path(dir_) / "snapshots.xdmf.tmp").string();
  {
    auto x = fmt::output_file(tmp);
    x.print("<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
            "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (int k = 0; k < frames_; ++k) {
      const std::size_t n = counts_[static_cast<std::size_t>(k)];
      const std::string g = fmt::format("snapshots.h5:/frames/{:06d}", k);
      x.print("   <Grid Name=\"frame{0}\" GridType=\"Uniform\">\n    <Time Value=\"{1:.17g}\"/>\n"
              "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{2}\"/>\n"
              "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"{2} 3\" NumberType=\"Float\" "
              "Precision=\"8\" Format=\"HDF\">{3}/position</DataItem></Geometry>\n",
              k, times_[static_cast<std::size_t>(k)], n, g);
      for (const char* v : {"velocity", "omega"}) {
        x.print("    <Attribute Name=\"{0}\" AttributeType=\"Vector\" Center=\"Node\"><DataItem Dimensions=\"{1} 3\" "
                "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{2}/{0}</DataItem></Attribute>\n",
                v, n, g);
      }
      x.print("    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"{0}\" "
              "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{1}/radius</DataItem></Attribute>\n"
              "    <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"{0}\" "
              "NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">{1}/species</DataItem></Attribute>\n"
              "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"{0}\" "
              "NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{1}/id</DataItem></Attribute>\n   </Grid>\n",
              n, g);
    }
    x.print("  </Grid>\n </Domain>\n</Xdmf>\n");
  }
  fs::rename(tmp, fs::path(dir_) / "snapshots.xdmf");
}

}  // namespace demix
