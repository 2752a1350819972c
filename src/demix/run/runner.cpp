#include "demix/run/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "demix/contact/presets.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"
#include "demix/io/checkpoint.hpp"
#include "demix/io/lammps_dump_writer.hpp"
#include "demix/io/phases.hpp"
#include "demix/io/snapshot_writer.hpp"
#include "demix/io/thermo_log.hpp"
#include "demix/run/health.hpp"
#include "demix/scenario/chute.hpp"
#include "demix/scenario/filling.hpp"
#include "demix/scenario/split_bottom.hpp"

namespace demix {

namespace fs = std::filesystem;

SpeciesRoles run_species_roles(const RunConfig& c, const Simulation& sim) {
  const int n = sim.model().n_species();
  SpeciesRoles roles = species_roles(sim.particles(), n);
  if (sim.particles().n_owned == 0) {
    // The scenario builders append their prescribed species to the mixture's.
    const int n_mix = c.mixture.diameters.empty() ? make_preset(c.preset).model.n_species()
                                                  : static_cast<int>(c.mixture.diameters.size());
    roles.free.assign(static_cast<std::size_t>(n), 0);
    roles.prescribed.assign(static_cast<std::size_t>(n), 0);
    for (int s = 0; s < n; ++s) (s < n_mix ? roles.free : roles.prescribed)[static_cast<std::size_t>(s)] = 1;
  }
  return roles;
}

std::string check_run_time_step(const RunConfig& c, const Simulation& sim) {
  const SpeciesRoles roles = run_species_roles(c, sim);
  const bool from_file = c.impact_speed_basis.starts_with("[run]");
  const std::string why = fmt::format(" (impact speed {:.3g} m/s: {}{})", c.expected_impact_speed, c.impact_speed_basis,
                                      from_file ? "" : "; [run] expected_impact_speed sets it");
  try {
    const std::string w = check_time_step(sim.model(), c.dt, c.expected_impact_speed, c.warn_steps, c.min_steps, roles);
    return w.empty() ? w : w + why;
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}{}", c.file, e.what(), why));
  }
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---- signals: SIGINT/SIGTERM ask the run to checkpoint and stop at the end of the current step ----

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) { g_signal = sig; }

class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// ---- measurements and health ----

constexpr const char* kThermoHeader =
    "time,step,kinetic_energy,rotational_energy,mean_vx,mean_vy,mean_vz,contacts,max_overlap,"
    "max_overlap_over_radius,rebuilds,particle_steps_per_second";

std::vector<std::string> species_names(const Simulation& sim) {
  std::vector<std::string> names;
  for (const auto& s : sim.model().species) names.push_back(s.name);
  return names;
}

/// Checkpoint files DIR/checkpoints/step-NNNNNNNNNNNN.h5, newest first.
std::vector<fs::path> checkpoints_newest_first(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir / "checkpoints")) return out;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("step-") && name.ends_with(".h5")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return a.filename() > b.filename(); });
  return out;
}

// ---- one run (new or resumed): the step loop, its outputs and its checkpoints ----

/// Phases of a run: a split-bottom fill settles with the motions at rest, then it is sheared for
/// `duration`; a chute is sheared (flows) from the start.
enum class Phase : std::int64_t { settling = 0, shearing = 1 };

class RunSession {
 public:
  RunSession(RunConfig c, RunOptions o) : c_(std::move(c)), o_(std::move(o)), dir_(o_.out_dir) {}

  /// A new run: everything that can be refused is checked before the run directory exists.
  void start_new() {
    System sys;
    EngineOptions opt;
    build_system(c_, sys, opt);
    opt.warn = warning_sink();
    opt.max_overlap_fraction = o_.max_overlap_fraction;  // checked by the engine at every step
    // The time-step rule is checked here, with the origin of the impact speed in its messages:
    // the engine's own check (in setup) is switched off.
    opt.warn_steps_per_contact = opt.min_steps_per_contact = 0.0;
    sim_ = Simulation(std::move(sys), std::move(opt));
    const std::string w = check_run_time_step(c_, sim_);
    if (!w.empty()) warning_sink()(w);
    sim_.record_contact_forces(c_.output.contacts);  // the first frame's (set-up)
    sim_.setup();
    if (fs::exists(dir_) && !fs::is_empty(dir_)) {
      throw InputError(fmt::format("run directory '{}' exists and is not empty; choose another --out", dir_.string()));
    }
    fs::create_directories(dir_ / "checkpoints");
    write_file_atomically(dir_ / "config.toml", resolved_toml(c_));
    snaps_.emplace(dir_.string(), species_names(sim_));
    if (c_.output.lammps_dump) dump_.emplace(dir_.string(), sim_.domain());
    thermo_.emplace((dir_ / "thermo.csv").string(), kThermoHeader);
    derive_intervals();
    announce("run");
    phase_ = c_.has_filling() ? Phase::settling : Phase::shearing;
    phase_start_ = 0;
    record_phases();
    check_health(sim_, write_row(), o_.max_overlap_fraction);
    write_frame();
    if (phase_ == Phase::settling) begin_settling(sim_.time(), sim_.step_count());
  }

  /// A resumed run: the newest checkpoint that reads back (older ones when it is damaged).
  void start_resumed(double duration) {
    const fs::path cfg = dir_ / "config.toml";
    if (!fs::exists(cfg)) {
      throw InputError(
          fmt::format("'{}' is not a run directory (no config.toml); give the --out of a demix run", dir_.string()));
    }
    c_ = load_run_config(cfg.string());
    if (duration > 0.0) c_.duration = duration;
    const std::vector<fs::path> candidates = checkpoints_newest_first(dir_);
    std::string why;
    std::vector<fs::path> unreadable;
    for (const fs::path& path : candidates) {
      RunConfig dry = c_;
      dry.without_particles();
      System sys;
      EngineOptions opt;
      build_system(dry, sys, opt);
      sys.particles = Particles{};           // the checkpoint's rows replace them
      opt.warn = [](const std::string&) {};  // said when the run started
      opt.max_overlap_fraction = o_.max_overlap_fraction;
      Simulation sim(std::move(sys), std::move(opt));
      try {
        meta_ = read_checkpoint(sim, path.string());
      } catch (const InputError& e) {
        why += fmt::format("\n  {}", e.what());
        if (!o_.quiet) std::fprintf(stderr, "demix resume: skipping %s: %s\n", path.c_str(), e.what());
        unreadable.push_back(path);
        continue;
      }
      sim_ = std::move(sim);
      checkpoint_path_ = path;
      break;
    }
    if (!checkpoint_path_.empty()) {
      // Newer checkpoints that do not read back are set aside (kept for inspection, out of the
      // rotation), so that the run's new checkpoints never rotate out the good one it resumed from.
      for (const fs::path& bad : unreadable) {
        std::error_code ec;
        fs::rename(bad, bad.string() + ".damaged", ec);
        if (!ec && !o_.quiet) std::fprintf(stderr, "demix resume: kept %s.damaged aside\n", bad.c_str());
      }
    }
    if (checkpoint_path_.empty()) {
      throw InputError(fmt::format("{}: no valid checkpoint to resume from{}; start the run again with demix run",
                                   (dir_ / "checkpoints").string(), why.empty() ? " (there are none)" : why));
    }
    sim_.set_warning_sink(warning_sink());
    sim_.record_contact_forces(c_.output.contacts);
    // Outputs after the checkpoint are dropped; the run writes them again, identically.
    auto count = [&](const char* key) {
      const auto it = meta_.ints.find(key);
      if (it == meta_.ints.end()) {
        throw InputError(fmt::format("{}: not a run checkpoint (run/{} missing)", checkpoint_path_.string(), key));
      }
      return it->second;
    };
    phase_ = static_cast<Phase>(count("phase"));
    phase_start_ = count("phase_start_step");
    last_row_step_ = count("last_row_step");
    snaps_.emplace(SnapshotWriter::resume(dir_.string(), species_names(sim_),
                                          static_cast<int>(count("snapshot_segments")),
                                          static_cast<int>(count("snapshot_frames"))));
    if (c_.output.lammps_dump) {
      dump_.emplace(LammpsDumpWriter::resume(dir_.string(), sim_.domain(), static_cast<int>(count("dump_segments"))));
    }
    thermo_.emplace(ThermoLog::resume((dir_ / "thermo.csv").string(), kThermoHeader, count("thermo_rows")));
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().extension() == ".tmp") fs::remove(e.path());
    }
    if (duration > 0.0) write_file_atomically(cfg, resolved_toml(c_));
    derive_intervals();
    if (phase_ == Phase::settling) {
      begin_settling(meta_.reals.at("settle_start_time"), count("settle_start_step"));
    } else if (c_.has_filling()) {
      // The motions of a settled fill run from the settle time on.
      Settler s(c_.settle, 0.0, 0, c_.dt);
      s.hold(sim_);
      s.release(sim_, meta_.reals.at("settle_time"));
      settle_time_ = meta_.reals.at("settle_time");
      const auto ke = meta_.reals.find("settle_kinetic_energy");  // absent in checkpoints of older runs
      settle_kinetic_energy_ = ke == meta_.reals.end() ? std::numeric_limits<double>::quiet_NaN() : ke->second;
    }
    // The record as of the checkpoint: a run that went on past it (and settled, say) is rolled
    // back with its other outputs, and writes the same record again when it gets there.
    record_phases();
    if (phase_ == Phase::shearing && sim_.step_count() - phase_start_ > total_) {
      throw InputError(fmt::format("{}: the run is already past the duration {} s (t = {} s); give a longer --duration",
                                   dir_.string(), c_.duration, sim_.time()));
    }
    announce("resume");
    if (!o_.quiet) {
      std::fprintf(stderr, "demix resume: from %s (t = %.6g s, step %lld)\n", checkpoint_path_.filename().c_str(),
                   sim_.time(), static_cast<long long>(sim_.step_count()));
    }
  }

  int loop() {
    const StopSignals signals;
    start_ = last_print_ = last_checkpoint_ = last_thermo_publish_ = last_row_ = Clock::now();
    start_step_ = sim_.step_count();
    try {
      while (!(phase_ == Phase::shearing && sheared_steps() >= total_)) {
        if (g_signal != 0) {
          const int sig = g_signal;
          checkpoint();
          if (!o_.quiet) {
            std::fprintf(stderr,
                         "\ndemix: stopped by %s at t = %.6g s; checkpoint written; continue with: demix "
                         "resume %s\n",
                         sig == SIGINT ? "SIGINT" : "SIGTERM", sim_.time(), dir_.c_str());
          }
          return 128 + sig;
        }
        if (o_.stop_at_step >= 0 && sim_.step_count() >= o_.stop_at_step) {
          checkpoint();
          if (!o_.quiet) {
            std::fprintf(stderr, "\ndemix: stopped at step %lld as asked; continue with: demix resume %s\n",
                         static_cast<long long>(sim_.step_count()), dir_.c_str());
          }
          return kRunStopped;
        }
        // Contacts written with a frame carry the forces their step applied (recorded by the
        // engine); a settled fill's frame may come at any settling step.
        sim_.record_contact_forces(c_.output.contacts && (phase_ == Phase::settling || next_step_writes_frame()));
        sim_.step();
        if (phase_ == Phase::settling) {
          after_settling_step();
        } else {
          after_shearing_step();
        }
        if (checkpoint_every_ > 0 && sim_.step_count() % checkpoint_every_ == 0) {
          checkpoint();
        } else if (c_.output.checkpoint_wall_interval > 0 &&
                   seconds_since(last_checkpoint_) > c_.output.checkpoint_wall_interval) {
          checkpoint();
        } else if (seconds_since(last_thermo_publish_) > 30.0) {
          thermo_->publish();  // thermo.csv may run ahead of the checkpoints: a resume trims it
          last_thermo_publish_ = Clock::now();
        }
      }
    } catch (const SimulationError&) {
      write_frame();  // the diagnostic frame
      snaps_->publish();
      if (dump_) dump_->publish();
      thermo_->publish();
      throw;
    }
    checkpoint();  // the final state: `demix resume DIR --duration T` extends the run from it
    if (!o_.quiet && isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
    return 0;
  }

 private:
  /// The engine's warnings, on stderr unless quiet.
  std::function<void(const std::string&)> warning_sink() const {
    return [quiet = o_.quiet](const std::string& msg) {
      if (!quiet) std::fprintf(stderr, "demix: %s\n", msg.c_str());
    };
  }

  void derive_intervals() {
    total_ = std::lround(c_.duration / c_.dt);
    thermo_every_ = std::max(1L, std::lround(c_.output.thermo_interval / c_.dt));
    snap_every_ = c_.output.snapshot_interval > 0 ? std::max(1L, std::lround(c_.output.snapshot_interval / c_.dt)) : 0;
    checkpoint_every_ =
        c_.output.checkpoint_interval > 0 ? std::max(1L, std::lround(c_.output.checkpoint_interval / c_.dt)) : 0;
    flowing_ = 0;
    for (std::size_t i = 0; i < sim_.particles().n_owned; ++i) flowing_ += sim_.particles().is_free(i);
    tty_ = isatty(STDERR_FILENO);
  }

  void announce(const char* verb) {
    if (o_.quiet) return;
    std::fprintf(stderr, "demix %s: %s scenario, %zu particles (%zu flowing), %ld steps of %g s, %d thread(s)\n", verb,
                 std::string(c_.scenario_name()).c_str(), sim_.particles().n_owned, flowing_, total_, c_.dt,
                 sim_.thread_count());
  }

  std::int64_t sheared_steps() const { return sim_.step_count() - phase_start_; }

  /// Whether the frame condition of after_shearing_step() holds after the next step.
  bool next_step_writes_frame() const {
    const std::int64_t s = sheared_steps() + 1;
    return (snap_every_ > 0 && s % snap_every_ == 0) || s == total_;
  }

  void begin_settling(double start_time, std::int64_t start_step) {
    settler_.emplace(c_.settle, start_time, start_step, c_.dt);
    settler_->hold(sim_);
  }

  Thermo write_row() {
    const Thermo th = measure(sim_);
    const double secs = seconds_since(last_row_);
    const std::int64_t steps = sim_.step_count() - last_row_step_;
    const double rate = secs > 0 && steps > 0 ? static_cast<double>(flowing_) * static_cast<double>(steps) / secs : 0.0;
    thermo_->add(fmt::format("{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{:.17g},{},{:.6g}",
                             sim_.time(), sim_.step_count(), th.kinetic, th.rotational, th.mean_velocity.x,
                             th.mean_velocity.y, th.mean_velocity.z, th.contacts, th.max_overlap, th.max_overlap_rel,
                             sim_.rebuild_count(), rate));
    last_row_ = Clock::now();
    last_row_step_ = sim_.step_count();
    return th;
  }

  void after_settling_step() {
    if (!settler_->due(sim_)) return;
    SettleResult r;
    const bool done = settler_->settled(sim_, r);
    // A thermo row at the first test in each thermo interval (counted from the settle start).
    const std::int64_t n = sim_.step_count() - settler_->start_step();
    if (done || n / thermo_every_ != (n - settler_->check_steps()) / thermo_every_) {
      check_health(sim_, write_row(), o_.max_overlap_fraction);
    }
    if (!done) {
      if (!o_.quiet && seconds_since(last_print_) > (tty_ ? 0.5 : 10.0)) {
        std::fprintf(stderr, "%ssettling: t = %.4f s  kinetic energy %.3g J per particle (criterion %.3g)%s",
                     tty_ ? "\r" : "", sim_.time(), r.kinetic_energy_per_particle, c_.settle.kinetic_energy,
                     tty_ ? "   " : "\n");
        last_print_ = Clock::now();
      }
      return;
    }
    write_frame();
    settler_->release(sim_, r.time);
    settle_time_ = r.time;
    settle_kinetic_energy_ = r.kinetic_energy_per_particle;
    settler_.reset();
    phase_ = Phase::shearing;
    phase_start_ = sim_.step_count();
    record_phases();
    if (!o_.quiet) {
      std::fprintf(stderr,
                   "%sdemix run: fill settled at t = %.4g s (%lld steps, kinetic energy %.3g J per particle); "
                   "boundary motion starts\n",
                   tty_ ? "\n" : "", r.time, static_cast<long long>(r.steps), r.kinetic_energy_per_particle);
    }
    start_ = last_print_ = Clock::now();  // progress and ETA of the sheared run
    start_step_ = sim_.step_count();
  }

  void after_shearing_step() {
    const std::int64_t s = sheared_steps();
    if (s % thermo_every_ == 0 || s == total_) check_health(sim_, write_row(), o_.max_overlap_fraction);
    if ((snap_every_ > 0 && s % snap_every_ == 0) || s == total_) write_frame();
    const double since_print = seconds_since(last_print_);
    if (!o_.quiet && (since_print > (tty_ ? 0.5 : 10.0) || s == total_)) {
      const double elapsed = seconds_since(start_);
      const std::int64_t done_here = sim_.step_count() - start_step_;
      const double frac = static_cast<double>(s) / static_cast<double>(std::max<std::int64_t>(1, total_));
      const double rate = elapsed > 0 ? static_cast<double>(done_here) / elapsed : 0.0;  // steps/s
      const double eta = rate > 0 ? static_cast<double>(total_ - s) / rate : 0.0;
      std::fprintf(stderr, "%st = %.4f s  %5.1f %%  ETA %.0f s  %.3g particle-steps/s%s", tty_ ? "\r" : "", sim_.time(),
                   100 * frac, eta, rate * static_cast<double>(flowing_), tty_ ? "   " : "\n");
      last_print_ = Clock::now();
    }
  }

  /// DIR/phases.json from the current phase: the pour at t = 0 (split-bottom cells), the settle
  /// time, and the shear start (the settle time; a chute's flow starts at t = 0).
  void record_phases() const {
    RunPhases p;
    p.scenario = c_.scenario_name();
    p.phase = phase_ == Phase::settling ? "settling" : "shearing";
    if (c_.has_filling()) p.fill = PhaseMark{0.0, 0};
    if (phase_ == Phase::shearing) {
      const double start = c_.has_filling() ? settle_time_ : 0.0;
      if (c_.has_filling()) p.settled = PhaseMark{start, phase_start_};
      p.settle_kinetic_energy = settle_kinetic_energy_;
      p.shear = PhaseMark{start, phase_start_};
    }
    write_phases(dir_.string(), p);
  }

  /// Publishes the outputs, then writes the checkpoint that matches them; keeps the newest few.
  void write_frame() {
    snaps_->write(sim_, c_.output.contacts);
    if (dump_) dump_->write(sim_.particles(), sim_.step_count());
  }

  void checkpoint() {
    snaps_->publish();
    if (dump_) dump_->publish();
    thermo_->publish();
    CheckpointMeta meta;
    meta.ints = {{"phase", static_cast<std::int64_t>(phase_)},
                 {"phase_start_step", phase_start_},
                 {"last_row_step", last_row_step_},
                 {"snapshot_segments", snaps_->segments()},
                 {"snapshot_frames", snaps_->frames()},
                 {"dump_segments", dump_ ? dump_->segments() : 0},
                 {"thermo_rows", thermo_->rows()},
                 {"settle_start_step", settler_ ? settler_->start_step() : 0}};
    meta.reals = {{"settle_start_time", settler_ ? settler_->start_time() : 0.0},
                  {"settle_time", settle_time_},
                  {"settle_kinetic_energy", settle_kinetic_energy_}};
    const fs::path path = dir_ / "checkpoints" / fmt::format("step-{:012d}.h5", sim_.step_count());
    write_checkpoint(sim_, path.string(), meta);
    const std::vector<fs::path> all = checkpoints_newest_first(dir_);
    for (std::size_t k = static_cast<std::size_t>(c_.output.keep_checkpoints); k < all.size(); ++k) fs::remove(all[k]);
    last_checkpoint_ = last_thermo_publish_ = Clock::now();
  }

  RunConfig c_;
  RunOptions o_;
  fs::path dir_;
  Simulation sim_;
  std::optional<SnapshotWriter> snaps_;
  std::optional<LammpsDumpWriter> dump_;
  std::optional<ThermoLog> thermo_;
  std::optional<Settler> settler_;
  CheckpointMeta meta_;
  fs::path checkpoint_path_;
  Phase phase_ = Phase::shearing;
  std::int64_t phase_start_ = 0, last_row_step_ = 0, start_step_ = 0;
  double settle_time_ = 0.0;
  double settle_kinetic_energy_ = std::numeric_limits<double>::quiet_NaN();
  long total_ = 0, thermo_every_ = 1, snap_every_ = 0, checkpoint_every_ = 0;
  std::size_t flowing_ = 0;
  bool tty_ = false;
  Clock::time_point start_, last_print_, last_checkpoint_, last_thermo_publish_, last_row_;
};

}  // namespace

int execute_run(const RunConfig& c, const RunOptions& o) {
  RunSession run(c, o);
  run.start_new();
  return run.loop();
}

int resume_run(const RunOptions& o, double duration) {
  RunSession run(RunConfig{}, o);
  run.start_resumed(duration);
  return run.loop();
}

}  // namespace demix
