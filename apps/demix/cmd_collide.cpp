// `demix collide`: one binary collision (or sphere–wall) simulated by the engine.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "demix/contact/collision.hpp"
#include "demix/contact/presets.hpp"
#include "demix/core/enum_names.hpp"
#include "demix/core/error.hpp"
#include "demix/io/run_config.hpp"

namespace demix::app {

namespace {

struct CollideOptions {
  std::string preset;
  double d1 = 0, d2 = 0, v = 0, angle = 0, dt = 0;
  bool wall = false, json = false, clamp = false, per_contact = false;
  std::string integrator = "verlet";
};

int run_collide(const CollideOptions& o) {
  Preset preset = make_preset(o.preset, o.clamp, o.per_contact);
  CollisionSetup c;
  c.species_1 = species_for_diameter(preset, o.d1);
  c.radius_1 = 0.5 * o.d1;
  c.wall = o.wall;
  if (!o.wall) {
    if (!(o.d2 > 0.0)) throw InputError("--d2 is required (> 0, metres) unless --wall is given");
    c.species_2 = species_for_diameter(preset, o.d2);
    c.radius_2 = 0.5 * o.d2;
  }
  c.wall_material = preset.wall_material;
  c.speed = o.v;
  c.angle_deg = o.angle;
  c.dt = o.dt;
  c.integrator = parse_name(kIntegratorNames, "--integrator", o.integrator);
  const CollisionResult r = simulate_collision(preset.model, c);
  nlohmann::json out = {{"restitution", r.restitution},
                        {"contact_time", r.contact_time},
                        {"max_overlap", r.max_overlap},
                        {"tangential_restitution", nullptr},
                        {"omega_after", r.omega_after},
                        {"tangential_velocity_change", r.tangential_velocity_change},
                        {"dt", r.dt},
                        {"steps_per_contact", r.contact_time / r.dt},
                        {"estimated_contact_time", r.estimated_contact_time}};
  if (r.tangential_restitution) out["tangential_restitution"] = *r.tangential_restitution;
  if (o.json) {
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << "restitution " << r.restitution << ", contact time " << r.contact_time << " s ("
              << r.contact_time / r.dt << " steps of " << r.dt << " s), max overlap " << r.max_overlap
              << " m, omega after " << r.omega_after << " rad/s\n";
  }
  return 0;
}

}  // namespace

void add_collide_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<CollideOptions>();
  CLI::App* cmd = app.add_subcommand("collide", "Simulate one binary collision with the engine");
  cmd->add_option("--preset", o->preset, "glass-hard, glass-soft, thesis-hard or thesis-soft")->required();
  cmd->add_option("--d1", o->d1, "Diameter of sphere 1, m")->required();
  cmd->add_option("--d2", o->d2, "Diameter of sphere 2, m (not with --wall)");
  cmd->add_option("--v", o->v, "Impact speed, m/s")->required();
  cmd->add_option("--angle", o->angle, "Angle of the impact velocity from the normal, degrees");
  cmd->add_flag("--wall", o->wall, "Sphere 1 against a flat wall of the preset's material");
  cmd->add_option("--integrator", o->integrator, "verlet (default) or rk4");
  cmd->add_option("--dt", o->dt, "Time step, s (default: 1/200 of the contact time)");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_flag("--clamp-normal", o->clamp, "Never-attractive normal force");
  cmd->add_flag("--per-contact", o->per_contact, "Parameters from the actual radii");
  cmd->callback([o, &action] { action = [o] { return run_collide(*o); }; });
}

}  // namespace demix::app
