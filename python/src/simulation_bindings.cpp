// demix.Simulation(config): the engine of `demix run` built from a run file (path, TOML text or
// a dict turned into TOML by the Python side), stepped from Python. It is set up exactly as
// `demix run` sets it up (the same system, options and time-step check; a split-bottom fill
// settles with the motions held and releases them at the settle time), so that n steps here
// equal n steps of the run bit for bit. No files are written.
#include <algorithm>
#include <numeric>
#include <optional>

#include "bindings.hpp"
#include "convert.hpp"
#include "demix/io/run_config.hpp"
#include "demix/run/health.hpp"
#include "demix/run/runner.hpp"
#include "demix/scenario/filling.hpp"

namespace demix::python {

namespace {

/// What `demix run` does to the options before setting up (RunSession::start_new).
Simulation set_up_as_run(const RunConfig& c, std::string& warning) {
  System sys;
  EngineOptions opt;
  build_system(c, sys, opt);
  opt.warn = [](const std::string& msg) { py::module_::import("warnings").attr("warn")(msg); };
  opt.max_overlap_fraction = RunOptions{}.max_overlap_fraction;
  opt.warn_steps_per_contact = opt.min_steps_per_contact = 0.0;
  Simulation sim(std::move(sys), std::move(opt));
  warning = check_run_time_step(c, sim);
  sim.record_contact_forces(c.output.contacts);
  sim.setup();
  return sim;
}

}  // namespace

class PySimulation {
 public:
  PySimulation(const std::string& config, bool is_text, const std::string& name)
      : c_(is_text ? parse_run_config(config, name) : load_run_config(config)) {
    std::string warning;
    sim_ = set_up_as_run(c_, warning);
    if (!warning.empty()) py::module_::import("warnings").attr("warn")(warning);
    if (c_.has_filling()) {
      settler_.emplace(c_.settle, sim_.time(), sim_.step_count(), c_.dt);
      settler_->hold(sim_);
    }
  }

  /// Advances n steps (a fill being settled releases its motions when settled, as the run does).
  void step(long n) {
    if (n < 0) throw InputError("step(" + std::to_string(n) + "): the number of steps must be >= 0");
    for (long k = 0; k < n; ++k) {
      sim_.step();
      if (settler_ && settler_->due(sim_)) {
        SettleResult r;
        if (settler_->settled(sim_, r)) {
          settler_->release(sim_, r.time);
          settle_time_ = r.time;
          shear_start_step_ = sim_.step_count();
          settler_.reset();
        }
      }
      if ((k & 1023) == 1023 && PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    check_health(sim_, measure(sim_), RunOptions{}.max_overlap_fraction);
  }

  /// Steps until the configured duration of shearing has passed (the run's end).
  void run_to_end() {
    while (settler_) step(1);
    const long total = std::lround(c_.duration / c_.dt);
    step(static_cast<long>(std::max<std::int64_t>(0, shear_start_step_ + total - sim_.step_count())));
  }

  [[nodiscard]] double time() const { return sim_.time(); }
  [[nodiscard]] std::int64_t step_count() const { return sim_.step_count(); }
  [[nodiscard]] double dt() const { return sim_.dt(); }
  [[nodiscard]] std::string phase() const { return settler_ ? "settling" : "shearing"; }
  [[nodiscard]] double settle_time() const { return settle_time_; }
  [[nodiscard]] std::string resolved_config() const { return resolved_toml(c_); }

  /// The particles in id order: id, species, motion, radius, pos, vel, omega.
  [[nodiscard]] py::dict particles() const {
    const Particles& p = sim_.particles();
    const std::size_t n = p.n_owned;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    analysis::Frame f;
    f.time = sim_.time();
    f.step = sim_.step_count();
    for (std::size_t i : order) {
      f.id.push_back(p.id[i]);
      f.species.push_back(p.species[i]);
      f.motion.push_back(p.is_free(i) ? -1 : p.motion[i]);
      f.radius.push_back(p.radius[i]);
      f.pos.push_back(p.pos[i]);
      f.vel.push_back(p.vel[i]);
      f.omega.push_back(p.omega[i]);
    }
    return frame_dict(f);
  }

  [[nodiscard]] py::dict energies() const {
    py::dict e;
    e["kinetic"] = sim_.kinetic_energy();
    e["rotational"] = sim_.rotational_energy();
    e["gravitational"] = sim_.gravitational_energy();
    e["elastic"] = sim_.elastic_energy();
    return e;
  }

  [[nodiscard]] std::vector<std::string> species() const {
    std::vector<std::string> names;
    for (const auto& s : sim_.model().species) names.push_back(s.name);
    return names;
  }

 private:
  RunConfig c_;
  Simulation sim_;
  std::optional<Settler> settler_;
  double settle_time_ = 0.0;
  std::int64_t shear_start_step_ = 0;  ///< the step at which the shearing (the run's duration) began
};

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation", "The engine of `demix run`, stepped from Python")
      .def(py::init<const std::string&, bool, const std::string&>(), py::arg("config"), py::arg("is_text"),
           py::arg("name"))
      .def("step", &PySimulation::step, py::arg("n") = 1)
      .def("run_to_end", &PySimulation::run_to_end)
      .def("particles", &PySimulation::particles)
      .def("energies", &PySimulation::energies)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("step_count", &PySimulation::step_count)
      .def_property_readonly("dt", &PySimulation::dt)
      .def_property_readonly("phase", &PySimulation::phase)
      .def_property_readonly("settle_time", &PySimulation::settle_time)
      .def_property_readonly("species", &PySimulation::species)
      .def_property_readonly("resolved_config", &PySimulation::resolved_config);
}

}  // namespace demix::python
