// The configurations of `demix continuum` through the library (option_file.hpp, config_2d.hpp):
// a --config file of options (strict keys; a value from the file that is wrong is named with its
// file, line and key; the command line wins), and the TOML schema of solve2d table by table (every
// bad input names the file, line, key, value and what is allowed).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cli_cases.hpp"
#include "demix/continuum/config_2d.hpp"
#include "demix/continuum/option_file.hpp"

using namespace continuum_cases;

namespace {

class ContinuumConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(test_dir());
    fs::current_path(test_dir());
  }
};

/// The message of the InputError that `f` throws ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const demix::InputError& e) {
    return e.what();
  }
  return "";
}

/// Three options bound as a command binds them; `cli_width`: --width given on the command line.
struct Options {
  double width = 0.0;
  int cells = 0;
  std::string scheme = "bdf2";
  bool cli_width = false;
  dc::OptionFile keys;
  Options() {
    keys.bind(
        "--width", width, [this] { return cli_width; }, "m");
    keys.bind("--cells", cells, [] { return false; });
    keys.bind("--scheme", scheme, [] { return false; }, "", {"bdf2", "euler"});
  }
};

const std::string kGrid = "[grid]\nx = [-0.03, 0.03]\nnx = 8\nz = [0.0, 0.04]\nnz = 4\n";
const std::string kRest =
    "[model]\nD = 1e-5\n[fields]\nsigma_k_exp = [5.0, 60.0]\nrho = 1500.0\n[time]\nt_end = 1.0\n"
    "[output]\nfile = \"o.csv\"\n";

/// The error of loading the solve2d configuration `text` (written as NAME).
std::string solve2d_error(const std::string& name, const std::string& text, const dc::Solve2dOverrides& o = {}) {
  write(name, text);
  return error_of([&] { dc::load_solve2d_config(name, o); });
}

}  // namespace

TEST_F(ContinuumConfig, OptionFileTakesItsKeysStrictlyAndTheCommandLineWins) {
  Options o;
  write("ok.toml", "width = 0.05\ncells = 20\nscheme = \"euler\"\n");
  o.keys.apply("ok.toml");
  EXPECT_EQ(o.width, 0.05);
  EXPECT_EQ(o.cells, 20);
  EXPECT_EQ(o.scheme, "euler");
  EXPECT_TRUE(o.keys.given("--width"));
  // Given on the command line: the file's value is checked but not taken.
  Options c;
  c.cli_width = true;
  c.width = 0.07;
  c.keys.apply("ok.toml");
  EXPECT_EQ(c.width, 0.07);
  EXPECT_EQ(c.cells, 20);
  // Unknown keys, in the order of the bindings; types; allowed strings; a missing file.
  write("bad_key.toml", "width = 0.06\ncells = 20\nwidht = 0.05\n");
  EXPECT_EQ(error_of([] { Options().keys.apply("bad_key.toml"); }),
            "bad_key.toml:3: unknown key 'widht'; allowed: width, cells, scheme");
  write("bad_type.toml", "width = 0.06\ncells = \"twenty\"\n");
  EXPECT_EQ(error_of([] { Options().keys.apply("bad_type.toml"); }), "bad_type.toml:2: cells: expected an integer");
  write("bad_scheme.toml", "scheme = \"rk4\"\n");
  EXPECT_EQ(error_of([] { Options().keys.apply("bad_scheme.toml"); }),
            "bad_scheme.toml:1: scheme: 'rk4' is not known; allowed: bdf2, euler");
  EXPECT_EQ(error_of([] { Options().keys.apply("none.toml"); }), "--config 'none.toml': no such file");
}

TEST_F(ContinuumConfig, OptionFileNamesTheLineOfAValueTakenFromIt) {
  // A check of the command ("--width -0.06: …") on a value from the file gets its file, line, key.
  write("v.toml", "cells = 3\nwidth = -0.06\n");
  Options o;
  o.keys.apply("v.toml");
  auto check = [&] {
    if (!(o.width > 0)) throw demix::InputError("--width -0.06: must be > 0 (m)");
    return 0;
  };
  EXPECT_EQ(error_of([&] { o.keys.run(check); }), "v.toml:2: --width -0.06: must be > 0 (m) (key 'width')");
  // From the command line: the message stays as it is.
  Options c;
  c.cli_width = true;
  c.width = -0.06;
  c.keys.apply("v.toml");
  EXPECT_EQ(error_of([&] { c.keys.run(check); }), "--width -0.06: must be > 0 (m)");
  // A required option given nowhere says both ways to give it.
  Options n;
  EXPECT_EQ(error_of([&] { n.keys.require("--width", "the cell width W, m"); }),
            "--width is required (the cell width W, m); or give the key 'width' in the --config file");
  EXPECT_EQ(dc::OptionFile::key_of("--t-end"), "t_end");
}

TEST_F(ContinuumConfig, Solve2dReadsEveryTable) {
  write("all.toml",
        "[grid]\ngeometry = \"axisymmetric\"\nx = [0.095, 0.145]\nnx = 10\nz = [0.002, 0.014]\nnz = 4\n"
        "[model]\nq = 0.002\nD = 1e-6\nphi0 = 0.4\n[gravity]\nincline_deg = 30.0\nc_D = 200.0\n"
        "[fields]\ngrid = \"rz.csv\"\nsigma = \"sigma_k_zz\"\nflow = false\nrho_material = 2500.0\n"
        "[time]\nt_end = 5.0\nt_first = 0.5\nscheme = \"euler\"\n[output]\nfile = \"a.csv\"\nreport = \"a.json\"\n");
  const dc::Solve2dConfig c = dc::load_solve2d_config("all.toml");
  EXPECT_EQ(c.grid.geometry, dc::Geometry::axisymmetric);
  EXPECT_EQ(c.grid.x_min, 0.095);
  EXPECT_EQ(c.grid.x_max, 0.145);
  EXPECT_EQ(c.grid.nx, 10);
  EXPECT_EQ(c.grid.nz, 4);
  EXPECT_EQ(c.model.q, 0.002);
  EXPECT_EQ(c.model.diffusivity, 1e-6);
  EXPECT_EQ(c.phi0, 0.4);
  // s_g = g cos(zeta) / c_D [6.22] with the default g = 9.81 m/s^2.
  EXPECT_NEAR(c.model.gravity_speed, 9.81 * std::cos(std::numbers::pi / 6.0) / 200.0, 1e-15);
  EXPECT_EQ(c.fields.kind, dc::Fields2DSource::Kind::grid);
  EXPECT_EQ(c.fields.path, "rz.csv");
  EXPECT_EQ(c.fields.sigma, "sigma_k_zz");
  EXPECT_FALSE(c.fields.flow);
  EXPECT_TRUE(c.fields.project_flow);  // the default for a grid
  EXPECT_EQ(c.fields.rho_material, 2500.0);
  EXPECT_EQ(c.fields.mobility, "none");
  EXPECT_EQ(c.fields.grid_where, "all.toml:15");
  // t_out = t_end / 100, dt = t_out / 10 by default.
  EXPECT_EQ(c.time.t_end, 5.0);
  EXPECT_EQ(c.time.t_out, 0.05);
  EXPECT_TRUE(c.time.has_first);
  EXPECT_EQ(c.time.t_first, 0.5);
  EXPECT_DOUBLE_EQ(c.time.integrator.dt_max, 0.005);
  EXPECT_EQ(c.time.integrator.scheme, dc::TimeScheme::backward_euler);
  EXPECT_EQ(c.out, "a.csv");
  EXPECT_EQ(c.report, "a.json");
  // The command line's --out and --mobility override the file's.
  const dc::Solve2dConfig o = dc::load_solve2d_config("all.toml", {"b.csv", "shear"});
  EXPECT_EQ(o.out, "b.csv");
  EXPECT_EQ(o.fields.mobility, "shear");
}

TEST_F(ContinuumConfig, Solve2dUnknownKeysNameFileLineAndTheAllowedOnes) {
  EXPECT_EQ(solve2d_error("bad_2d.toml", kGrid + "nzz = 5\n"),
            "bad_2d.toml:6: unknown key 'grid.nzz'; allowed: geometry, x, nx, z, nz");
  EXPECT_EQ(solve2d_error("top.toml", kGrid + kRest + "[solver]\nx = 1\n"),
            "top.toml:15: unknown key 'solver'; allowed: grid, model, gravity, fields, time, output");
  // An unknown key is reported before a bad value elsewhere (every table's keys are checked first).
  EXPECT_EQ(solve2d_error("both.toml", "[grid]\ngeometry = \"cartesian\"\n[time]\nt_endd = 1.0\n"),
            "both.toml:4: unknown key 'time.t_endd'; allowed: t_end, t_out, t_first, dt, scheme");
}

TEST_F(ContinuumConfig, Solve2dBadValuesNameFileLineKeyAndWhatIsAllowed) {
  EXPECT_EQ(solve2d_error("geom.toml", "[grid]\ngeometry = \"cartesian\"\n" + kGrid.substr(7) + kRest),
            "geom.toml:2: grid.geometry: 'cartesian' is not known; allowed: planar, axisymmetric");
  EXPECT_EQ(solve2d_error("range.toml", "[grid]\nx = [0.03, -0.03]\nnx = 8\nz = [0.0, 0.04]\nnz = 4\n" + kRest),
            "range.toml:2: grid.x: expected an array of two numbers [min, max] with min < max (m)");
  EXPECT_EQ(solve2d_error("nx.toml", "[grid]\nx = [-0.03, 0.03]\nz = [0.0, 0.04]\nnz = 4\n" + kRest),
            "nx.toml:1: grid.nx: missing required integer; allowed: 1 <= value <= 100000");
  EXPECT_EQ(solve2d_error("d.toml", kGrid + "[model]\nD = -1e-5\n" + kRest.substr(kRest.find("[fields]"))),
            "d.toml:7: model.D: value -1e-05 is out of range; allowed: 0 <= value <= 1.7976931348623157e+308 "
            "(m^2/s)");
  const std::string rest_time = kRest.substr(0, kRest.find("[time]"));
  EXPECT_EQ(solve2d_error("tf.toml", "time = 1.0\n" + kGrid + rest_time), "tf.toml:1: time: expected a table");
  EXPECT_EQ(solve2d_error("t_first.toml", kGrid + rest_time + "[time]\nt_end = 1.0\nt_first = 2.0\n"),
            "t_first.toml:13: time.t_first: value 2 must be > 0 and <= t_end = 1 (s)");
  EXPECT_EQ(solve2d_error("out.toml", kGrid + rest_time + "[time]\nt_end = 1.0\n"),
            "solve2d: give --out FILE or output.file in the configuration");
}

TEST_F(ContinuumConfig, Solve2dFieldsTakeExactlyOneSourceAndItsOwnOptions) {
  const std::string model = "[model]\nD = 1e-6\n", tail = "[time]\nt_end = 1.0\n[output]\nfile = \"o.csv\"\n";
  EXPECT_NE(solve2d_error("two.toml", kGrid + model + "[fields]\nfile = \"f.csv\"\ngrid = \"g.csv\"\n" + tail)
                .find("two.toml:8: [fields] needs exactly one of file = \"fields.csv\""),
            std::string::npos);
  EXPECT_EQ(solve2d_error("bad.toml", kGrid + model + "[fields]\ngrid = \"cells.csv\"\nmobility = \"sheer\"\n" + tail),
            "bad.toml:10: fields.mobility: 'sheer' is not known; allowed: none, shear");
  EXPECT_EQ(solve2d_error("good.toml", kGrid + model + "[fields]\ngrid = \"cells.csv\"\n" + tail, {"", "sheer"}),
            "--mobility 'sheer' is unknown; allowed: none, shear");
  EXPECT_EQ(
      solve2d_error("prof.toml",
                    kGrid + model + "[fields]\nsigma_k_exp = [5.0, 60.0]\nrho = 1500.0\nmobility = \"shear\"\n" + tail),
      "prof.toml:11: fields.mobility: only with grid = \"cells.csv\" (an analyze --grid file)");
  EXPECT_EQ(solve2d_error("cli.toml", kGrid + model + "[fields]\nfile = \"f.csv\"\n" + tail, {"", "shear"}),
            "--mobility shear: only with [fields] grid = \"cells.csv\" (the shear rate comes from an analyze --grid "
            "file's streamwise velocity)");
  EXPECT_EQ(
      solve2d_error("nb.toml",
                    kGrid + model + "[fields]\nsigma_k_exp = [5.0, 60.0]\nrho = 1500.0\nproject_flow = true\n" + tail),
      "nb.toml:11: fields.project_flow: only with grid = \"cells.csv\" or file = \"fields.csv\" (a mean flow "
      "read from cells)");
  EXPECT_EQ(solve2d_error("ab.toml", kGrid + model + "[fields]\nsigma_k_exp = [5.0]\nrho = 1500.0\n" + tail),
            "ab.toml:9: fields.sigma_k_exp: expected an array of two numbers [A, B] (Pa, 1/m)");
  // [gravity] takes s_g itself or g, incline_deg, c_D, not both.
  EXPECT_EQ(solve2d_error("both.toml", kGrid + model +
                                           "[gravity]\ns_g = 1e-3\nc_D = 2000.0\n[fields]\n"
                                           "sigma_k_exp = [5.0, 60.0]\nrho = 1500.0\n" +
                                           tail),
            "both.toml:10: gravity.c_D: give either s_g or g, incline_deg and c_D, not both");
}
