// LAMMPS/LIGGGHTS text dumps and local contact dumps: parsing, and errors that name the file,
// the frame and the line (never a wrong answer).
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"

using namespace demix::analysis;
namespace fs = std::filesystem;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("demix_test_readers_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

const char* kTwoFrames =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 0.02\n-0.025 0.025\n0 0.03\n"
    "ITEM: ATOMS vx type x id radius y z vy vz\n"
    "0.5 2 0.001 11 0.0015 0.002 0.003 -0.1 0.2\n"
    "0.25 1 0.004 12 0.001 0.005 0.006 0.0 0.0\n"
    "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff pp\n0 0.02\n-0.025 0.025\n0 0.03\n"
    "ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz\n"
    "11 2 0.0015 0.001 0.002 0.003 0.5 -0.1 0.2 1 2 3\n";

void expect_error(const std::string& path, const std::vector<std::string>& parts) {
  try {
    read_lammps_dump(path, {});
    ADD_FAILURE() << "no error for " << path;
  } catch (const demix::InputError& e) {
    const std::string m = e.what();
    for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

}  // namespace

TEST(LammpsDump, ColumnsInAnyOrderSeveralFrames) {
  DumpOptions o;
  o.type_names = {{2, "large"}};
  o.dt = 1e-5;
  const Dataset d = read_lammps_dump(write_file("ok.dump", kTwoFrames), o);
  ASSERT_EQ(d.frames.size(), 2u);
  ASSERT_EQ(d.species_names.size(), 2u);
  EXPECT_EQ(d.species_names[0], "1");
  EXPECT_EQ(d.species_names[1], "large");
  const Frame& f = d.frames[0];
  EXPECT_EQ(f.step, 100);
  EXPECT_DOUBLE_EQ(f.time, 1e-3);
  EXPECT_EQ(f.id[0], 11);
  EXPECT_EQ(f.species[0], 1);
  EXPECT_EQ(f.species[1], 0);
  EXPECT_DOUBLE_EQ(f.radius[0], 0.0015);
  EXPECT_DOUBLE_EQ(f.pos[0].y, 0.002);
  EXPECT_DOUBLE_EQ(f.vel[0].x, 0.5);
  EXPECT_DOUBLE_EQ(f.vel[0].y, -0.1);
  EXPECT_DOUBLE_EQ(d.frames[1].omega[0].z, 3.0);
  EXPECT_TRUE(d.box.known);
  EXPECT_TRUE(d.box.periodic[0]);
  EXPECT_FALSE(d.box.periodic[1]);
  EXPECT_DOUBLE_EQ(d.box.lo.y, -0.025);
}

TEST(LammpsDump, DamagedAndTruncatedFilesNameFileFrameLine) {
  std::string text = kTwoFrames;
  // Truncated in the second frame's atoms (its header promises 1 atom, the file ends before).
  const std::string trunc = text.substr(0, text.rfind("11 2 0.0015"));
  expect_error(write_file("trunc.dump", trunc), {"trunc.dump", "frame 1", "timestep 200", "line 21", "truncated"});
  // A damaged number in frame 0, line 10.
  std::string bad = text;
  bad.replace(bad.find("0.25 1 0.004"), 4, "0.2x");
  expect_error(write_file("bad.dump", bad), {"bad.dump", "frame 0", "line 11", "'0.2x' is not a number"});
  // A short line.
  std::string shortline = text;
  shortline.replace(shortline.find(" 0.0 0.0\n"), 9, "\n");
  expect_error(write_file("short.dump", shortline), {"short.dump", "frame 0", "line 11", "7 values"});
  // Missing columns.
  std::string nocol = text;
  nocol.replace(nocol.find("vx type"), 7, "ix type");
  expect_error(write_file("nocol.dump", nocol), {"nocol.dump", "frame 0", "lack vx"});
  // Triclinic.
  std::string tri = text;
  tri.replace(tri.find("BOX BOUNDS pp ff pp"), 19, "BOX BOUNDS xy xz yz pp ff pp");
  expect_error(write_file("tri.dump", tri), {"tri.dump", "triclinic"});
  expect_error(write_file("empty.dump", ""), {"empty.dump", "no frames"});
  expect_error(write_file("garbage.dump", "hello\n"), {"garbage.dump", "line 1", "ITEM: TIMESTEP"});
}

TEST(LammpsContacts, DefaultLayoutAndStepMatching) {
  const std::string atoms = write_file(
      "c_atoms.dump",
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id type radius x y z vx vy vz\n1 1 0.001 0.5 0.5 0.5 0 0 0\n2 2 0.0015 0.5 0.50249 0.5 0 0 0\n");
  // id_i id_j fn(3) ft(3) dx = x_i − x_j (3); listed twice (newton off across a periodic face).
  const std::string body = "1 2 0 -2 0 0 0 0.5 0 -0.00249 0\n2 1 0 2 0 0 0 -0.5 0 0.00249 0\n";
  const std::string contacts = write_file(
      "c.dump",
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ENTRIES c_cid[1] c_cid[2] c_cf[1] c_cf[2] c_cf[3] c_cf[4] c_cf[5] c_cf[6] c_cf[7] c_cf[8] c_cf[9]\n" +
          body);
  Dataset d = read_lammps_dump(atoms, {});
  read_lammps_contacts(contacts, ContactColumns{}, d);
  ASSERT_EQ(d.frames[0].contacts.size(), 1u);
  const Contact& c = d.frames[0].contacts[0];
  EXPECT_DOUBLE_EQ(c.force.y, -2.0);
  EXPECT_DOUBLE_EQ(c.force.z, 0.5);
  EXPECT_DOUBLE_EQ(c.branch.y, 0.00249);
  // Contact point in the middle of the 10 µm overlap: 1 mm − 5 µm above i.
  EXPECT_NEAR(c.point.y, 0.5 + 0.001 - 5e-6, 1e-12);
  // A contact dump of another step is an error naming both files.
  const std::string other =
      write_file("c2.dump",
                 "ITEM: TIMESTEP\n6\nITEM: NUMBER OF ENTRIES\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                 "ITEM: ENTRIES a b c d e f g h i j k\n");
  Dataset e = read_lammps_dump(atoms, {});
  try {
    read_lammps_contacts(other, ContactColumns{}, e);
    ADD_FAILURE() << "no error";
  } catch (const demix::InputError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("c2.dump"), std::string::npos) << m;
    EXPECT_NE(m.find("timestep 6"), std::string::npos) << m;
    EXPECT_NE(m.find("c_atoms.dump"), std::string::npos) << m;
  }
  // A column map: force total at 3, branch x_j − x_i at 6.
  const ContactColumns map = parse_contact_columns("id_i=1,id_j=2,force=3,branch=6");
  EXPECT_EQ(map.force, 3);
  EXPECT_EQ(map.branch, 6);
  EXPECT_EQ(map.fn, 0);
  EXPECT_THROW(parse_contact_columns("id_i=1,id_j=2,force=3"), demix::InputError);
  EXPECT_THROW(parse_contact_columns("id_i=1,id_j=2,force=x,dx=4"), demix::InputError);
}

TEST(Snapshots, NotAnHdf5FileIsAnInputError) {
  const std::string p = write_file("not.h5", "plain text");
  EXPECT_THROW(read_snapshots(p), demix::InputError);
  EXPECT_THROW(read_snapshots(p + ".missing"), demix::InputError);
}
