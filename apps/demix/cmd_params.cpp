// `demix params --preset NAME --json`: the pair parameters of a preset, with the restitution each
// pair really produces (measured by a head-on collision in the engine, not echoed).
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "demix/contact/collision.hpp"
#include "demix/contact/presets.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/core/json.hpp"

namespace demix::app {

namespace {

struct ParamsOptions {
  std::string preset;
  bool json = false;
  bool clamp = false;
};

nlohmann::json pair_json(const ContactModel& m, int a, int b) {
  const PairEntry& e = m.pair_entry(a, b);
  const PairParams p = e.at_mass(e.m_eff);
  CollisionSetup c;
  c.species_1 = a;
  c.species_2 = b;
  c.radius_1 = m.species[static_cast<std::size_t>(a)].mean_radius();
  c.radius_2 = m.species[static_cast<std::size_t>(b)].mean_radius();
  c.speed = 0.1;
  c.steps_per_contact = 1000;
  const CollisionResult r = simulate_collision(m, c);
  return {{"species", {m.species[static_cast<std::size_t>(a)].name, m.species[static_cast<std::size_t>(b)].name}},
          {"diameter", {2 * c.radius_1, 2 * c.radius_2}},
          {"kn", p.kn},
          {"kt", p.kt},
          {"eta_n", p.eta_n},
          {"eta_t", p.eta_t},
          {"mu", p.mu},
          {"alpha", e.alpha_n},
          {"alpha_t", e.alpha_t},
          {"m_eff", e.m_eff},
          {"r_eff", e.r_eff},
          {"restitution", r.restitution},
          {"contact_time_at_0.1_m_per_s", r.contact_time}};
}

int run_params(const ParamsOptions& o) {
  Preset preset = make_preset(o.preset, o.clamp);
  const ContactModel& m = preset.model;
  nlohmann::json pairs = nlohmann::json::array();
  for (int a = 0; a < m.n_species(); ++a) pairs.push_back(pair_json(m, a, a));
  for (int a = 0; a < m.n_species(); ++a) {
    for (int b = a + 1; b < m.n_species(); ++b) pairs.push_back(pair_json(m, a, b));
  }
  nlohmann::json walls = nlohmann::json::array();
  for (int a = 0; a < m.n_species(); ++a) {
    const PairEntry& e = m.wall_entry(a, preset.wall_material);
    const PairParams p = e.at_mass(e.m_eff);
    CollisionSetup c;
    c.species_1 = a;
    c.radius_1 = m.species[static_cast<std::size_t>(a)].mean_radius();
    c.wall = true;
    c.wall_material = preset.wall_material;
    c.steps_per_contact = 1000;
    const CollisionResult r = simulate_collision(m, c);
    walls.push_back({{"species", m.species[static_cast<std::size_t>(a)].name},
                     {"wall_material", m.materials[static_cast<std::size_t>(preset.wall_material)].name},
                     {"kn", p.kn},
                     {"kt", p.kt},
                     {"eta_n", p.eta_n},
                     {"eta_t", p.eta_t},
                     {"mu", p.mu},
                     {"alpha", e.alpha_n},
                     {"restitution", r.restitution}});
  }
  // The shortest contact the size distribution can produce (radii at the ends of the ±p range)
  // at the run file's default impact speed, and how the preset's time step resolves it.
  const double v = 0.5;
  const ContactCase sc = shortest_contact_case(m, v);
  const nlohmann::json radius_b = number_or_null(sc.radius_b);
  const nlohmann::json shortest = {{"contact", sc.describe(m)},
                                   {"radii", {sc.radius_a, radius_b}},
                                   {"impact_speed", v},
                                   {"duration", sc.duration},
                                   {"steps_at_time_step", sc.duration / preset.time_step}};
  const nlohmann::json out = {{"preset", preset.name},
                              {"description", preset.description},
                              {"law", "hertz_mindlin_tsuji"},
                              {"clamp_normal", m.clamp_normal},
                              {"time_step", preset.time_step},
                              {"pairs", pairs},
                              {"walls", walls},
                              {"shortest_contact", shortest}};
  if (o.json) {
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << "preset " << preset.name << ": " << preset.description << '\n';
    for (const auto& p : pairs) {
      std::cout << "  " << p["species"][0].get<std::string>() << "-" << p["species"][1].get<std::string>()
                << ": kn=" << p["kn"] << " kt=" << p["kt"] << " eta_n=" << p["eta_n"] << " eta_t=" << p["eta_t"]
                << " mu=" << p["mu"] << " alpha=" << p["alpha"] << " e=" << p["restitution"] << '\n';
    }
    std::cout << "  shortest contact: " << sc.describe(m) << ", " << sc.duration << " s at " << v
              << " m/s = " << sc.duration / preset.time_step << " steps of " << preset.time_step << " s\n";
  }
  return 0;
}

}  // namespace

void add_params_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* cmd = app.add_subcommand("params", "Pair parameters of a contact preset (SI units)");
  cmd->add_option("--preset", o->preset, "glass-hard, glass-soft, thesis-hard or thesis-soft")->required();
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--clamp-normal", o->clamp, "Never-attractive normal force (alpha solved for it)");
  cmd->callback([o, &action] { action = [o] { return run_params(*o); }; });
}

}  // namespace demix::app
