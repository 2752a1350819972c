#include "demix/run/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>
#include <unistd.h>

#include "demix/contact/presets.hpp"
#include "demix/core/error.hpp"
#include "demix/io/snapshot_writer.hpp"
#include "demix/scenario/chute.hpp"
#include "demix/scenario/filling.hpp"
#include "demix/scenario/split_bottom.hpp"

namespace demix {

namespace fs = std::filesystem;

void build_system(const RunConfig& c, Simulation& sim) {
  Preset preset = make_preset(c.preset, c.clamp_normal, c.per_contact);
  ContactModel& m = preset.model;
  if (!c.mixture.diameters.empty()) {
    std::vector<Species> chosen;
    for (double d : c.mixture.diameters) {
      const int s = find_species_by_diameter(m, d);
      Species sp = s >= 0 ? m.species[static_cast<std::size_t>(s)] : Species{fmt::format("{:g}mm", d * 1e3), 0, d, 0.0};
      chosen.push_back(sp);
    }
    // Explicit tables refer to the preset's species order: keep it when the diameters match it.
    if (!c.preset.starts_with("thesis") || chosen.size() != m.species.size() ||
        chosen[0].diameter != m.species[0].diameter) {
      if (c.preset.starts_with("thesis")) {
        throw InputError(fmt::format("{}: mixture.diameters: the table preset '{}' needs [0.002, 0.003] in this order",
                                     c.file, c.preset));
      }
      m.species = chosen;
    }
  }
  for (auto& s : m.species) s.polydispersity = c.mixture.polydispersity;
  m.build();
  sim.model = m;
  sim.dt = c.dt;
  sim.integrator = c.integrator;
  sim.threads = c.threads;
  sim.skin = c.skin;
  sim.expected_impact_speed = c.expected_impact_speed;
  sim.warn_steps_per_contact = c.warn_steps;
  sim.min_steps_per_contact = c.min_steps;
  if (c.scenario == "chute") build_chute(c.chute, sim, preset.wall_material);
  if (c.scenario == "parallel_split_bottom") build_parallel_split_bottom(c.parallel, sim, preset.wall_material);
  if (c.scenario == "circular_split_bottom") build_circular_split_bottom(c.circular, sim, preset.wall_material);
  if (c.scenario == "experiment_cell") build_experiment_cell(c.experiment, sim, preset.wall_material);
}

namespace {

struct Thermo {
  double kinetic, rotational;
  Vec3 mean_velocity;
  std::size_t contacts;
  double max_overlap, max_overlap_rel;
};

Thermo measure(const Simulation& sim) {
  Thermo t{sim.kinetic_energy(), sim.rotational_energy(), {}, 0, 0.0, 0.0};
  const Particles& p = sim.particles;
  double mass = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (!p.is_free(i)) continue;
    t.mean_velocity += p.mass[i] * p.vel[i];
    mass += p.mass[i];
  }
  if (mass > 0.0) t.mean_velocity = t.mean_velocity / mass;
  for (const ContactRecord& c : sim.contacts()) {
    ++t.contacts;
    t.max_overlap = std::max(t.max_overlap, c.overlap);
    const double r = c.id_j < 0 ? p.radius[c.i] : std::min(p.radius[c.i], p.radius[c.j]);
    t.max_overlap_rel = std::max(t.max_overlap_rel, c.overlap / r);
  }
  return t;
}

/// NaN/Inf, runaway overlaps and particles outside the walls stop the run with a diagnosis.
void check_health(const Simulation& sim, const Thermo& th, double max_fraction) {
  const Particles& p = sim.particles;
  const Domain& d = sim.domain;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const Vec3& x = p.pos[i];
    const Vec3& v = p.vel[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z)) {
      throw SimulationError(fmt::format(
          "particle {} has a non-finite position or velocity at t = {:.6g} s; likely cause: a time "
          "step too large for the contact stiffness, or a wall placed inside the particles",
          p.id[i], sim.time()));
    }
    for (int k = 0; k < 3; ++k) {
      if (d.periodic[k] || d.has_sector()) continue;
      const double margin = 0.5 * (d.hi[k] - d.lo[k]);
      if (x[k] < d.lo[k] - margin || x[k] > d.hi[k] + margin) {
        throw SimulationError(fmt::format(
            "particle {} left the domain along {} at t = {:.6g} s (position {:.6g} m, box {:.6g}..{:.6g} m); "
            "likely cause: it passed through a wall because the time step is too large for its speed",
            p.id[i], "xyz"[k], sim.time(), x[k], d.lo[k], d.hi[k]));
      }
    }
  }
  if (th.max_overlap_rel > max_fraction) {
    throw SimulationError(fmt::format(
        "an overlap reached {:.3g} of a radius at t = {:.6g} s (limit {:.3g}); likely cause: a time step "
        "too large or particles created overlapping",
        th.max_overlap_rel, sim.time(), max_fraction));
  }
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    auto f = fmt::output_file(tmp.string());
    f.print("{}", text);
  }
  fs::rename(tmp, path);
}

}  // namespace

int execute_run(const RunConfig& c, const RunOptions& o) {
  // Everything that can be refused is checked before the run directory exists.
  Simulation sim;
  build_system(c, sim);
  sim.warn = [&](const std::string& msg) {
    if (!o.quiet) std::fprintf(stderr, "demix: %s\n", msg.c_str());
  };
  sim.setup();
  const fs::path dir = o.out_dir;
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw InputError(fmt::format("run directory '{}' exists and is not empty; choose another --out", dir.string()));
  }
  fs::create_directories(dir);
  write_text_atomically(dir / "config.toml", resolved_toml(c));

  std::vector<std::string> names;
  for (const auto& s : sim.model.species) names.push_back(s.name);
  SnapshotWriter snaps(dir.string(), names);
  const fs::path thermo_tmp = dir / "thermo.csv.tmp";
  std::FILE* thermo = std::fopen(thermo_tmp.c_str(), "w");
  if (!thermo) throw InputError(fmt::format("cannot write '{}'", thermo_tmp.string()));
  std::fprintf(thermo, "time,step,kinetic_energy,rotational_energy,mean_vx,mean_vy,mean_vz,contacts,"
                       "max_overlap,max_overlap_over_radius,rebuilds,particle_steps_per_second\n");

  const long total = std::lround(c.duration / c.dt);
  const long thermo_every = std::max(1L, std::lround(c.output.thermo_interval / c.dt));
  const long snap_every = c.output.snapshot_interval > 0 ? std::max(1L, std::lround(c.output.snapshot_interval / c.dt)) : 0;
  const bool tty = isatty(STDERR_FILENO);
  std::size_t flowing = 0;
  for (std::size_t i = 0; i < sim.particles.n_owned; ++i) flowing += sim.particles.is_free(i);
  if (!o.quiet) {
    std::fprintf(stderr, "demix run: %s scenario, %zu particles (%zu flowing), %ld steps of %g s, %d thread(s)\n",
                 c.scenario.c_str(), sim.particles.n_owned, flowing, total, c.dt, sim.thread_count());
  }
  auto start = std::chrono::steady_clock::now();
  auto last_row = start, last_print = start;
  long last_row_step = 0;
  auto write_row = [&]() {
    const Thermo th = measure(sim);
    const auto now = std::chrono::steady_clock::now();
    const double secs = std::chrono::duration<double>(now - last_row).count();
    const double rate = secs > 0 ? static_cast<double>(flowing) * static_cast<double>(sim.step_count() - last_row_step) / secs : 0.0;
    std::fprintf(thermo, "%.17g,%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%.17g,%.17g,%lld,%.6g\n", sim.time(),
                 static_cast<long long>(sim.step_count()), th.kinetic, th.rotational, th.mean_velocity.x,
                 th.mean_velocity.y, th.mean_velocity.z, th.contacts, th.max_overlap, th.max_overlap_rel,
                 static_cast<long long>(sim.rebuild_count()), rate);
    std::fflush(thermo);
    last_row = now;
    last_row_step = static_cast<long>(sim.step_count());
    return th;
  };
  try {
    check_health(sim, write_row(), o.max_overlap_fraction);
    snaps.write(sim, c.output.contacts);
    if (c.has_filling()) {
      // Filling [§2.5]: settle with the motions at rest, then shear for `duration` from the settle time.
      long since_row = 0;
      const long check_steps = std::max(1L, std::lround(c.settle.check_interval / c.dt));
      const SettleResult settled = settle(sim, c.settle, [&](const Simulation&) {
        since_row += check_steps;
        if (since_row >= thermo_every) {
          check_health(sim, write_row(), o.max_overlap_fraction);
          since_row = 0;
        }
        const auto now = std::chrono::steady_clock::now();
        if (!o.quiet && std::chrono::duration<double>(now - last_print).count() > (tty ? 0.5 : 10.0)) {
          std::fprintf(stderr, "%ssettling: t = %.4f s  kinetic energy %.3g J per particle (criterion %.3g)%s",
                       tty ? "\r" : "", sim.time(), kinetic_energy_per_particle(sim), c.settle.kinetic_energy,
                       tty ? "   " : "\n");
          last_print = now;
        }
      });
      if (!o.quiet && tty) std::fprintf(stderr, "\n");
      if (last_row_step != sim.step_count()) check_health(sim, write_row(), o.max_overlap_fraction);
      snaps.write(sim, c.output.contacts);
      if (!o.quiet) {
        std::fprintf(stderr, "demix run: fill settled at t = %.4g s (%lld steps, kinetic energy %.3g J per particle); "
                     "boundary motion starts\n", settled.time, static_cast<long long>(settled.steps),
                     settled.kinetic_energy_per_particle);
      }
      start = last_print = std::chrono::steady_clock::now();  // progress and ETA of the sheared run
    }
    for (long s = 1; s <= total; ++s) {
      sim.step();
      if (s % thermo_every == 0 || s == total) check_health(sim, write_row(), o.max_overlap_fraction);
      if ((snap_every > 0 && s % snap_every == 0) || s == total) snaps.write(sim, c.output.contacts);
      const auto now = std::chrono::steady_clock::now();
      const double since_print = std::chrono::duration<double>(now - last_print).count();
      if (!o.quiet && (since_print > (tty ? 0.5 : 10.0) || s == total)) {
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double frac = static_cast<double>(s) / static_cast<double>(total);
        const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0.0;
        const double rate = static_cast<double>(flowing) * static_cast<double>(s) / elapsed;
        std::fprintf(stderr, "%st = %.4f s  %5.1f %%  ETA %.0f s  %.3g particle-steps/s%s", tty ? "\r" : "",
                     sim.time(), 100 * frac, eta, rate, tty ? "   " : "\n");
        last_print = now;
      }
    }
  } catch (const SimulationError&) {
    snaps.write(sim, c.output.contacts);  // the diagnostic frame
    snaps.close();
    std::fclose(thermo);
    fs::rename(thermo_tmp, dir / "thermo.csv");
    throw;
  }
  if (!o.quiet && tty) std::fprintf(stderr, "\n");
  std::fclose(thermo);
  fs::rename(thermo_tmp, dir / "thermo.csv");
  snaps.close();
  return 0;
}

}  // namespace demix
