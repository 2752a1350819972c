// `demix bench chute`: the reference workload of shared/bench/WORKLOAD.md, timed.
#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "demix/core/error.hpp"
#include "demix/scenario/reference_chute.hpp"

namespace demix::app {

namespace {

struct BenchOptions {
  long particles = 8080;
  long steps = 2000;
  int threads = 1;
  double warmup_time = 0.4;
  double skin = 4e-4;  // the bench skin of every code (bench/run, docs/performance.md)
  std::uint64_t seed = 1;
  bool json = false;
  bool profile = false;
  std::string lammps_dir;
  std::string state;
};

double mean_fall_velocity(const Simulation& sim) {
  double v = 0.0;
  long n = 0;
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (!p.is_free(i)) continue;
    v += p.vel[i].z;
    ++n;
  }
  return n ? v / static_cast<double>(n) : 0.0;
}

/// The step profile in microseconds per step: per phase and thread, work and wait.
nlohmann::json profile_json(const StepProfile& p) {
  const double per_step = p.steps > 0 ? 1e6 / static_cast<double>(p.steps) : 0.0;
  nlohmann::json phases = nlohmann::json::object();
  for (int f = 0; f < StepProfile::n_phases; ++f) {
    nlohmann::json work = nlohmann::json::array(), wait = nlohmann::json::array();
    for (int t = 0; t < p.threads; ++t) {
      work.push_back(p.work[static_cast<std::size_t>(t)][f] * per_step);
      wait.push_back(p.wait[static_cast<std::size_t>(t)][f] * per_step);
    }
    phases[StepProfile::phase_names[static_cast<std::size_t>(f)]] = {{"work_us_per_step", work},
                                                                     {"wait_us_per_step", wait}};
  }
  nlohmann::json wake = nlohmann::json::array();
  for (double w : p.wake) wake.push_back(w * per_step);
  nlohmann::json rebuild = nlohmann::json::object();
  for (int r = 0; r < StepProfile::n_parts; ++r) {
    rebuild[StepProfile::part_names[static_cast<std::size_t>(r)]] = p.rebuild[static_cast<std::size_t>(r)] * per_step;
  }
  return {{"steps", p.steps},
          {"rebuilds", p.rebuilds},
          {"phases", phases},
          {"wake_us_per_step", wake},
          {"rebuild_us_per_step", rebuild}};
}

void print_profile(const StepProfile& p, std::ostream& os) {
  const double per_step = p.steps > 0 ? 1e6 / static_cast<double>(p.steps) : 0.0;
  os << fmt::format("profile, microseconds per step ({} steps, {} rebuilds); per thread work / wait:\n", p.steps,
                    p.rebuilds);
  for (int f = 0; f < StepProfile::n_phases; ++f) {
    os << fmt::format("  {:<20}", StepProfile::phase_names[static_cast<std::size_t>(f)]);
    for (int t = 0; t < p.threads; ++t) {
      os << fmt::format("  {:8.2f} / {:7.2f}", p.work[static_cast<std::size_t>(t)][f] * per_step,
                        p.wait[static_cast<std::size_t>(t)][f] * per_step);
    }
    os << '\n';
  }
  os << fmt::format("  {:<20}", "wake-up");
  for (double w : p.wake) os << fmt::format("  {:8.2f}          ", w * per_step);
  os << "\n  rebuild (master):";
  for (int r = 0; r < StepProfile::n_parts; ++r) {
    os << fmt::format(" {} {:.2f}", StepProfile::part_names[static_cast<std::size_t>(r)],
                      p.rebuild[static_cast<std::size_t>(r)] * per_step);
  }
  os << '\n';
}

constexpr long kBoxParticles = 8080;  // the thesis box (40 mm deep)

int run_bench(const BenchOptions& o) {
  if (o.particles < 100) throw InputError("--particles must be at least 100");
  if (o.steps < 1) throw InputError("--steps must be at least 1");
  if (o.threads < 1) throw InputError("--threads must be at least 1");
  // From twice the thesis box on, the warmed-up thesis box is tiled along x (a replicated chute):
  // every copy starts from the flowed state, and no warm-up of the large system is needed.
  const int copies = o.particles >= 2 * kBoxParticles
                         ? static_cast<int>(std::lround(static_cast<double>(o.particles) / kBoxParticles))
                         : 1;
  const long per_box = copies > 1 ? kBoxParticles : o.particles;
  System box_sys;
  EngineOptions opt;
  const bool cached = !o.state.empty() && std::filesystem::exists(o.state);
  ReferenceChute ref = build_reference_chute(box_sys, opt, per_box, o.seed, !cached);
  double warm_seconds = 0.0, start_time = 0.0;
  long warm_steps = 0;
  if (cached) {
    // A state saved by an earlier run of the same workload: flowed already.
    start_time = load_particle_state(box_sys.particles, o.state);
  }
  opt.threads = o.threads;
  opt.skin = o.skin;
  opt.warn = [](const std::string&) {};  // dt = 1e-5 s is the workload's definition
  const double box_length_x = box_sys.domain.length(0);
  Simulation box(std::move(box_sys), opt);
  if (!cached) {
    box.setup();
    const auto w0 = std::chrono::steady_clock::now();
    warm_steps = std::lround(o.warmup_time / box.dt());
    box.run(warm_steps);
    warm_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    start_time = box.time();
    if (!o.state.empty()) save_particle_state(box.particles(), start_time, o.state);
  }
  std::unique_ptr<Simulation> tiled;
  Simulation* sim = &box;
  if (copies > 1) {
    System tiled_sys;
    EngineOptions tiled_opt;
    build_reference_chute(tiled_sys, tiled_opt, per_box * copies, o.seed, false);
    const Particles& b = box.particles();
    tiled_sys.particles.reserve(b.n_owned * static_cast<std::size_t>(copies));
    for (std::size_t i = 0; i < b.n_owned; ++i) {
      tiled_sys.particles.add(b.id[i], b.species[i], b.radius[i], b.mass[i], b.pos[i], b.vel[i], b.omega[i],
                              b.motion[i]);
    }
    replicate_along_x(tiled_sys.particles, box_length_x, copies);
    tiled_opt.threads = o.threads;
    tiled_opt.skin = o.skin;
    tiled_opt.warn = opt.warn;
    tiled = std::make_unique<Simulation>(std::move(tiled_sys), std::move(tiled_opt));
    tiled->setup();
    box = Simulation{};  // the box's memory is not the tiled system's
    sim = tiled.get();
  } else if (cached) {
    box.setup();
  }
  ref.info.rough = ref.info.flowing = 0;
  for (std::size_t i = 0; i < sim->particles().n_owned; ++i) {
    ++(sim->particles().is_free(i) ? ref.info.flowing : ref.info.rough);
  }
  if (!o.lammps_dir.empty()) write_lammps_workload(*sim, ref.info.rough_species, o.lammps_dir, o.steps, o.skin);

  sim->set_profile(o.profile);
  sim->reset_profile();
  const std::int64_t rebuilds0 = sim->rebuild_count();
  const auto t0 = std::chrono::steady_clock::now();
  sim->run(o.steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double flowing = static_cast<double>(ref.info.flowing);
  const double rate = flowing * static_cast<double>(o.steps) / seconds;
  const double all = static_cast<double>(sim->particles().n_owned);
  const long rss = peak_rss_bytes();
  const std::size_t engine = sim->memory_bytes();
  // Work per particle of the pair loop: list entries scanned and contacts evaluated (final state).
  const double entries = static_cast<double>(sim->neighbor_list().size());
  const double touching = static_cast<double>(sim->contact_count());
  nlohmann::json out = {{"particles", ref.info.flowing},
                        {"fixed_particles", ref.info.rough},
                        {"copies", copies},
                        {"steps", o.steps},
                        {"threads", o.threads},
                        {"seconds", seconds},
                        {"particle_steps_per_second", rate},
                        {"ns_per_particle_step", 1e9 / rate},
                        {"peak_rss_bytes", rss},
                        {"peak_rss_bytes_per_particle", static_cast<double>(rss) / all},
                        {"engine_bytes", engine},
                        {"engine_bytes_per_particle", static_cast<double>(engine) / all},
                        {"rebuilds", sim->rebuild_count() - rebuilds0},
                        {"mean_fall_velocity", mean_fall_velocity(*sim)},
                        {"solids_fraction", ref.info.solids_fraction},
                        {"warmup_simulated_seconds", static_cast<double>(warm_steps) * opt.dt},
                        {"flowed_time_at_start", start_time},
                        {"warmup_wall_seconds", warm_seconds},
                        {"skin", sim->interaction_skin()},
                        {"list_entries_per_particle", entries / all},
                        {"contacts_per_particle", touching / all},
                        {"projected_thesis_chute_hours", 8080.0 * 1e8 / rate / 3600.0}};
  if (o.profile) out["profile"] = profile_json(sim->step_profile());
  if (o.json) {
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << "chute workload: " << ref.info.flowing << " flowing (+" << ref.info.rough << " fixed), " << o.threads
              << " thread(s): " << rate << " particle-steps/s, " << sim->rebuild_count() - rebuilds0 << " rebuilds in "
              << o.steps << " steps, mean fall velocity " << mean_fall_velocity(*sim)
              << " m/s; projected thesis chute (8080 particles, 1000 s): " << 8080.0 * 1e8 / rate / 3600.0 << " h\n";
    if (o.profile) print_profile(sim->step_profile(), std::cout);
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  CLI::App* cmd = bench->add_subcommand("chute", "The reference chute workload (shared/bench/WORKLOAD.md)");
  cmd->add_option("--particles", o->particles,
                  "Flowing particles (8080 = the thesis box; from 16160 on the warmed-up box is tiled along x)");
  cmd->add_option("--steps", o->steps, "Timed steps");
  cmd->add_option("--threads", o->threads, "OpenMP threads");
  cmd->add_option("--warmup-time", o->warmup_time, "Simulated seconds of flow before timing (default 0.4)");
  cmd->add_option("--skin", o->skin, "Neighbour skin, m (default 4e-4)");
  cmd->add_option("--seed", o->seed, "Random seed of the placement");
  cmd->add_option("--write-lammps", o->lammps_dir, "Also write the warmed-up state and a LAMMPS input here");
  cmd->add_option("--state", o->state,
                  "Cache of the warmed-up state (of the thesis box when tiling): loaded if the file exists (no "
                  "warm-up), else written");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--profile", o->profile,
                "Also report where each step's time goes: per phase and thread, work and barrier wait (microseconds "
                "per step), and the rebuild's parts");
  cmd->callback([o, &action] { action = [o] { return run_bench(*o); }; });
}

}  // namespace demix::app
