#include "demix/io/snapshot_writer.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <string_view>

#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"
#include "demix/hdf5/hdf5_util.hpp"

namespace demix {

namespace fs = std::filesystem;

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

/// The file attributes and /species_names shared by the index and the segments.
void write_header(hid_t f, const char* format, const std::vector<std::string>& species_names) {
  write_string_attribute(f, "format", format);
  const int version = 1;
  write_attribute(f, "version", H5T_NATIVE_INT, &version);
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

std::string frame_name(std::size_t k) { return fmt::format("{:06d}", k); }

}  // namespace

SnapshotWriter::SnapshotWriter(const std::string& dir, const std::vector<std::string>& species_names)
    : dir_(dir), species_(species_names) {
  fs::create_directories(fs::path(dir_) / "snapshots");
}

SnapshotWriter::SnapshotWriter(SnapshotWriter&& o) noexcept
    : dir_(std::move(o.dir_)),
      species_(std::move(o.species_)),
      file_(o.file_),
      segment_tmp_(std::move(o.segment_tmp_)),
      segments_(o.segments_),
      frames_(std::move(o.frames_)) {
  o.file_ = -1;
}

SnapshotWriter SnapshotWriter::resume(const std::string& dir, const std::vector<std::string>& species_names,
                                      int segments, int frames) {
  SnapshotWriter w(dir, species_names);
  // Later segments and temporary files hold frames after the checkpoint: they are written again.
  // The later segments go only once the new index is published: until then the old index links
  // into them, and a run killed in between must leave a readable snapshots.h5.
  std::vector<fs::path> later;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "snapshots")) {
    const std::string name = e.path().filename().string();
    int k = -1;
    if (name.ends_with(".tmp")) {
      fs::remove(e.path());
    } else if (std::sscanf(name.c_str(), "part-%d.h5", &k) != 1 || k >= segments) {
      later.push_back(e.path());
    }
  }
  const hdf5::QuietErrors quiet;
  for (int k = 0; k < segments; ++k) {
    const std::string path = (fs::path(dir) / w.segment_name(k)).string();
    const hdf5::Handle f(fs::exists(path) ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT) : -1, H5Fclose);
    if (!f.valid()) throw InputError(fmt::format("{}: snapshot segment missing or unreadable; cannot resume", path));
    const hdf5::Handle g(H5Gopen2(f.id(), "frames", H5P_DEFAULT), H5Gclose);
    const std::vector<std::string> names = g.valid() ? hdf5::link_names(g.id()) : std::vector<std::string>{};
    for (const std::string& n : names) {
      const hdf5::Handle fg(H5Gopen2(g.id(), n.c_str(), H5P_DEFAULT), H5Gclose);
      double time = 0.0;
      const hdf5::Handle a(fg.valid() ? H5Aopen(fg.id(), "time", H5P_DEFAULT) : -1, H5Aclose);
      const bool ok_time = a.valid() && H5Aread(a.id(), H5T_NATIVE_DOUBLE, &time) >= 0;
      const hdf5::Handle ds(fg.valid() ? H5Dopen2(fg.id(), "id", H5P_DEFAULT) : -1, H5Dclose);
      const hdf5::Handle space(ds.valid() ? H5Dget_space(ds.id()) : -1, H5Sclose);
      const hssize_t count = space.valid() ? H5Sget_simple_extent_npoints(space.id()) : -1;
      if (!ok_time || count < 0 || n != frame_name(w.frames_.size())) {
        throw InputError(fmt::format("{}: frame '{}' is damaged or out of order; cannot resume", path, n));
      }
      w.frames_.push_back({k, time, static_cast<std::size_t>(count)});
    }
  }
  if (w.frames() != frames) {
    throw InputError(fmt::format("{}: the snapshot segments hold {} frames, the checkpoint expects {}; cannot resume",
                                 dir, w.frames(), frames));
  }
  w.segments_ = segments;
  w.publish();
  for (const fs::path& p : later) fs::remove(p);
  return w;
}

SnapshotWriter::~SnapshotWriter() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));  // abandoned: leaves the .tmp segment
}

std::string SnapshotWriter::segment_name(int k) const { return fmt::format("snapshots/part-{:05d}.h5", k); }

void SnapshotWriter::open_segment() {
  segment_tmp_ = temp_path_for(fs::path(dir_) / segment_name(segments_)).string();
  const hid_t f = H5Fcreate(segment_tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw FileError(fmt::format("cannot create '{}'", segment_tmp_));
  file_ = f;
  write_header(f, "demix-snapshots-segment", species_);
}

void SnapshotWriter::write(const Particles& p, double time, long long step) {
  if (file_ < 0) open_segment();
  const hid_t f = static_cast<hid_t>(file_);
  const std::string name = "frames/" + frame_name(frames_.size());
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
  frames_.push_back({segments_, time, p.n_owned});
}

void SnapshotWriter::write(const Simulation& sim, bool with_contacts) {
  write(sim.particles(), sim.time(), sim.step_count());
  if (!with_contacts) return;
  // A pair through a periodic image is listed by both owners: keep the record with id_i < id_j.
  std::vector<std::int64_t> id_i, id_j;
  std::vector<Vec3> force, branch, point;
  for (const ContactRecord& c : sim.contacts()) {
    if (c.id_j >= 0 && c.j >= sim.particles().n_owned && c.id_i > c.id_j) continue;
    id_i.push_back(c.id_i);
    id_j.push_back(c.id_j);
    force.push_back(c.force);
    branch.push_back(c.branch);
    point.push_back(c.point);
  }
  const hid_t f = static_cast<hid_t>(file_);
  const std::string name = "frames/" + frame_name(frames_.size() - 1) + "/contacts";
  const hid_t g = H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = id_i.size();
  write_dataset(g, "id_i", H5T_NATIVE_INT64, id_i.data(), n, 1);
  write_dataset(g, "id_j", H5T_NATIVE_INT64, id_j.data(), n, 1);
  write_dataset(g, "force", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(force.data()), n, 3);
  write_dataset(g, "branch", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(branch.data()), n, 3);
  write_dataset(g, "point", H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(point.data()), n, 3);
  H5Gclose(g);
}

void SnapshotWriter::publish() {
  const fs::path dir(dir_);
  if (file_ >= 0) {
    check(H5Fclose(static_cast<hid_t>(file_)), "closing a snapshot segment");
    file_ = -1;
    demix::publish(segment_tmp_, dir / segment_name(segments_));
    ++segments_;
  }
  // The index: external links into the published segments, in frame order.
  const std::string tmp = temp_path_for(dir / "snapshots.h5").string();
  const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw FileError(fmt::format("cannot create '{}'", tmp));
  write_header(f, "demix-snapshots", species_);
  const hid_t g = H5Gopen2(f, "frames", H5P_DEFAULT);
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const std::string target = "/frames/" + frame_name(k);
    check(H5Lcreate_external(segment_name(frames_[k].segment).c_str(), target.c_str(), g, frame_name(k).c_str(),
                             H5P_DEFAULT, H5P_DEFAULT),
          "linking a frame");
  }
  H5Gclose(g);
  check(H5Fclose(f), "closing snapshots.h5");
  demix::publish(tmp, dir / "snapshots.h5");
  // XDMF: a temporal collection of polyvertex grids pointing into the segment files.
  fmt::memory_buffer xdmf;
  {
    auto x = std::back_inserter(xdmf);
    fmt::format_to(x,
                   "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                   "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      const std::size_t n = frames_[k].particles;
      const std::string path = fmt::format("{}:/frames/{}", segment_name(frames_[k].segment), frame_name(k));
      fmt::format_to(x,
                     "   <Grid Name=\"frame{0}\" GridType=\"Uniform\">\n    <Time Value=\"{1:.17g}\"/>\n"
                     "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{2}\"/>\n"
                     "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"{2} 3\" NumberType=\"Float\" "
                     "Precision=\"8\" Format=\"HDF\">{3}/position</DataItem></Geometry>\n",
                     k, frames_[k].time, n, path);
      for (const char* v : {"velocity", "omega"}) {
        fmt::format_to(
            x,
            "    <Attribute Name=\"{0}\" AttributeType=\"Vector\" Center=\"Node\"><DataItem Dimensions=\"{1} 3\" "
            "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{2}/{0}</DataItem></Attribute>\n",
            v, n, path);
      }
      fmt::format_to(
          x,
          "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"{0}\" "
          "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{1}/radius</DataItem></Attribute>\n"
          "    <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"{0}\" "
          "NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">{1}/species</DataItem></Attribute>\n"
          "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\"><DataItem Dimensions=\"{0}\" "
          "NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{1}/id</DataItem></Attribute>\n   </Grid>\n",
          n, path);
    }
    fmt::format_to(x, "  </Grid>\n </Domain>\n</Xdmf>\n");
  }
  write_file_atomically(dir / "snapshots.xdmf", std::string_view(xdmf.data(), xdmf.size()));
}

}  // namespace demix
