// `demix analyze clusters|index|erf|kinetic` on small LAMMPS dumps written here: the CSV columns
// and values, the fit JSON, and bad input (exit code 2 with the option, the value and what is
// allowed, no output written).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "../support/cli.hpp"

namespace fs = std::filesystem;
using demix::test_support::run_demix;
using demix::test_support::shell_quote;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("demix_test_analyze_derived_" + std::to_string(getpid()));

/// `demix analyze ARGS`; `err` gets its standard error.
int run(const std::string& args, std::string& err) { return run_demix(DEMIX_BIN, "analyze " + args, kDir, err); }

/// A CSV as header names → columns.
std::map<std::string, std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ','); ++k)
      cols[head.at(k)].push_back(c == "nan" ? std::nan("") : std::stod(c));
  }
  return cols;
}

struct Atom {
  int id, type;
  double r, x, y, z, vx, vy, vz;
};

void write_dump(const fs::path& p, const std::vector<std::pair<long, std::vector<Atom>>>& frames, double lo,
                double hi) {
  std::ofstream out(p);
  out.precision(17);
  for (const auto& [step, atoms] : frames) {
    out << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << atoms.size() << "\nITEM: BOX BOUNDS pp pp ff\n";
    for (int k = 0; k < 3; ++k) out << lo << ' ' << hi << '\n';
    out << "ITEM: ATOMS id type radius x y z vx vy vz\n";
    for (const Atom& a : atoms)
      out << a.id << ' ' << a.type << ' ' << a.r << ' ' << a.x << ' ' << a.y << ' ' << a.z << ' ' << a.vx << ' ' << a.vy
          << ' ' << a.vz << '\n';
  }
}

class AnalyzeDerived : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
  }
  void TearDown() override { fs::remove_all(kDir); }
};

}  // namespace

// Six particles; contacts 1-2, 2-3 (a chain of 3), 4-5, and 6 alone at step 0; everything joined
// at step 10 (a chain of 6).
TEST_F(AnalyzeDerived, Clusters) {
  std::vector<Atom> atoms;
  for (int i = 1; i <= 6; ++i) atoms.push_back({i, 1, 0.001, 0.002 * i, 0.5, 0.5, 0, 0, 0});
  write_dump(kDir / "a.dump", {{0, atoms}, {10, atoms}}, 0, 1);
  std::ofstream c(kDir / "c.dump");
  const auto frame = [&](long step, const std::vector<std::pair<int, int>>& pairs) {
    c << "ITEM: TIMESTEP\n"
      << step << "\nITEM: NUMBER OF ENTRIES\n"
      << pairs.size()
      << "\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\n"
         "ITEM: ENTRIES c_cid[1] c_cid[2] c_cf[1] c_cf[2] c_cf[3] c_cf[4] c_cf[5] c_cf[6] c_cf[7] c_cf[8] c_cf[9]\n";
    for (const auto& [a, b] : pairs) c << a << ' ' << b << " 1 0 0 0 0 0 -0.002 0 0\n";
  };
  frame(0, {{1, 2}, {2, 3}, {4, 5}});
  frame(10, {{1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}});
  c.close();
  std::string err;
  const fs::path out = kDir / "clusters.csv", sizes = kDir / "sizes.csv";
  ASSERT_EQ(run("clusters " + shell_quote(kDir / "a.dump") + " --contacts " + shell_quote(kDir / "c.dump") +
                    " --dt 0.1 --out " + shell_quote(out) + " --sizes " + shell_quote(sizes),
                err),
            0)
      << err;
  auto t = read_csv(out);
  ASSERT_EQ(t["time"].size(), 2u);
  EXPECT_DOUBLE_EQ(t["time"][1], 1.0);
  EXPECT_EQ(t["particles"], (std::vector<double>{6, 6}));
  EXPECT_EQ(t["contacts"], (std::vector<double>{3, 5}));
  EXPECT_EQ(t["clusters"], (std::vector<double>{3, 1}));
  EXPECT_EQ(t["largest"], (std::vector<double>{3, 6}));
  EXPECT_DOUBLE_EQ(t["largest_fraction"][0], 0.5);
  EXPECT_NEAR(t["mean_size_weighted"][0], (9.0 + 4.0 + 1.0) / 6.0, 1e-9);  // CSV: 10 significant digits
  auto s = read_csv(sizes);
  EXPECT_EQ(s["size"], (std::vector<double>{1, 2, 3, 6}));
  EXPECT_EQ(s["clusters"], (std::vector<double>{1, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(s["particle_fraction"][3], 0.5);
  // Without contact data: exit code 2, saying what to give.
  EXPECT_EQ(run("clusters " + shell_quote(kDir / "a.dump") + " --out " + shell_quote(kDir / "x.csv"), err), 2);
  EXPECT_NE(err.find("--contacts"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kDir / "x.csv"));
}

// Two species along y; species 1 drifts from mixed to fully at y < 0.5 as 1 − e^{−t/τ}: σ̄ rises
// to its final value, and the one-stage fit finds τ.
TEST_F(AnalyzeDerived, IndexAndFit) {
  std::vector<std::pair<long, std::vector<Atom>>> frames;
  const double tau = 3.0;
  for (int f = 0; f <= 30; ++f) {
    const double t = 0.5 * f, a = 1.0 - std::exp(-t / tau);
    std::vector<Atom> atoms;
    int id = 1;
    // Ten columns in y; in each, 10 small spheres of either type; the fraction of type 1 in the
    // lower half y < 0.5 is (1 + a)/2, in the upper half (1 − a)/2 (a whole number of particles,
    // rounded).
    for (int j = 0; j < 10; ++j) {
      const double frac = j < 5 ? 0.5 * (1 + a) : 0.5 * (1 - a);
      const int n1 = static_cast<int>(std::lround(frac * 20));
      for (int k = 0; k < 20; ++k)
        atoms.push_back({id++, k < n1 ? 1 : 2, 0.004, 0.05 * k + 0.025, 0.1 * j + 0.05, 0.5, 0, 0, 0});
    }
    frames.push_back({f * 5, atoms});
  }
  write_dump(kDir / "a.dump", frames, 0, 1);
  std::string err;
  const fs::path out = kDir / "index.csv", json = kDir / "fit.json";
  ASSERT_EQ(run("index " + shell_quote(kDir / "a.dump") +
                    " --dt 0.1 --type-names 1=small,2=large --axis y --bins 10 --range 0 1 "
                    "--species small --fit one --json " +
                    shell_quote(json) + " --out " + shell_quote(out),
                err),
            0)
      << err;
  auto t = read_csv(out);
  ASSERT_EQ(t["sigma"].size(), 31u);
  EXPECT_NEAR(t["sigma"][0], 0.0, 1e-12);  // mixed: φ = 1/2 everywhere
  // Fully segregated: φ = 1 in five bins, 0 in five: σ̄ = sqrt(10 · 0.25 / 9).
  EXPECT_NEAR(t["sigma"].back(), std::sqrt(2.5 / 9.0), 0.02);
  EXPECT_EQ(t["bins_used"][3], 10);
  ASSERT_EQ(t["sigma_fit"].size(), 31u);
  std::ifstream jin(json);
  const nlohmann::json j = nlohmann::json::parse(jin);
  EXPECT_EQ(j["model"], "one_stage");
  const double fitted_tau = j["parameters"]["tau"]["value"], tau_err = j["parameters"]["tau"]["error"];
  std::printf("CLI index fit: tau = %.3f +- %.3f s (3, particle counts rounded)\n", fitted_tau, tau_err);
  EXPECT_NEAR(fitted_tau, tau, 0.3);
  EXPECT_TRUE(j.value("converged", false));
  EXPECT_EQ(j.value("reason", std::string("(no reason key)")), "");
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  EXPECT_NEAR(j["parameters"]["sigma_F"]["value"].get<double>(), std::sqrt(2.5 / 9.0), 0.02);
  EXPECT_EQ(j["covariance"].size(), 3u);
  // Bad input: an unknown species and an unknown fit form exit with 2 and say what is allowed.
  EXPECT_EQ(run("index " + shell_quote(kDir / "a.dump") +
                    " --type-names 1=small,2=large --bins 10 --range 0 1 --species big "
                    "--out " +
                    shell_quote(kDir / "x.csv"),
                err),
            2);
  EXPECT_NE(err.find("--species 'big'"), std::string::npos) << err;
  EXPECT_NE(err.find("allowed: small, large"), std::string::npos) << err;
  EXPECT_EQ(run("index " + shell_quote(kDir / "a.dump") + " --bins 10 --range 0 1 --species 1 --fit three --out " +
                    shell_quote(kDir / "x.csv"),
                err),
            2);
  EXPECT_NE(err.find("--fit 'three': allowed: one, two"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kDir / "x.csv"));
}

// Two species that stay mixed: every frame draws the species of each particle afresh, so σ̄(t) is
// noise about a constant. The one-stage fit is not a result: exit code 0, JSON converged = false
// with a reason, null parameters, the raw optimum kept, `sigma_fit` nan, a warning on stderr.
TEST_F(AnalyzeDerived, IndexFitOfAFlatIndexIsNotAResult) {
  std::vector<std::pair<long, std::vector<Atom>>> frames;
  std::mt19937 rng(5);
  std::bernoulli_distribution coin(0.5);
  for (int f = 0; f <= 40; ++f) {
    std::vector<Atom> atoms;
    int id = 1;
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 20; ++k)
        atoms.push_back({id++, coin(rng) ? 1 : 2, 0.004, 0.05 * k + 0.025, 0.1 * j + 0.05, 0.5, 0, 0, 0});
    frames.push_back({f * 5, atoms});
  }
  write_dump(kDir / "a.dump", frames, 0, 1);
  std::string err;
  const fs::path out = kDir / "index.csv", json = kDir / "fit.json";
  ASSERT_EQ(run("index " + shell_quote(kDir / "a.dump") +
                    " --dt 0.1 --type-names 1=small,2=large --axis y --bins 10 --range 0 1 "
                    "--species small --fit one --json " +
                    shell_quote(json) + " --out " + shell_quote(out),
                err),
            0)
      << err;
  std::ifstream jin(json);
  const nlohmann::json j = nlohmann::json::parse(jin);
  std::printf("CLI flat index: %s\n", j.dump().c_str());
  EXPECT_FALSE(j.value("converged", true));
  EXPECT_FALSE(j.value("reason", std::string()).empty());
  for (const char* name : {"sigma_F", "sigma_delta", "tau"}) {
    EXPECT_TRUE(j["parameters"][name]["value"].is_null()) << name;
    EXPECT_TRUE(j["parameters"][name]["error"].is_null()) << name;
  }
  EXPECT_TRUE(j.contains("raw") && j["raw"]["parameters"]["tau"]["value"].is_number());
  auto t = read_csv(out);
  ASSERT_EQ(t["sigma_fit"].size(), 41u);
  for (double v : t["sigma_fit"]) EXPECT_TRUE(std::isnan(v));
  EXPECT_NE(err.find("demix: warning: analyze index"), std::string::npos) << err;
  EXPECT_NE(err.find("not a result"), std::string::npos) << err;
}

// Particles in a ring 0.06 < r < 0.14 rotating with the erf law of centre 0.10 (lower slice) and
// 0.11 (upper slice): the fitted R_c of each slice, and the prediction column.
TEST_F(AnalyzeDerived, ErfFit) {
  const double Om = 0.5, W = 0.008;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ur(0.06, 0.14), uth(0, 2 * std::numbers::pi), uz(0.0, 0.02);
  std::vector<Atom> atoms;
  for (int i = 1; i <= 6000; ++i) {
    const double r = ur(rng), th = uth(rng), z = uz(rng), rc = z < 0.01 ? 0.10 : 0.11;
    const double w = Om * (0.5 - 0.5 * std::erf((r - rc) / W));
    atoms.push_back({i, 1, 0.0005, 0.2 + r * std::cos(th), 0.2 + r * std::sin(th), z, -w * r * std::sin(th),
                     w * r * std::cos(th), 0});
  }
  write_dump(kDir / "a.dump", {{0, atoms}}, 0, 0.4);
  std::string err;
  const fs::path out = kDir / "erf.csv", grid = kDir / "grid.csv", json = kDir / "erf.json";
  ASSERT_EQ(run("erf " + shell_quote(kDir / "a.dump") +
                    " --center 0.2 0.2 --r-bins 32 --r-range 0.06 0.14 --z-bins 2 "
                    "--z-range 0 0.02 --omega 0.5 --fill-height 0.02 --split 0.121 --grid " +
                    shell_quote(grid) + " --json " + shell_quote(json) + " --out " + shell_quote(out),
                err),
            0)
      << err;
  auto t = read_csv(out);
  ASSERT_EQ(t["R_c"].size(), 2u);
  EXPECT_EQ(t["converged"], (std::vector<double>{1, 1}));
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  {
    std::ifstream jin(json);
    const nlohmann::json j = nlohmann::json::parse(jin);
    ASSERT_EQ(j["slices"].size(), 2u);
    for (const auto& sl : j["slices"]) {
      EXPECT_TRUE(sl["converged"].get<bool>());
      EXPECT_EQ(sl["reason"], "");
      EXPECT_TRUE(sl["R_c_err"].is_number());
    }
    EXPECT_NEAR(j["slices"][0]["R_c"].get<double>(), t["R_c"][0], 1e-9);
  }
  std::printf("CLI erf: R_c = %.5f +- %.5f (0.10), %.5f +- %.5f (0.11); W = %.5f, %.5f (0.008)\n", t["R_c"][0],
              t["R_c_err"][0], t["R_c"][1], t["R_c_err"][1], t["W"][0], t["W"][1]);
  EXPECT_NEAR(t["R_c"][0], 0.10, 0.001);
  EXPECT_NEAR(t["R_c"][1], 0.11, 0.001);
  EXPECT_NEAR(t["W"][0], W, 0.001);
  EXPECT_GT(t["R_c_err"][0], 0.0);
  EXPECT_EQ(t["points"][0], 32);
  EXPECT_LT(t["R_c_pred"][0], 0.121);  // [2.2] at z = 5 mm of a 20 mm fill
  EXPECT_GT(t["R_c_pred"][0], t["R_c_pred"][1]);
  auto g = read_csv(grid);
  EXPECT_EQ(g["omega"].size(), 64u);
  EXPECT_NEAR(g["omega_ratio"][0], 1.0, 0.01);  // r ≈ 0.06: rotating with the inner part
  // Bad input: no Ω.
  EXPECT_EQ(run("erf " + shell_quote(kDir / "a.dump") +
                    " --r-bins 4 --r-range 0.06 0.14 --z-bins 1 --z-range 0 0.02 --out " + shell_quote(kDir / "x.csv"),
                err),
            2);
  EXPECT_NE(err.find("--omega"), std::string::npos) << err;
  EXPECT_EQ(run("erf " + shell_quote(kDir / "a.dump") +
                    " --omega 1 --r-bins 4 --r-range 0.14 0.06 --z-bins 1 --z-range 0 0.02 "
                    "--out " +
                    shell_quote(kDir / "x.csv"),
                err),
            2);
  EXPECT_NE(err.find("--r-range 0.14 0.06: needs 0 <= LO < HI"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kDir / "x.csv"));
}

// An undeveloped flow: the ring turns at ω/Ω = 0.2 − 0.5 (r − 0.06 m)/m everywhere, with no
// shear band in the r-range (`analyze erf` once returned R_c = −0.31 m as a fit here).
// Exit code 0; each slice nan in R_c, R_c_err, W, W_err, converged 0; the JSON says converged =
// false and why (the r-range), with the raw optimum; one warning line per slice on stderr.
TEST_F(AnalyzeDerived, ErfOfAnUndevelopedFlowIsNotAResult) {
  const double Om = 0.5;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ur(0.06, 0.14), uth(0, 2 * std::numbers::pi), uz(0.0, 0.02);
  std::vector<Atom> atoms;
  for (int i = 1; i <= 6000; ++i) {
    const double r = ur(rng), th = uth(rng), z = uz(rng);
    const double w = Om * (0.2 - 0.5 * (r - 0.06));
    atoms.push_back({i, 1, 0.0005, 0.2 + r * std::cos(th), 0.2 + r * std::sin(th), z, -w * r * std::sin(th),
                     w * r * std::cos(th), 0});
  }
  write_dump(kDir / "a.dump", {{0, atoms}}, 0, 0.4);
  std::string err;
  const fs::path out = kDir / "erf.csv", json = kDir / "erf.json";
  const std::string args = "erf " + shell_quote(kDir / "a.dump") +
                           " --center 0.2 0.2 --r-bins 32 --r-range 0.06 0.14 --z-bins 2 --z-range 0 0.02 "
                           "--omega 0.5 --out " +
                           shell_quote(out);
  ASSERT_EQ(run(args, err), 0) << err;
  EXPECT_NE(err.find("demix: warning: analyze erf: slice z = 0.005 m: not a result"), std::string::npos) << err;
  auto t = read_csv(out);
  ASSERT_EQ(t["R_c"].size(), 2u);
  std::printf("CLI erf, undeveloped flow: R_c = %g, %g; W = %g, %g\n", t["R_c"][0], t["R_c"][1], t["W"][0], t["W"][1]);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(std::isnan(t["R_c"][k])) << t["R_c"][k];
    EXPECT_TRUE(std::isnan(t["R_c_err"][k]));
    EXPECT_TRUE(std::isnan(t["W"][k]));
    EXPECT_TRUE(std::isnan(t["W_err"][k]));
  }
  EXPECT_EQ(t["converged"], (std::vector<double>{0, 0}));
  ASSERT_EQ(run(args + " --json " + shell_quote(json), err), 0) << err;
  std::ifstream jin(json);
  const nlohmann::json j = nlohmann::json::parse(jin);
  ASSERT_EQ(j["slices"].size(), 2u);
  for (const auto& sl : j["slices"]) {
    std::printf("  slice z = %g: %s (raw R_c %s)\n", sl["z_center"].get<double>(),
                sl["reason"].get<std::string>().c_str(), sl["raw"]["R_c"].dump().c_str());
    EXPECT_FALSE(sl["converged"].get<bool>());
    EXPECT_NE(sl["reason"].get<std::string>().find("outside the fitted r-range"), std::string::npos);
    EXPECT_TRUE(sl["R_c"].is_null());
    EXPECT_TRUE(sl["raw"]["R_c"].is_number());
  }
}

namespace {

/// A cubic lattice of spacing 0.1 (10 × 10 × 10) over `frames` frames: type 1 (r = 0.02) and
/// type 2 (r = 0.03) alternate; velocities ±s(y, z) in x so that every bin's mean is 0 exactly,
/// s = (0.2 for type 1, 0.1 for type 2) (1 + y), times `upper` above z = 0.4.
std::vector<std::pair<long, std::vector<Atom>>> kinetic_lattice(int frames, double upper) {
  std::vector<std::pair<long, std::vector<Atom>>> out;
  for (int f = 0; f < frames; ++f) {
    std::vector<Atom> atoms;
    int id = 1;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; k < 10; ++k) {
          const int type = (i + j + k) % 2 ? 2 : 1;
          const double y = 0.1 * j + 0.05, z = 0.1 * k + 0.05, layer = z > 0.4 ? upper : 1.0;
          const double s = layer * (type == 1 ? 0.2 : 0.1) * (1 + y), sign = (i + f) % 2 ? 1.0 : -1.0;
          atoms.push_back({id++, type, type == 1 ? 0.02 : 0.03, 0.1 * i + 0.05, y, z, sign * s, 0, 0});
        }
    out.push_back({f, atoms});
  }
  return out;
}

}  // namespace

// Two species in a box, both at rest on average with a velocity spread that differs by species
// and grows with y: the prediction columns are there and defined, the temperatures are the known
// ones, and the measured relative velocity is 0.
TEST_F(AnalyzeDerived, Kinetic) {
  const auto frames = kinetic_lattice(3, 1.0);
  write_dump(kDir / "a.dump", frames, 0, 1);
  std::string err;
  const fs::path out = kDir / "kt.csv";
  ASSERT_EQ(run("kinetic " + shell_quote(kDir / "a.dump") +
                    " --type-names 1=small,2=large --axis y --bins 10 --range 0 1 --out " + shell_quote(out),
                err),
            0)
      << err;
  EXPECT_NE(err.find("small 'small' (r = 0.02 m)"), std::string::npos) << err;
  auto t = read_csv(out);
  ASSERT_EQ(t["v_rel_pred"].size(), 10u);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_NEAR(t["v_rel_meas"][k], 0.0, 1e-12);
    EXPECT_TRUE(std::isfinite(t["v_rel_pred"][k])) << k;
    // T = u'u'/3 with u' = ±s: T_s = (0.2 (1 + y))²/3.
    EXPECT_NEAR(t["T_s"][k], std::pow(0.2 * (1 + t["bin_center"][k]), 2) / 3.0, 1e-9);
  }
  EXPECT_GT(t["P_s"][5], 0.0);
  EXPECT_GT(t["g_ll"][5], t["g_ss"][5]);  // larger spheres: larger contact value
  // Bad input: an unknown pressure form.
  EXPECT_EQ(run("kinetic " + shell_quote(kDir / "a.dump") + " --bins 10 --range 0 1 --pressure species --out " +
                    shell_quote(kDir / "x.csv"),
                err),
            2);
  EXPECT_NE(err.find("--pressure 'species' is unknown; allowed: mixture, literal"), std::string::npos) << err;
  EXPECT_EQ(run("kinetic " + shell_quote(kDir / "a.dump") + " --axis r --bins 10 --range 0 1 --out " +
                    shell_quote(kDir / "x.csv"),
                err),
            2);
  EXPECT_NE(err.find("'r' is unknown; allowed: x, y, z"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kDir / "x.csv"));
}

// The same lattice with a velocity spread twice as large above z = 0.4: `--z-range` gives each
// layer's temperatures (the parallel cell's kinetic-theory test at several heights, Figs
// 4.18-4.20), the whole height their mean, and a layer without room is bad input.
TEST_F(AnalyzeDerived, KineticInHeightLayers) {
  const auto frames = kinetic_lattice(2, 2.0);
  write_dump(kDir / "layers.dump", frames, 0, 1);
  const std::string base = "kinetic " + shell_quote(kDir / "layers.dump") +
                           " --type-names 1=small,2=large --axis y --bins 10 --range 0 1 --out ";
  std::string err;
  std::map<std::string, std::map<std::string, std::vector<double>>> t;
  for (const auto& [name, layer] : std::vector<std::pair<std::string, std::string>>{
           {"low", " --z-range 0 0.4"}, {"high", " --z-range 0.4 1"}, {"all", ""}}) {
    const fs::path out = kDir / ("kt_" + name + ".csv");
    ASSERT_EQ(run(base + shell_quote(out) + layer, err), 0) << err;
    t[name] = read_csv(out);
    ASSERT_EQ(t[name]["T_s"].size(), 10u) << name;
  }
  for (std::size_t k = 0; k < 10; ++k) {
    const double T_low = std::pow(0.2 * (1 + t["low"]["bin_center"][k]), 2) / 3.0;
    EXPECT_NEAR(t["low"]["T_s"][k], T_low, 1e-9) << k;
    EXPECT_NEAR(t["high"]["T_s"][k], 4.0 * T_low, 1e-9) << k;
    EXPECT_NEAR(t["all"]["T_s"][k], (0.4 * 1.0 + 0.6 * 4.0) * T_low, 1e-9) << k;  // 4 of 10 planes below
    EXPECT_NEAR(t["low"]["f_s"][k], t["all"]["f_s"][k], 1e-12) << k;              // the same packing in each layer
    EXPECT_TRUE(std::isfinite(t["high"]["v_rel_pred"][k])) << k;
  }
  EXPECT_EQ(run(base + shell_quote(kDir / "x.csv") + " --z-range 0.5 0.2", err), 2);
  EXPECT_NE(err.find("--z-range LO HI: needs two numbers with LO < HI"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kDir / "x.csv"));
}

// The profiles command still needs its options when no subcommand is given.
TEST_F(AnalyzeDerived, ProfilesWithoutSubcommandStillCheckTheirOptions) {
  write_dump(kDir / "a.dump", {{0, {{1, 1, 0.001, 0.5, 0.5, 0.5, 0, 0, 0}}}}, 0, 1);
  std::string err;
  EXPECT_EQ(run(shell_quote(kDir / "a.dump") + " --bins 2 --range 0 1", err), 2);
  EXPECT_NE(err.find("--out FILE is required"), std::string::npos) << err;
  EXPECT_EQ(run(shell_quote(kDir / "a.dump") + " --range 0 1 --out " + shell_quote(kDir / "p.csv"), err), 2);
  EXPECT_NE(err.find("--bins 0: must be >= 1"), std::string::npos) << err;
  EXPECT_EQ(run("--bins 2 --range 0 1 --out " + shell_quote(kDir / "p.csv"), err), 2);
  EXPECT_NE(err.find("INPUT is required"), std::string::npos) << err;
  EXPECT_EQ(run(shell_quote(kDir / "a.dump") + " --bins 2 --range 0 1 --out " + shell_quote(kDir / "p.csv"), err), 0)
      << err;
  EXPECT_TRUE(fs::exists(kDir / "p.csv"));
}
