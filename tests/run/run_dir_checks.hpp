#pragma once
// Checks shared by the restart and kill tests: two run directories hold the same run bit for
// bit, and every file of a run directory under its final name is complete and readable.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "demix/analysis/readers.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/phases.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/runner.hpp"

namespace demix::test {

namespace fs = std::filesystem;

inline std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The row without its last column (particle_steps_per_second is wall-clock, not physics).
inline std::string without_rate(const std::string& row) { return row.substr(0, row.rfind(',')); }

/// Every frame (time, step, ids, species, radii, positions, velocities, spins, contacts) and
/// every thermo row (but its throughput column) are identical.
inline void expect_same_run(const fs::path& a, const fs::path& b) {
  const analysis::Dataset da = analysis::read_snapshots((a / "snapshots.h5").string());
  const analysis::Dataset db = analysis::read_snapshots((b / "snapshots.h5").string());
  ASSERT_EQ(da.frames.size(), db.frames.size());
  ASSERT_GE(da.frames.size(), 2u);
  for (std::size_t k = 0; k < da.frames.size(); ++k) {
    const analysis::Frame& fa = da.frames[k];
    const analysis::Frame& fb = db.frames[k];
    ASSERT_EQ(fa.time, fb.time) << "frame " << k;
    ASSERT_EQ(fa.step, fb.step) << "frame " << k;
    ASSERT_EQ(fa.id, fb.id) << "frame " << k;
    ASSERT_EQ(fa.species, fb.species) << "frame " << k;
    ASSERT_EQ(fa.radius, fb.radius) << "frame " << k;
    for (std::size_t i = 0; i < fa.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(fa.pos[i][c], fb.pos[i][c]) << "frame " << k << " particle " << fa.id[i];
        ASSERT_EQ(fa.vel[i][c], fb.vel[i][c]) << "frame " << k << " particle " << fa.id[i];
        ASSERT_EQ(fa.omega[i][c], fb.omega[i][c]) << "frame " << k << " particle " << fa.id[i];
      }
    }
    ASSERT_EQ(fa.contacts.size(), fb.contacts.size()) << "frame " << k;
    for (std::size_t m = 0; m < fa.contacts.size(); ++m) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(fa.contacts[m].force[c], fb.contacts[m].force[c]) << "frame " << k;
    }
  }
  // LAMMPS text dumps: the frames of all segments, in order, are the same text.
  auto dump_text = [](const fs::path& dir) {
    std::vector<std::string> all;
    for (int k = 0;; ++k) {
      const fs::path seg =
          dir / "dump" / ("part-" + std::string(5 - std::to_string(k).size(), '0') + std::to_string(k) + ".lammpstrj");
      if (!fs::exists(seg)) break;
      for (auto& line : lines_of(seg)) all.push_back(std::move(line));
    }
    return all;
  };
  EXPECT_EQ(dump_text(a), dump_text(b));
  const auto ta = lines_of(a / "thermo.csv");
  const auto tb = lines_of(b / "thermo.csv");
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_GE(ta.size(), 3u);
  for (std::size_t k = 0; k < ta.size(); ++k) EXPECT_EQ(without_rate(ta[k]), without_rate(tb[k])) << "row " << k;
  // The record of the phases (pour, settle time, shear start) is the same, to the last digit.
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  ASSERT_TRUE(fs::exists(a / "phases.json"));
  EXPECT_EQ(text(a / "phases.json"), text(b / "phases.json"));
}

/// Every file under its final name is whole: config.toml parses, thermo.csv has complete numeric
/// rows, snapshots.h5 (and each published segment) reads frame by frame, each checkpoint loads.
inline void expect_readable_run_dir(const fs::path& dir) {
  ASSERT_TRUE(fs::exists(dir / "config.toml"));
  const RunConfig c = load_run_config((dir / "config.toml").string());
  if (fs::exists(dir / "thermo.csv")) {
    const auto rows = lines_of(dir / "thermo.csv");
    ASSERT_FALSE(rows.empty());
    const auto columns = std::count(rows[0].begin(), rows[0].end(), ',');
    for (std::size_t k = 1; k < rows.size(); ++k) {
      ASSERT_EQ(std::count(rows[k].begin(), rows[k].end(), ','), columns) << "thermo.csv row " << k << ": " << rows[k];
      std::istringstream in(rows[k]);
      for (std::string cell; std::getline(in, cell, ',');) {
        std::size_t used = 0;
        ASSERT_NO_THROW((void)std::stod(cell, &used)) << "thermo.csv row " << k;
        ASSERT_EQ(used, cell.size()) << "thermo.csv row " << k << ": " << cell;
      }
    }
  }
  if (fs::exists(dir / "snapshots.h5")) {
    ASSERT_NO_THROW((void)analysis::read_snapshots((dir / "snapshots.h5").string()));
  }
  ASSERT_NO_THROW((void)read_phases(dir.string()));
  if (fs::is_directory(dir / "snapshots")) {
    for (const auto& e : fs::directory_iterator(dir / "snapshots")) {
      if (e.path().extension() == ".tmp") continue;
      ASSERT_NO_THROW((void)analysis::read_snapshots(e.path().string())) << e.path();
    }
  }
  if (fs::is_directory(dir / "dump")) {
    for (const auto& e : fs::directory_iterator(dir / "dump")) {
      if (e.path().extension() == ".tmp") continue;
      ASSERT_NO_THROW((void)analysis::read_lammps_dump(e.path().string(), {})) << e.path();
    }
  }
  if (fs::is_directory(dir / "checkpoints")) {
    for (const auto& e : fs::directory_iterator(dir / "checkpoints")) {
      if (e.path().extension() == ".tmp") continue;
      RunConfig dry = c;
      dry.without_particles();
      System sys;
      EngineOptions opt;
      build_system(dry, sys, opt);
      sys.particles = Particles{};
      opt.warn = [](const std::string&) {};
      Simulation sim(std::move(sys), opt);
      ASSERT_NO_THROW((void)read_checkpoint(sim, e.path().string())) << e.path();
    }
  }
}

}  // namespace demix::test
