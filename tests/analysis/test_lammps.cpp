// A small granular column settled by LAMMPS (Debian's `lmp`, pair_style granular, the SPEC §3.2a
// contact dump): the contact stress σ_zz(z) equals the weight above [6.23], branch-vector and
// contact-point stresses agree in the bulk, and the same state written in our snapshots.h5 gives
// the same profiles CSV from `demix analyze` as the LAMMPS dump.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "demix/analysis/profiles.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/io/snapshot_writer.hpp"

using namespace demix::analysis;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;
// One directory per process: ctest runs the tests of this file in parallel processes.
const fs::path kDir = fs::temp_directory_path() / ("demix_test_lammps_" + std::to_string(getpid()));

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs LAMMPS once for all tests of this file.
class LammpsColumn : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
    fs::copy_file(DEMIX_LAMMPS_INPUT, kDir / "in.column");
    const std::string cmd = "cd '" + kDir.string() + "' && '" DEMIX_LMP "' -in in.column -log none -screen none";
    ASSERT_EQ(shell(cmd), 0) << cmd;
  }
  static Dataset load() {
    Dataset d = read_lammps_dump((kDir / "atoms.dump").string(), {});
    read_lammps_contacts((kDir / "contacts.dump").string(), ContactColumns{}, d);
    return d;
  }
  static ProfileOptions zbins(int n, double lo, double hi, StressMethod m) {
    ProfileOptions o;
    o.bins.axis = Axis::z;
    o.bins.n = n;
    o.bins.lo = lo;
    o.bins.hi = hi;
    o.bins.extent = 0.0224 * 0.0224;
    o.method = m;
    return o;
  }
};

}  // namespace

TEST_F(LammpsColumn, ContactStressIsTheWeightAbove) {
  const Dataset d = load();
  ASSERT_EQ(d.frames.size(), 1u);
  const Frame& f = d.frames[0];
  EXPECT_GT(f.contacts.size(), 300u);
  const ProfileOptions o = zbins(8, 0.0, 0.024, StressMethod::branch);
  const Profiles p = compute_profiles(d, o);
  // Weight of the particles whose centres lie above z, per area, averaged over each bin.
  const double area = 0.0224 * 0.0224, g = 9.81;
  double bottom = 0.0;
  int checked = 0;
  for (int k = 0; k < o.bins.n; ++k) {
    const double z1 = o.bins.edge(k), z2 = o.bins.edge(k + 1);
    double w = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double m = 2520.0 * 4.0 / 3.0 * kPi * std::pow(f.radius[i], 3);
      w += m * g * std::clamp(f.pos[i].z - z1, 0.0, z2 - z1) / (z2 - z1) / area;
    }
    if (k == 0) bottom = w;
    const double s = p.mix.sigma_c[static_cast<std::size_t>(k)][2];
    // Away from the floor (its wall contacts are not in pair/local) and the free surface.
    if (z1 >= 0.003 && w > 0.1 * bottom) {
      EXPECT_NEAR(s / w, 1.0, 0.01) << "bin " << k << " sigma_zz " << s << " weight above " << w;
      ++checked;
    }
    std::cout << "z " << o.bins.center(k) << "  sigma_c_zz " << s << "  weight above " << w << "  sigma_k_zz "
              << p.mix.sigma_k[static_cast<std::size_t>(k)][2] << "\n";
  }
  EXPECT_GE(checked, 3);
}

TEST_F(LammpsColumn, BranchAndPointAgreeInTheBulk) {
  // One bin holding the whole column: both methods give the same total, exactly. One bin over the
  // bulk (3–12 mm): they agree within the layering of this small lattice-born packing, about 10 %
  // (the contact-point method puts whole contacts on the layers of contact points, SPEC §3.2 note).
  const Dataset d = load();
  const Profiles b = compute_profiles(d, zbins(1, 0.0, 0.05, StressMethod::branch));
  const Profiles q = compute_profiles(d, zbins(1, 0.0, 0.05, StressMethod::point));
  for (std::size_t c = 0; c < 6; ++c)
    EXPECT_NEAR(q.mix.sigma_c[0][c], b.mix.sigma_c[0][c], 1e-12 * std::fabs(b.mix.sigma_c[0][2]));
  const Profiles bb = compute_profiles(d, zbins(1, 0.003, 0.012, StressMethod::branch));
  const Profiles qb = compute_profiles(d, zbins(1, 0.003, 0.012, StressMethod::point));
  std::cout << "bulk sigma_c_zz: branch " << bb.mix.sigma_c[0][2] << ", point " << qb.mix.sigma_c[0][2] << "\n";
  EXPECT_NEAR(qb.mix.sigma_c[0][2] / bb.mix.sigma_c[0][2], 1.0, 0.12);
  // The species parts add up to the total (no prescribed particles here).
  EXPECT_NEAR(bb.species[0].sigma_c[0][2] + bb.species[1].sigma_c[0][2], bb.mix.sigma_c[0][2],
              1e-12 * bb.mix.sigma_c[0][2]);
}

TEST_F(LammpsColumn, SameProfilesFromOurSnapshotFile) {
  const Dataset d = load();
  const Frame& f = d.frames[0];
  // The same state through demix's own writer, species "1" and "2" as LAMMPS's types.
  demix::Particles p;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double m = 2520.0 * 4.0 / 3.0 * kPi * std::pow(f.radius[i], 3);
    p.add(f.id[i], f.species[i], f.radius[i], m, f.pos[i], f.vel[i], f.omega[i]);
  }
  p.n_owned = p.size();
  const fs::path ours = kDir / "ours";
  fs::create_directories(ours);
  {
    demix::SnapshotWriter w(ours.string(), d.species_names);
    w.write(p, f.time, f.step);
    w.close();
  }
  // The contacts group, as a run with [output] contacts = true writes it.
  {
    const hid_t file = H5Fopen((ours / "snapshots.h5").string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t g = H5Gcreate2(file, "frames/000000/contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t n = f.contacts.size();
    std::vector<long long> ii, jj;
    std::vector<double> force, branch, point;
    for (const Contact& c : f.contacts) {
      ii.push_back(c.id_i);
      jj.push_back(c.id_j);
      for (int k = 0; k < 3; ++k) {
        force.push_back(c.force[k]);
        branch.push_back(c.branch[k]);
        point.push_back(c.point[k]);
      }
    }
    auto put = [&](const char* name, hid_t type, const void* data, hsize_t cols) {
      const hsize_t dims[2] = {n, cols};
      const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
      const hid_t ds = H5Dcreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      EXPECT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
      H5Dclose(ds);
      H5Sclose(space);
    };
    put("id_i", H5T_NATIVE_LLONG, ii.data(), 1);
    put("id_j", H5T_NATIVE_LLONG, jj.data(), 1);
    put("force", H5T_NATIVE_DOUBLE, force.data(), 3);
    put("branch", H5T_NATIVE_DOUBLE, branch.data(), 3);
    put("point", H5T_NATIVE_DOUBLE, point.data(), 3);
    H5Gclose(g);
    H5Fclose(file);
  }
  for (const std::string axis : {"z", "x", "r"}) {
    const std::string range = axis == "z" ? "0 0.024" : axis == "x" ? "0 0.0224" : "0 0.011";
    const std::string common = " --axis " + axis + " --bins 6 --range " + range + " --quiet";
    const std::string a = (kDir / ("lammps_" + axis + ".csv")).string(),
                      b = (kDir / ("ours_" + axis + ".csv")).string();
    ASSERT_EQ(shell("'" DEMIX_BIN "' analyze '" + (kDir / "atoms.dump").string() + "' --format lammps --contacts '" +
                    (kDir / "contacts.dump").string() + "'" + common + (axis == "r" ? " --center 0.0112 0.0112" : "") +
                    " --out '" + a + "'"),
              0);
    ASSERT_EQ(shell("'" DEMIX_BIN "' analyze '" + (ours / "snapshots.h5").string() +
                    "' --box 0 0.0224 0 0.0224 0 0.05 --periodic x,y" + common +
                    (axis == "r" ? " --center 0.0112 0.0112" : "") + " --out '" + b + "'"),
              0);
    const std::string ta = slurp(a), tb = slurp(b);
    EXPECT_GT(ta.size(), 500u);
    EXPECT_NE(ta.find("sigma_c_yy_2"), std::string::npos);
    EXPECT_EQ(ta, tb) << axis;
  }
  // Periodic x slabs: the solids fraction over the whole period is the total particle volume over V.
  double vol = 0;
  for (double r : f.radius) vol += 4.0 / 3.0 * kPi * r * r * r;
  Dataset dd = d;
  ProfileOptions o;
  o.bins.axis = Axis::x;
  o.bins.n = 5;
  o.bins.lo = 0;
  o.bins.hi = 0.0224;
  o.bins.periodic = true;
  o.bins.period = 0.0224;
  o.bins.extent = 0.0224 * 0.05;
  const Profiles px = compute_profiles(dd, o);
  double fsum = 0;
  for (double v : px.mix.f) fsum += v / 5;
  EXPECT_NEAR(fsum, vol / (0.0224 * 0.0224 * 0.05), 1e-12);
}
