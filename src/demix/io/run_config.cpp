#include "demix/io/run_config.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <variant>

#include "demix/contact/presets.hpp"
#include "demix/core/error.hpp"
#include "demix/io/toml_reader.hpp"

namespace demix {

namespace {

/// Keys of the fill shared by the three split-bottom tables.
void read_fill(TomlTable& t, FillSpec& f) {
  f.height = t.number("fill_height", f.height, 1e-4, 100.0, "m");
  f.solids_fraction = t.number("solids_fraction", f.solids_fraction, 0.05, 0.64, "-");
  f.particle_count = t.integer("particle_count", 0, 0, 100000000);
  f.gravity = t.number("gravity", f.gravity, 0.0, 1e3, "m/s^2");
}

void read_glued(TomlTable& t, GluedLayerSpec& g) {
  g.diameter_min = t.number("glued_diameter_min", g.diameter_min, 1e-6, 1.0, "m");
  g.diameter_max = t.number("glued_diameter_max", g.diameter_max, 1e-6, 1.0, "m");
  g.area_fraction = t.number("glued_area_fraction", g.area_fraction, 0.0, 0.8, "-");
  g.split_groove = t.boolean("glued_split_groove", g.split_groove);
  if (g.diameter_min > g.diameter_max) t.fail("glued_diameter_min", "must not exceed glued_diameter_max");
}

void write_fill(toml::table& t, const FillSpec& f, const GluedLayerSpec& g) {
  t.insert("fill_height", f.height);
  t.insert("solids_fraction", f.solids_fraction);
  t.insert("particle_count", static_cast<std::int64_t>(f.particle_count));
  t.insert("gravity", f.gravity);
  t.insert("glued_diameter_min", g.diameter_min);
  t.insert("glued_diameter_max", g.diameter_max);
  t.insert("glued_area_fraction", g.area_fraction);
  t.insert("glued_split_groove", g.split_groove);
}

/// The keys of each scenario's table ([chute], [parallel_split_bottom], …; docs/input.md).
void read_scenario(TomlTable& ch, ChuteSpec& s) {
  s.depth_x = ch.number("depth", s.depth_x, 1e-4, 100.0, "m");
  s.width_y = ch.number("width", s.width_y, 1e-4, 100.0, "m");
  s.length_z = ch.number("length", s.length_z, 1e-4, 100.0, "m");
  s.solids_fraction = ch.number("solids_fraction", s.solids_fraction, 0.0, 0.62, "-");
  s.fraction = parse_name(kChuteFractionNames, "[chute] fraction_convention",
                          ch.string("fraction_convention", std::string(name_of(kChuteFractionNames, s.fraction)),
                                    names_of(kChuteFractionNames)));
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
  if (s.particle_count == 0 && s.fraction == ChuteFraction::dissertation &&
      !(s.width_y > 2.0 * dissertation_fraction_rule().inset)) {
    ch.fail("width", fmt::format("{} m leaves no room for the slab that the dissertation's solids fraction "
                                 "refers to; allowed: width > {:.4g} m, or fraction_convention = \"free_slab\"",
                                 s.width_y, 2.0 * dissertation_fraction_rule().inset));
  }
}

void read_scenario(TomlTable& t, ParallelSplitBottomSpec& s) {
  s.length_x = t.number("length", s.length_x, 1e-4, 100.0, "m");
  s.width_y = t.number("width", s.width_y, 1e-4, 100.0, "m");
  s.speed = t.number("speed", s.speed, 0.0, 100.0, "m/s");
  read_fill(t, s.fill);
  read_glued(t, s.glued);
}

void read_scenario(TomlTable& t, CircularSplitBottomSpec& s) {
  s.r_inner = t.number("inner_radius", s.r_inner, 1e-4, 100.0, "m");
  s.r_outer = t.number("outer_radius", s.r_outer, 1e-4, 100.0, "m");
  s.r_split = t.number("split_radius", s.r_split, 1e-4, 100.0, "m");
  s.omega = t.number("omega", s.omega, -1e3, 1e3, "rad/s");
  s.sector_angle = t.number("sector_angle", s.sector_angle, 1e-6, std::numbers::pi, "rad");
  read_fill(t, s.fill);
  read_glued(t, s.glued);
  if (!(s.r_inner < s.r_split)) t.fail("split_radius", "must exceed inner_radius");
  if (!(s.r_split < s.r_outer)) t.fail("split_radius", "must be below outer_radius");
}

void read_scenario(TomlTable& t, ExperimentCellSpec& s) {
  s.r_outer = t.number("outer_radius", s.r_outer, 1e-4, 100.0, "m");
  s.r_split = t.number("split_radius", s.r_split, 1e-4, 100.0, "m");
  s.omega = t.number("omega", s.omega, -1e3, 1e3, "rad/s");
  read_fill(t, s.fill);
  read_glued(t, s.glued);
  if (!(s.r_split < s.r_outer)) t.fail("split_radius", "must be below outer_radius");
}

/// Each scenario's table in the resolved run file: every key of read_scenario.
toml::table scenario_table(const ChuteSpec& s) {
  return toml::table{{"depth", s.depth_x},
                     {"width", s.width_y},
                     {"length", s.length_z},
                     {"solids_fraction", s.solids_fraction},
                     {"fraction_convention", std::string(name_of(kChuteFractionNames, s.fraction))},
                     {"particle_count", static_cast<std::int64_t>(s.particle_count)},
                     {"rough_diameter", s.rough_diameter},
                     {"rough_offset_min", s.rough_offset_min},
                     {"rough_offset_max", s.rough_offset_max},
                     {"rough_areal_density", s.rough_areal_density},
                     {"initial_speed", s.initial_speed},
                     {"gravity", s.gravity}};
}

toml::table scenario_table(const ParallelSplitBottomSpec& s) {
  toml::table p{{"length", s.length_x}, {"width", s.width_y}, {"speed", s.speed}};
  write_fill(p, s.fill, s.glued);
  return p;
}

toml::table scenario_table(const CircularSplitBottomSpec& s) {
  toml::table p{{"inner_radius", s.r_inner},
                {"outer_radius", s.r_outer},
                {"split_radius", s.r_split},
                {"omega", s.omega},
                {"sector_angle", s.sector_angle}};
  write_fill(p, s.fill, s.glued);
  return p;
}

toml::table scenario_table(const ExperimentCellSpec& s) {
  toml::table p{{"outer_radius", s.r_outer}, {"split_radius", s.r_split}, {"omega", s.omega}};
  write_fill(p, s.fill, s.glued);
  return p;
}

/// The pour of a split-bottom fill: its top, at the loose f_pour, falls onto the bed settled at
/// f, by Δh = (H − h_glued)(f / f_pour − 1), and lands at sqrt(2 g Δh) on grains at rest (the
/// column compacts from the base up, every grain falling freely until it lands); random initial
/// velocities of σ per component add up to 3 sqrt(2) σ to a relative normal speed.
ImpactSpeed pour_impact(const FillSpec& f, double glued_top) {
  const double drop = std::max(0.0, (f.height - glued_top) * (f.solids_fraction / f.pour_solids_fraction - 1.0));
  ImpactSpeed s;
  s.speed = std::sqrt(2.0 * f.gravity * drop) + 3.0 * std::sqrt(2.0) * f.initial_speed;
  s.basis = fmt::format("the pour's fall of {:.3g} mm onto the bed, sqrt(2 g dh){}", drop * 1e3,
                        f.initial_speed > 0 ? " + 3 sqrt(2) initial_speed" : "");
  return s;
}

ImpactSpeed larger(ImpactSpeed a, ImpactSpeed b) { return a.speed >= b.speed ? a : b; }

ImpactSpeed impact_speed(const ChuteSpec&) {
  // Its steady fall speed depends on the regime, which is not known before the run: the chute
  // of §2.4 falls at about 5 m/s for <f> = 0.21-0.41 (fastest impacts 5.4-7.3 m/s) and at
  // 0.47 m/s for <f> = 0.60 (docs/validation.md). The fastest measured, unless the file says.
  return {7.5, "the fastest impacts measured in the chutes of §2.4 (<f> = 0.21-0.41 fall at about 5 m/s)"};
}

ImpactSpeed impact_speed(const ParallelSplitBottomSpec& s) {
  return larger(pour_impact(s.fill, s.glued.diameter_max),
                {2.0 * std::fabs(s.speed), "the relative speed of the halves, 2 V_s"});
}

/// The circular and experiment cells: the pour, or the boundaries' relative speed at the split.
template <class RotatingCell>
ImpactSpeed impact_speed(const RotatingCell& s) {
  return larger(pour_impact(s.fill, s.glued.diameter_max),
                {std::fabs(s.omega) * s.r_split, "the boundaries' relative speed at the split, |Omega| R_s"});
}

void build_scenario(const ChuteSpec& s, System& sys, int wall_material) { build_chute(s, sys, wall_material); }
void build_scenario(const ParallelSplitBottomSpec& s, System& sys, int wall_material) {
  build_parallel_split_bottom(s, sys, wall_material);
}
void build_scenario(const CircularSplitBottomSpec& s, System& sys, int wall_material) {
  build_circular_split_bottom(s, sys, wall_material);
}
void build_scenario(const ExperimentCellSpec& s, System& sys, int wall_material) {
  build_experiment_cell(s, sys, wall_material);
}

template <std::size_t... I>
ScenarioSpec scenario_by_name(std::string_view name, std::index_sequence<I...>) {
  ScenarioSpec out;
  const bool found =
      ((std::variant_alternative_t<I, ScenarioSpec>::kName == name ? (out.emplace<I>(), true) : false) || ...);
  if (!found) throw std::invalid_argument(fmt::format("no scenario is called '{}'", name));
  return out;
}

}  // namespace

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (names.emplace_back(std::variant_alternative_t<I, ScenarioSpec>::kName), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ScenarioSpec>>());
  return names;
}

ScenarioSpec default_scenario(std::string_view name) {
  return scenario_by_name(name, std::make_index_sequence<std::variant_size_v<ScenarioSpec>>());
}

std::string_view scenario_name(const ScenarioSpec& s) {
  return std::visit([](const auto& spec) { return std::string_view(spec.kName); }, s);
}

ImpactSpeed scenario_impact_speed(const RunConfig& c) {
  return std::visit([](const auto& s) { return impact_speed(s); }, c.scenario);
}

FillSpec* RunConfig::fill() {
  return std::visit(
      [](auto& s) -> FillSpec* {
        if constexpr (requires { s.fill; }) {
          return &s.fill;
        } else {
          return nullptr;
        }
      },
      scenario);
}

const FillSpec* RunConfig::fill() const { return const_cast<RunConfig&>(*this).fill(); }

void RunConfig::without_particles() {
  std::visit([](auto& s) { s.place_particles = false; }, scenario);
}

void build_system(const RunConfig& c, System& sys, EngineOptions& opt) {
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
  sys.model = m;
  opt.dt = c.dt;
  opt.integrator = c.integrator;
  opt.threads = c.threads;
  opt.skin = c.skin;
  opt.expected_impact_speed = c.expected_impact_speed;
  opt.warn_steps_per_contact = c.warn_steps;
  opt.min_steps_per_contact = c.min_steps;
  std::visit([&](const auto& spec) { build_scenario(spec, sys, preset.wall_material); }, c.scenario);
}

Simulation build_simulation(const RunConfig& c) {
  System sys;
  EngineOptions opt;
  build_system(c, sys, opt);
  return Simulation(std::move(sys), std::move(opt));
}

namespace {
RunConfig run_config_from_toml(const toml::table& doc, const std::string& path);
}  // namespace

RunConfig load_run_config(const std::string& path) { return run_config_from_toml(parse_toml_file(path), path); }

RunConfig parse_run_config(const std::string& text, const std::string& name) {
  return run_config_from_toml(parse_toml_text(text, name), name);
}

namespace {

/// The run file's tables, read and validated; `path` names it in messages.
RunConfig run_config_from_toml(const toml::table& doc, const std::string& path) {
  TomlTable root(doc, path, "");
  RunConfig c;
  c.file = path;

  TomlTable run = root.table("run");
  c.scenario = default_scenario(run.string("scenario", std::string(c.scenario_name()), scenario_names()));
  c.duration = run.required_number("duration", 0.0, 1e6, "s");
  c.dt = run.number("dt", c.dt, 1e-12, 1e-2, "s");
  // The TOML reader refuses other names with the file and line; parse_name maps the name.
  c.integrator =
      parse_name(kIntegratorNames, "[run] integrator", run.string("integrator", "verlet", names_of(kIntegratorNames)));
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
        mix.fail("diameters",
                 fmt::format("{} m is not a species of the published table '{}'; allowed: 0.002, 0.003", d, c.preset));
      }
    }
  }
  mix.reject_unknown();

  // The scenario's own table, named as the scenario.
  TomlTable table = root.table(std::string(c.scenario_name()));
  const std::string table_at = table.where(nullptr);  // for the builder's own checks
  std::visit([&](auto& spec) { read_scenario(table, spec); }, c.scenario);
  table.reject_unknown();
  if (ChuteSpec* chute = std::get_if<ChuteSpec>(&c.scenario)) {
    chute->mass_fractions = c.mixture.mass_fractions;
    chute->seed = c.seed;
  }
  FillSpec* fill = c.fill();
  const double glued_top = std::visit(
      [](const auto& spec) {
        if constexpr (requires { spec.glued; }) {
          return spec.glued.diameter_max;
        } else {
          return 0.0;
        }
      },
      c.scenario);
  if (fill) {
    TomlTable t = root.table("filling");
    fill->initial_condition = parse_name(kInitialConditionNames, "[filling] initial_condition",
                                         t.string("initial_condition", "mixed", names_of(kInitialConditionNames)));
    fill->overburden = t.number("overburden", fill->overburden, 1e-6, 100.0, "m");
    fill->mixed_layer = t.number("mixed_layer", fill->mixed_layer, 1e-6, 100.0, "m");
    fill->pour_solids_fraction = t.number("pour_solids_fraction", fill->pour_solids_fraction, 0.05, 0.6, "-");
    fill->initial_speed = t.number("initial_speed", fill->initial_speed, 0.0, 10.0, "m/s");
    SettleSpec& st = c.settle;
    st.kinetic_energy = t.number("kinetic_energy", st.kinetic_energy, 1e-30, 1.0, "J per particle");
    st.min_time = t.number("min_time", st.min_time, 0.0, 1e4, "s");
    st.max_time = t.number("max_time", st.max_time, 0.0, 1e4, "s");
    st.check_interval = t.number("check_interval", st.check_interval, 1e-9, 1e3, "s");
    if (st.min_time > st.max_time) t.fail("min_time", "must not exceed max_time");
    if (fill->pour_solids_fraction > fill->solids_fraction) {
      t.fail("pour_solids_fraction", fmt::format("{} exceeds the settled solids_fraction {}; allowed: a looser pour",
                                                 fill->pour_solids_fraction, fill->solids_fraction));
    }
    const double free_height = fill->height - glued_top;
    if (fill->initial_condition == InitialCondition::overburden && !(fill->overburden < free_height)) {
      t.fail("overburden", fmt::format("{} m is not below the fill above the glued layer; allowed: < {} m",
                                       fill->overburden, free_height));
    }
    if (fill->initial_condition == InitialCondition::layered && !(fill->mixed_layer < free_height)) {
      t.fail("mixed_layer", fmt::format("{} m is not below the fill above the glued layer; allowed: < {} m",
                                        fill->mixed_layer, free_height));
    }
    if (fill->particle_count > 0 && fill->initial_condition != InitialCondition::mixed) {
      t.fail("initial_condition", "particle_count is given; allowed with it: mixed");
    }
    t.reject_unknown();
    fill->mass_fractions = c.mixture.mass_fractions;
    fill->seed = c.seed;
  }

  if (run.has("expected_impact_speed")) {
    c.impact_speed_basis = "[run] expected_impact_speed";
  } else {
    const ImpactSpeed v = scenario_impact_speed(c);
    c.expected_impact_speed = v.speed;
    c.impact_speed_basis = v.basis;
  }

  if (fill) {
    // What only the geometry with the species can tell (room for the fill, the sector's arc…):
    // build the cell without particles, before anything is run.
    RunConfig dry = c;
    dry.without_particles();
    try {
      System sys;
      EngineOptions opt;
      build_system(dry, sys, opt);
    } catch (const InputError& e) {
      if (std::string(e.what()).starts_with(path)) throw;
      throw InputError(fmt::format("{}: {}", table_at, e.what()));
    }
  }

  TomlTable out = root.table("output");
  c.output.thermo_interval = out.number("thermo_interval", c.output.thermo_interval, 0.0, 1e6, "s");
  c.output.snapshot_interval = out.number("snapshot_interval", c.output.snapshot_interval, 0.0, 1e6, "s");
  c.output.contacts = out.boolean("contacts", false);
  c.output.lammps_dump = out.boolean("lammps_dump", false);
  c.output.checkpoint_interval = out.number("checkpoint_interval", c.output.checkpoint_interval, 0.0, 1e9, "s");
  c.output.checkpoint_wall_interval =
      out.number("checkpoint_wall_interval", c.output.checkpoint_wall_interval, 0.0, 1e9, "s of wall time");
  c.output.keep_checkpoints = static_cast<int>(out.integer("keep_checkpoints", c.output.keep_checkpoints, 1, 1000));
  out.reject_unknown();
  root.reject_unknown();
  return c;
}

}  // namespace

std::string resolved_toml(const RunConfig& c) {
  toml::table t;
  toml::array diam, mf;
  for (double d : c.mixture.diameters) diam.push_back(d);
  for (double f : c.mixture.mass_fractions) mf.push_back(f);
  t.insert("run", toml::table{{"scenario", std::string(c.scenario_name())},
                              {"duration", c.duration},
                              {"dt", c.dt},
                              {"integrator", std::string(name_of(kIntegratorNames, c.integrator))},
                              {"threads", c.threads},
                              {"seed", static_cast<std::int64_t>(c.seed)},
                              {"skin", c.skin},
                              {"expected_impact_speed", c.expected_impact_speed},
                              {"warn_steps_per_contact", c.warn_steps},
                              {"min_steps_per_contact", c.min_steps}});
  t.insert("contact",
           toml::table{{"preset", c.preset}, {"clamp_normal", c.clamp_normal}, {"per_contact_radii", c.per_contact}});
  toml::table mix{{"mass_fractions", mf}, {"polydispersity", c.mixture.polydispersity}};
  if (!diam.empty()) mix.insert("diameters", diam);
  t.insert("mixture", mix);
  t.insert(std::string(c.scenario_name()),
           std::visit([](const auto& spec) { return scenario_table(spec); }, c.scenario));
  if (const FillSpec* fill = c.fill()) {
    const FillSpec& f = *fill;
    t.insert("filling",
             toml::table{{"initial_condition", std::string(name_of(kInitialConditionNames, f.initial_condition))},
                         {"overburden", f.overburden},
                         {"mixed_layer", f.mixed_layer},
                         {"pour_solids_fraction", f.pour_solids_fraction},
                         {"initial_speed", f.initial_speed},
                         {"kinetic_energy", c.settle.kinetic_energy},
                         {"min_time", c.settle.min_time},
                         {"max_time", c.settle.max_time},
                         {"check_interval", c.settle.check_interval}});
  }
  t.insert("output", toml::table{{"thermo_interval", c.output.thermo_interval},
                                 {"snapshot_interval", c.output.snapshot_interval},
                                 {"contacts", c.output.contacts},
                                 {"lammps_dump", c.output.lammps_dump},
                                 {"checkpoint_interval", c.output.checkpoint_interval},
                                 {"checkpoint_wall_interval", c.output.checkpoint_wall_interval},
                                 {"keep_checkpoints", c.output.keep_checkpoints}});
  std::ostringstream os;
  os << "# Fully resolved configuration written by demix (every default filled in).\n" << t << '\n';
  return os.str();
}

}  // namespace demix
