#include "demix/io/run_config.hpp"

#include <fmt/format.h>
#include <sstream>

#include "demix/contact/presets.hpp"
#include "demix/core/error.hpp"
#include "demix/io/toml_reader.hpp"

namespace demix {

RunConfig load_run_config(const std::string& path) {
  const toml::table doc = parse_toml_file(path);
  TomlTable root(doc, path, "");
  RunConfig c;
  c.file = path;

  TomlTable run = root.table("run");
  c.scenario = run.string("scenario", c.scenario, {"chute"});
  c.duration = run.required_number("duration", 0.0, 1e6, "s");
  c.dt = run.number("dt", c.dt, 1e-12, 1e-2, "s");
  c.integrator = run.string("integrator", "verlet", {"verlet", "rk4"}) == "rk4" ? Integrator::rk4
                                                                               : Integrator::velocity_verlet;
  c.threads = static_cast<int>(run.integer("threads", 0, 0, 1024));
  c.seed = static_cast<std::uint64_t>(run.integer("seed", 1, 0, (1L << 62)));
  c.skin = run.number("skin", 0.0, 0.0, 1.0, "m");
  c.expected_impact_speed = run.number("expected_impact_speed", c.expected_impact_speed, 1e-6, 100.0, "m/s");
  c.warn_steps = run.number("warn_steps_per_contact", c.warn_steps, 0.0, 1e6, "steps");
  c.min_steps = run.number("min_steps_per_contact", c.min_steps, 0.0, 1e6, "steps");
  run.reject_unknown();

  TomlTable contact = root.table("contact");
  c.preset = contact.string("preset", c.preset, preset_names());
  c.clamp_normal = contact.boolean("clamp_normal", false);
  c.per_contact = contact.boolean("per_contact_radii", false);
  contact.reject_unknown();

  TomlTable mix = root.table("mixture");
  c.mixture.diameters = mix.numbers("diameters", {}, 1e-6, 1.0);
  c.mixture.mass_fractions = mix.numbers("mass_fractions", c.mixture.mass_fractions, 0.0, 1.0);
  c.mixture.polydispersity = mix.number("polydispersity", c.mixture.polydispersity, 0.0, 0.5, "fraction of the radius");
  const std::size_t n_species = c.mixture.diameters.empty() ? 2 : c.mixture.diameters.size();
  if (c.mixture.mass_fractions.size() != n_species) {
    mix.fail("mass_fractions", fmt::format("{} values for {} species; allowed: one fraction per species",
                                           c.mixture.mass_fractions.size(), n_species));
  }
  double sum = 0.0;
  for (double f : c.mixture.mass_fractions) sum += f;
  if (std::fabs(sum - 1.0) > 1e-9) {
    mix.fail("mass_fractions", fmt::format("fractions add up to {}; allowed: a sum of 1", sum));
  }
  if (c.preset.starts_with("thesis") && !c.mixture.diameters.empty()) {
    for (double d : c.mixture.diameters) {
      if (std::fabs(d - 2e-3) > 1e-12 && std::fabs(d - 3e-3) > 1e-12) {
        mix.fail("diameters", fmt::format("{} m is not a species of the published table '{}'; allowed: 0.002, 0.003",
                                          d, c.preset));
      }
    }
  }
  mix.reject_unknown();

  if (c.scenario == "chute") {
    TomlTable ch = root.table("chute");
    ChuteSpec& s = c.chute;
    s.depth_x = ch.number("depth", s.depth_x, 1e-4, 100.0, "m");
    s.width_y = ch.number("width", s.width_y, 1e-4, 100.0, "m");
    s.length_z = ch.number("length", s.length_z, 1e-4, 100.0, "m");
    s.solids_fraction = ch.number("solids_fraction", s.solids_fraction, 0.0, 0.62, "-");
    s.particle_count = ch.integer("particle_count", 0, 0, 100000000);
    s.rough_diameter = ch.number("rough_diameter", s.rough_diameter, 1e-6, 1.0, "m");
    s.rough_offset_min = ch.number("rough_offset_min", s.rough_offset_min, 0.0, 1.0, "m");
    s.rough_offset_max = ch.number("rough_offset_max", s.rough_offset_max, 0.0, 1.0, "m");
    s.rough_areal_density = ch.number("rough_areal_density", s.rough_areal_density, 0.0, 1e9, "1/m^2");
    s.initial_speed = ch.number("initial_speed", s.initial_speed, 0.0, 10.0, "m/s");
    s.gravity = ch.number("gravity", s.gravity, 0.0, 1e3, "m/s^2");
    if (s.rough_offset_min > s.rough_offset_max) {
      ch.fail("rough_offset_min", "must not exceed rough_offset_max");
    }
    if (s.particle_count == 0 && !(s.solids_fraction > 0.0)) {
      ch.fail("solids_fraction", "must be > 0 unless particle_count is given; allowed: 0 < f <= 0.62");
    }
    ch.reject_unknown();
    s.mass_fractions = c.mixture.mass_fractions;
    s.seed = c.seed;
  }

  TomlTable out = root.table("output");
  c.output.thermo_interval = out.number("thermo_interval", c.output.thermo_interval, 0.0, 1e6, "s");
  c.output.snapshot_interval = out.number("snapshot_interval", c.output.snapshot_interval, 0.0, 1e6, "s");
  c.output.contacts = out.boolean("contacts", false);
  out.reject_unknown();
  root.reject_unknown();
  return c;
}

std::string resolved_toml(const RunConfig& c) {
  toml::table t;
  toml::array diam, mf;
  for (double d : c.mixture.diameters) diam.push_back(d);
  for (double f : c.mixture.mass_fractions) mf.push_back(f);
  t.insert("run", toml::table{{"scenario", c.scenario},
                              {"duration", c.duration},
                              {"dt", c.dt},
                              {"integrator", c.integrator == Integrator::rk4 ? "rk4" : "verlet"},
                              {"threads", c.threads},
                              {"seed", static_cast<std::int64_t>(c.seed)},
                              {"skin", c.skin},
                              {"expected_impact_speed", c.expected_impact_speed},
                              {"warn_steps_per_contact", c.warn_steps},
                              {"min_steps_per_contact", c.min_steps}});
  t.insert("contact", toml::table{{"preset", c.preset}, {"clamp_normal", c.clamp_normal},
                                  {"per_contact_radii", c.per_contact}});
  toml::table mix{{"mass_fractions", mf}, {"polydispersity", c.mixture.polydispersity}};
  if (!diam.empty()) mix.insert("diameters", diam);
  t.insert("mixture", mix);
  if (c.scenario == "chute") {
    const ChuteSpec& s = c.chute;
    t.insert("chute", toml::table{{"depth", s.depth_x},
                                  {"width", s.width_y},
                                  {"length", s.length_z},
                                  {"solids_fraction", s.solids_fraction},
                                  {"particle_count", static_cast<std::int64_t>(s.particle_count)},
                                  {"rough_diameter", s.rough_diameter},
                                  {"rough_offset_min", s.rough_offset_min},
                                  {"rough_offset_max", s.rough_offset_max},
                                  {"rough_areal_density", s.rough_areal_density},
                                  {"initial_speed", s.initial_speed},
                                  {"gravity", s.gravity}});
  }
  t.insert("output", toml::table{{"thermo_interval", c.output.thermo_interval},
                                 {"snapshot_interval", c.output.snapshot_interval},
                                 {"contacts", c.output.contacts}});
  std::ostringstream os;
  os << "# Fully resolved configuration written by demix (every default filled in).\n" << t << '\n';
  return os.str();
}

}  // namespace demix
