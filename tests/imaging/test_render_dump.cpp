// `image render` of a LAMMPS/LIGGGHTS `dump custom` file: the same particles written as our
// snapshots.h5 and as a dump (only the columns id type x y z radius, plus one the renderer does not
// use) give the same PNG files, byte for byte, for the top view and the sections x, y, θ (cut and
// slab), through the library (render_run / render_dataset) and through the command; bad input
// names the file.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "../support/cli.hpp"
#include "../support/input_error.hpp"
#include "demix/analysis/readers.hpp"
#include "demix/core/error.hpp"
#include "demix/imaging/render.hpp"
#include "support.hpp"

using namespace demix::imaging;
using demix::imaging::imgtest::SnapFrame;
using demix::imaging::imgtest::TempDir;
namespace fs = std::filesystem;

namespace {

/// 50 small (species 0, R = 1 mm) and 50 large (1, R = 1.5 mm) spheres at random in
/// 20 × 20 × 10 mm (overlaps do not matter to the renderer), over a floor of prescribed wall beads (2, R = 0.5 mm,
/// motion 0).
SnapFrame random_pile(unsigned seed, double time) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10e-3, 10e-3), uz(0.0, 10e-3);
  SnapFrame f;
  f.time = time;
  for (int k = 0; k < 100; ++k) {
    const int sp = k % 2;
    f.species.push_back(sp);
    f.radius.push_back(sp == 0 ? 1.0e-3 : 1.5e-3);
    f.position.push_back({u(rng), u(rng), uz(rng)});
    f.motion.push_back(-1);
  }
  for (int k = 0; k < 30; ++k) {
    f.species.push_back(2);
    f.radius.push_back(0.5e-3);
    f.position.push_back({u(rng), u(rng), -0.5e-3});
    f.motion.push_back(0);
  }
  return f;
}

/// The frames as a LAMMPS `dump custom` text file: atom types 1, 2 and 5 for species 0, 1, 2
/// (types need not be consecutive), coordinates to 17 digits, columns id type x y z radius and
/// an unused `mass`; timestep = time / 1e-5 s.
void write_dump(const fs::path& p, const std::vector<SnapFrame>& frames) {
  std::ofstream o(p);
  const int type_of[3] = {1, 2, 5};
  for (const SnapFrame& f : frames) {
    o << "ITEM: TIMESTEP\n" << std::llround(f.time / 1e-5) << "\nITEM: NUMBER OF ATOMS\n" << f.species.size() << '\n';
    o << "ITEM: BOX BOUNDS ff ff ff\n-0.012 0.012\n-0.012 0.012\n-0.002 0.012\n";
    o << "ITEM: ATOMS id type x y z radius mass\n";
    for (std::size_t k = 0; k < f.species.size(); ++k) {
      o << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} 1e-5\n", k + 1,
                       type_of[static_cast<std::size_t>(f.species[k])], f.position[k][0], f.position[k][1],
                       f.position[k][2], f.radius[k]);
    }
  }
}

std::string bytes(const fs::path& p) { return demix::test_support::slurp(p); }

/// Every file of a render (frames, camera.json) but frames.txt: the same bytes in both folders.
/// Returns how many frames were compared.
int expect_same_frames(const fs::path& a, const fs::path& b) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    const std::string name = e.path().filename().string();
    if (name == "frames.txt") continue;
    EXPECT_TRUE(fs::exists(b / name)) << name;
    EXPECT_TRUE(bytes(e.path()) == bytes(b / name)) << a / name << " differs from " << b / name;
    n += name.ends_with(".png") ? 1 : 0;
  }
  return n;
}

/// The views compared: top (colour, shaded, wall hidden), the cut x = 2 mm, the slab y = −1 mm
/// 4 mm thick (shaded), the cut θ = 30°.
std::vector<RenderOptions> views() {
  RenderOptions top;
  top.camera = Camera{60.0, 60.0, 5.0, 120, 120};
  top.colours = {{0, 0, 255}, {255, 128, 0}, {90, 90, 90}};
  top.shading = true;
  top.hide_prescribed = true;
  RenderOptions x;
  x.view = View::section_x;
  x.section_at = 2.0;
  x.camera = Camera{60.0, 70.0, 5.0, 120, 80};
  x.colours = top.colours;
  RenderOptions y = x;
  y.view = View::section_y;
  y.section_at = -1.0;
  y.thickness_mm = 4.0;
  y.shading = true;
  y.colours.clear();
  RenderOptions t = x;
  t.view = View::section_theta;
  t.section_at = 30.0;
  t.camera = Camera{5.0, 70.0, 5.0, 70, 80};
  return {top, x, y, t};
}

/// How many pixels of an image differ from the background (black).
int painted(const fs::path& png) {
  const cv::Mat m = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
  return cv::countNonZero(m);
}

struct CommandRun {
  int code = -1;
  std::string err;
};

/// The binary with `args` (tests/support/cli.hpp), its exit code and standard error.
CommandRun run_demix(const std::string& args, const fs::path& scratch) {
  CommandRun r;
  r.code = demix::test_support::run_demix(DEMIX_BINARY, args, scratch, r.err);
  return r;
}

using demix::test_support::input_error_message;

}  // namespace

TEST(RenderDump, TheDumpOfTheSameParticlesRendersLikeTheSnapshots) {
  TempDir dir("render-dump");
  const std::vector<SnapFrame> frames = {random_pile(1, 0.0), random_pile(2, 0.01), random_pile(3, 0.02)};
  fs::create_directories(dir / "run");
  imgtest::write_snapshots(dir / "run" / "snapshots.h5", {"small", "large", "wall"}, frames);
  write_dump(dir / "pile.dump", frames);
  demix::analysis::DumpOptions dopt;
  dopt.require_velocity = false;  // the dump has positions only
  dopt.fixed_types = {5};
  dopt.dt = 1e-5;
  const demix::analysis::Dataset d = demix::analysis::read_lammps_dump((dir / "pile.dump").string(), dopt);
  ASSERT_EQ(d.species_names.size(), 3u);
  int k = 0;
  for (const RenderOptions& o : views()) {
    const fs::path ours = dir / fmt::format("ours{}", k), dump = dir / fmt::format("dump{}", k);
    ++k;
    ASSERT_EQ(render_run(dir / "run", ours, o, 1), 3);
    ASSERT_EQ(render_dataset(d, dump, o, 1), 3);
    EXPECT_EQ(expect_same_frames(ours, dump), 3);
    // Not a comparison of empty images: each view shows particles.
    EXPECT_GT(painted(ours / "frame_000002.png"), 200) << ours;
  }
  // Without --fixed-types the wall beads are free and the top view shows them.
  dopt.fixed_types.clear();
  ASSERT_EQ(render_dataset(demix::analysis::read_lammps_dump((dir / "pile.dump").string(), dopt), dir / "walls",
                           views()[0], 1),
            3);
  EXPECT_GT(painted(dir / "walls" / "frame_000000.png"), painted(dir / "ours0" / "frame_000000.png"));
  // The times: step × dt.
  std::ifstream list(dir / "dump0" / "frames.txt");
  std::string header, name;
  double t = -1;
  std::getline(list, header);
  for (const SnapFrame& f : frames) {
    list >> name >> t;
    EXPECT_NEAR(t, f.time, 1e-12);
  }
}

TEST(RenderDump, TheCommandRendersADumpLikeOurRun) {
  TempDir dir("render-dump-cli");
  const std::vector<SnapFrame> frames = {random_pile(4, 0.0), random_pile(5, 0.01)};
  fs::create_directories(dir / "run");
  imgtest::write_snapshots(dir / "run" / "snapshots.h5", {"small", "large", "wall"}, frames);
  write_dump(dir / "pile.lammpstrj", frames);
  const std::string cam = " --center 60 70 --px-per-mm 5 --size 120 80";
  const std::vector<std::string> views = {
      " --center 60 60 --px-per-mm 5 --size 120 120 --colours 0000ff,ff8000,5a5a5a --shading --hide-prescribed",
      " --view x --at 2" + cam + " --colours 0000ff,ff8000,5a5a5a",
      " --view y --at -1 --thickness 4 --shading" + cam,
      " --view theta --at 30 --center 5 70 --px-per-mm 5 --size 70 80 --grey 0.3,0.6,0.9",
  };
  int k = 0;
  for (const std::string& v : views) {
    const fs::path ours = dir / fmt::format("ours{}", k), dump = dir / fmt::format("dump{}", k);
    ++k;
    CommandRun r =
        run_demix("image render '" + (dir / "run").string() + "' --out '" + ours.string() + "'" + v, dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    r = run_demix("image render '" + (dir / "pile.lammpstrj").string() +
                      "' --format lammps --species 1=small,2=large " + "--fixed-types 5 --dt 1e-5 --out '" +
                      dump.string() + "'" + v,
                  dir.path());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(expect_same_frames(ours, dump), 2) << v;
    EXPECT_GT(painted(ours / "frame_000001.png"), 200) << v;
  }
  // A snapshots.h5 given by its path is the run.
  ASSERT_EQ(run_demix("image render '" + (dir / "run" / "snapshots.h5").string() + "' --out '" + (dir / "h5").string() +
                          "'" + views[0],
                      dir.path())
                .code,
            0);
  EXPECT_EQ(expect_same_frames(dir / "ours0", dir / "h5"), 2);
}

TEST(RenderDump, BadInputNamesTheFile) {
  TempDir dir("render-dump-bad");
  const std::vector<SnapFrame> frames = {random_pile(6, 0.0)};
  fs::create_directories(dir / "run");
  imgtest::write_snapshots(dir / "run" / "snapshots.h5", {"small", "large", "wall"}, frames);
  write_dump(dir / "pile.dump", frames);
  {
    std::ofstream o(dir / "noradius.dump");
    o << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
         "ITEM: ATOMS id type x y z\n1 1 0.5 0.5 0.5\n";
  }
  demix::analysis::DumpOptions dopt;
  dopt.require_velocity = false;
  const fs::path noradius = dir / "noradius.dump";
  std::string m = input_error_message([&] { demix::analysis::read_lammps_dump(noradius.string(), dopt); });
  EXPECT_NE(m.find(noradius.string()), std::string::npos) << m;
  EXPECT_NE(m.find("lack radius (need id type radius x y z)"), std::string::npos) << m;
  // The analyses still need the velocities.
  m = input_error_message([&] { demix::analysis::read_lammps_dump((dir / "pile.dump").string(), {}); });
  EXPECT_NE(m.find("lack vx vy vz"), std::string::npos) << m;

  const std::string cam = " --center 60 60 --px-per-mm 5 --size 120 120 --out '" + (dir / "out").string() + "'";
  struct Case {
    std::string args;
    std::vector<std::string> expect;
  };
  const std::string dump = (dir / "pile.dump").string(), run = (dir / "run").string(),
                    absent = (dir / "absent.dump").string();
  auto q = [&](const std::string& path, const std::string& rest) { return fmt::format("'{}' {}{}", path, rest, cam); };
  const std::vector<Case> cases = {
      {q(dump, "--format xyz"), {dump, "--format 'xyz'", "allowed: ours, lammps, liggghts"}},
      {q(noradius.string(), ""), {noradius.string(), "radius"}},
      {q(run, "--species 1=small"), {run, "--species and --fixed-types are for LAMMPS"}},
      {q(dump, "--fixed-types wall"), {"--fixed-types 'wall': not an integer"}},
      {q(dump, "--species 1"), {"--species '1': expected TYPE=NAME"}},
      {q(dump, "--dt -1"), {"--dt -1: must be >= 0"}},
      {q(dump, "--every 0"), {"--every must be >= 1"}},
      {q(absent, ""), {absent, "cannot open"}},
  };
  for (const Case& c : cases) {
    const CommandRun r = run_demix("image render " + c.args, dir.path());
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    for (const std::string& e : c.expect) EXPECT_NE(r.err.find(e), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "frame_000000.png"));
}
