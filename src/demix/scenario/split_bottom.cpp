#include "demix/scenario/split_bottom.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "demix/core/error.hpp"
#include "demix/scenario/packing.hpp"

namespace demix {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Mean volume of a sphere whose radius is uniform in R (1 ± p): (4/3)π R³ (1 + p²).
double mean_volume(double mean_radius, double p) {
  return 4.0 / 3.0 * std::numbers::pi * mean_radius * mean_radius * mean_radius * (1.0 + p * p);
}

/// Mean projected area of a sphere whose diameter is uniform in [d_min, d_max].
double mean_disk_area(double d_min, double d_max) {
  const double a = 0.5 * d_min, b = 0.5 * d_max;
  return std::numbers::pi * (a * a + a * b + b * b) / 3.0;
}

/// Flowing particles per m³ of solid for a composition by mass.
double particles_per_solid(const ContactModel& m, int n_flow, const std::vector<double>& mass_fractions) {
  double total = 0.0, per_solid = 0.0;
  for (int s = 0; s < n_flow; ++s) {
    const Species& sp = m.species[static_cast<std::size_t>(s)];
    const double share =
        mass_fractions[static_cast<std::size_t>(s)] / m.materials.at(static_cast<std::size_t>(sp.material)).density;
    total += share;
    per_solid += share / mean_volume(sp.mean_radius(), sp.polydispersity);
  }
  return per_solid / total;
}

/// Particles of each species for a solid volume (or, with total > 0, exactly `total` particles),
/// from the composition by mass (volume share = mass share / density).
std::vector<long> counts_for(const ContactModel& m, int n_flow, const std::vector<double>& mass_fractions, double solid,
                             long total) {
  const double per_solid = particles_per_solid(m, n_flow, mass_fractions);
  double total_share = 0.0;
  for (int s = 0; s < n_flow; ++s) {
    const Species& sp = m.species[static_cast<std::size_t>(s)];
    total_share +=
        mass_fractions[static_cast<std::size_t>(s)] / m.materials.at(static_cast<std::size_t>(sp.material)).density;
  }
  std::vector<long> counts(static_cast<std::size_t>(n_flow), 0);
  long assigned = 0;
  for (int s = 0; s < n_flow; ++s) {
    const Species& sp = m.species[static_cast<std::size_t>(s)];
    const double share = mass_fractions[static_cast<std::size_t>(s)] /
                         m.materials.at(static_cast<std::size_t>(sp.material)).density / total_share;
    const double number = share / mean_volume(sp.mean_radius(), sp.polydispersity);  // per m³ of solid
    if (total > 0) {
      counts[static_cast<std::size_t>(s)] =
          s + 1 < n_flow ? std::lround(static_cast<double>(total) * number / per_solid) : total - assigned;
    } else {
      counts[static_cast<std::size_t>(s)] = std::lround(solid * number);
    }
    assigned += counts[static_cast<std::size_t>(s)];
  }
  return counts;
}

/// The plan view of a cell: its area, uniform sampling of a centre at least r from the side
/// walls, the projection of a centre back into that region, and the split line between the two
/// halves of the base.
struct BaseShape {
  const char* who = "";  ///< the scenario, for messages
  double area = 0.0;
  std::function<Vec3(std::mt19937_64&, double r, double z)> sample;
  std::function<void(Vec3&, double r)> confine;
  /// Signed distance of x from the split in the plan view (y, or ρ − R_s): < 0 on the side of
  /// the first motion group.
  std::function<double(const Vec3&)> split_offset;
  /// Moves x across the split's normal, on its own side, to at least `clearance` from the split:
  /// |split_offset(x)| >= clearance.
  std::function<void(Vec3&, double clearance)> keep_off_split;
  /// Plan-view area of the cell within `clearance` of the split.
  std::function<double(double clearance)> strip_area;
  std::function<int(const Vec3&)> glued_group;  ///< motion group of a glued bead at x
};

const Species& species_of(const ContactModel& m, int s) { return m.species[static_cast<std::size_t>(s)]; }

double largest_flowing_radius(const ContactModel& m, int n_flow) {
  double r = 0.0;
  for (int s = 0; s < n_flow; ++s) {
    const Species& sp = species_of(m, s);
    r = std::max(r, sp.mean_radius() * (1.0 + sp.polydispersity));
  }
  return r;
}

void check_glued(const GluedLayerSpec& g, const char* who) {
  if (!(g.diameter_min > 0.0) || g.diameter_max < g.diameter_min) {
    throw InputError(fmt::format("{}: glued bead diameters [{}, {}] m are invalid; allowed: 0 < min <= max", who,
                                 g.diameter_min, g.diameter_max));
  }
  if (!(g.area_fraction >= 0.0 && g.area_fraction <= 0.8)) {
    throw InputError(fmt::format("{}: glued area fraction {} is invalid; allowed: 0 ... 0.8", who, g.area_fraction));
  }
}

void check_fill(const FillSpec& f, const ContactModel& m, int n_flow, double glued_top, const char* who) {
  if (static_cast<int>(f.mass_fractions.size()) != n_flow) {
    throw InputError(fmt::format("{}: {} mass fractions given for {} species", who, f.mass_fractions.size(), n_flow));
  }
  double sum = 0.0;
  for (double x : f.mass_fractions) {
    if (!(x >= 0.0 && x <= 1.0)) throw InputError(fmt::format("{}: mass fraction {} is outside [0, 1]", who, x));
    sum += x;
  }
  if (std::fabs(sum - 1.0) > 1e-9) throw InputError(fmt::format("{}: mass fractions add up to {}, not 1", who, sum));
  const double d_max = 2.0 * largest_flowing_radius(m, n_flow);
  if (!(f.height >= glued_top + d_max)) {
    throw InputError(
        fmt::format("{}: fill height {} m leaves no room above the glued layer (top at {} m); "
                    "allowed: at least {} m",
                    who, f.height, glued_top, glued_top + d_max));
  }
  if (!(f.solids_fraction > 0.0 && f.solids_fraction <= 0.64)) {
    throw InputError(
        fmt::format("{}: settled solids fraction {} is invalid; allowed: 0 < f <= 0.64", who, f.solids_fraction));
  }
  if (!(f.pour_solids_fraction > 0.0 && f.pour_solids_fraction <= std::min(0.6, f.solids_fraction))) {
    throw InputError(fmt::format("{}: pour solids fraction {} is invalid; allowed: 0 < f <= min(0.6, settled {})", who,
                                 f.pour_solids_fraction, f.solids_fraction));
  }
  const double free_height = f.height - glued_top;
  if (f.initial_condition == InitialCondition::overburden && !(f.overburden > 0.0 && f.overburden < free_height)) {
    throw InputError(
        fmt::format("{}: overburden {} m is invalid; allowed: 0 < overburden < {} m (the fill above the glued layer)",
                    who, f.overburden, free_height));
  }
  if (f.initial_condition == InitialCondition::layered && !(f.mixed_layer > 0.0 && f.mixed_layer < free_height)) {
    throw InputError(
        fmt::format("{}: mixed layer {} m is invalid; allowed: 0 < mixed_layer < {} m (the fill above the glued layer)",
                    who, f.mixed_layer, free_height));
  }
  if (f.particle_count > 0 && f.initial_condition != InitialCondition::mixed) {
    throw InputError(fmt::format("{}: particle_count is only allowed with the mixed initial condition (I)", who));
  }
}

/// Adds the species "glued" (and the wall material) to the model and rebuilds it.
int add_glued_species(ContactModel& m, const GluedLayerSpec& g, int wall_material) {
  const double d = 0.5 * (g.diameter_min + g.diameter_max);
  m.species.push_back(
      {"glued", wall_material, d, (g.diameter_max - g.diameter_min) / (g.diameter_max + g.diameter_min)});
  m.add_wall_material(wall_material);
  m.build();
  return m.n_species() - 1;
}

/// Least distance of a glued bead's centre (radius r) from the split. Each half's beads must lie
/// wholly on it (at least r): prescribed pairs never interact, so a bead reaching over the split
/// would pass through the other half's beads as the halves slide past each other. With the
/// groove, at least the bead's horizontal reach 2 sqrt(r R) to a grain of radius R resting on the
/// base (centres at heights r and R, in contact at distance r + R). Without it a grain resting on
/// the base at the split could touch a bead of each half at once: its contact normals are then
/// nearly horizontal (tilt asin((R − r)/(R + r)) well below the friction angle atan μ), friction
/// locks it against rising, and the halves close the gap around it kinematically at 2 V_s. With
/// the soft contacts of Table 3.2 such a grain was squeezed to overlaps of 0.8 R and shot out of
/// the bed (docs/validation.md, "Split-bottom glued layer at the split").
double split_clearance(const GluedLayerSpec& g, double r, double grain_radius) {
  return g.split_groove ? std::max(r, 2.0 * std::sqrt(r * grain_radius)) : r;
}

/// Places the glued beads: centres one radius above the base, random in the plan view outside
/// the strip along the split (split_clearance), relaxed to no overlap among themselves; each
/// bead joins the motion group of its half. The area fraction is that of the base outside the
/// groove (the strip of a mean bead's clearance), so the beaded part is as dense as asked.
void place_glued(System& sys, const GluedLayerSpec& g, const BaseShape& shape, int species, int wall_material,
                 double grain_radius, std::mt19937_64& rng, SplitBottomInfo& info) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double beaded =
      g.split_groove
          ? shape.area - shape.strip_area(split_clearance(g, 0.25 * (g.diameter_min + g.diameter_max), grain_radius))
          : shape.area;
  const long n = std::lround(g.area_fraction * beaded / mean_disk_area(g.diameter_min, g.diameter_max));
  if (n == 0) return;
  Particles layer;
  for (long k = 0; k < n; ++k) {
    const double r = 0.5 * (g.diameter_min + (g.diameter_max - g.diameter_min) * u01(rng));
    const double clearance = split_clearance(g, r, grain_radius);
    Vec3 x = shape.sample(rng, r, r);
    for (int tries = 1; std::fabs(shape.split_offset(x)) < clearance; ++tries) {  // uniform outside the strip
      if (tries == 100000) {
        throw InputError(
            fmt::format("{}: no room for glued beads of radius {} m outside the groove along the split "
                        "(their centres at least {} m from it); allowed: a wider cell, smaller beads, "
                        "or glued_split_groove = false",
                        shape.who, r, clearance));
      }
      x = shape.sample(rng, r, r);
    }
    layer.add(k, 0, r, 1.0, x);
  }
  const Confinement on_base = [&](Vec3& x, double r) {
    shape.confine(x, r);
    shape.keep_off_split(x, split_clearance(g, r, grain_radius));
    x.z = r;
  };
  relax_overlaps(layer, sys.domain, on_base, 1e-6, 50000);
  Particles& p = sys.particles;
  const double rho = sys.model.materials.at(static_cast<std::size_t>(wall_material)).density;
  std::int64_t next_id = static_cast<std::int64_t>(p.n_owned);
  for (std::size_t k = 0; k < layer.n_owned; ++k) {
    const int group = shape.glued_group(layer.pos[k]);
    p.add(next_id++, species, layer.radius[k], sphere_mass(rho, layer.radius[k]), layer.pos[k], {}, {}, group);
    ++info.glued_per_motion[static_cast<std::size_t>(group)];
  }
  info.glued = p.n_owned;
  for (std::size_t m = info.glued_per_motion.size() - 2; m < info.glued_per_motion.size(); ++m) {  // the two halves
    if (info.glued_per_motion[m] == 0) {
      throw InputError(
          fmt::format("{}: the half '{}' got no glued beads: it has no room for them outside the groove "
                      "along the split; allowed: a wider half, smaller beads, or glued_split_groove = false",
                      shape.who, sys.motions[m].name));
    }
  }
}

/// Places the flowing particles of the fill (its initial condition) in the loose pour volume
/// above the glued layer and relaxes them to no overlap.
void place_fill(System& sys, const FillSpec& f, const BaseShape& shape, int n_flow, std::mt19937_64& rng,
                SplitBottomInfo& info) {
  const ContactModel& m = sys.model;
  // Layers in settled coordinates, each with its composition by mass.
  struct Layer {
    double z0, z1;
    std::vector<double> mass_fractions;
  };
  int floating = 0, sinking = 0;
  for (int s = 1; s < n_flow; ++s) {
    if (species_of(m, s).diameter > species_of(m, floating).diameter) floating = s;
    if (species_of(m, s).diameter < species_of(m, sinking).diameter) sinking = s;
  }
  std::vector<double> only_floating(static_cast<std::size_t>(n_flow), 0.0), only_sinking = only_floating;
  only_floating[static_cast<std::size_t>(floating)] = 1.0;
  only_sinking[static_cast<std::size_t>(sinking)] = 1.0;
  const double g = info.glued_top;
  // With a particle count, the fill height is the one these particles reach at the settled fraction.
  const double h = f.particle_count > 0
                       ? g + static_cast<double>(f.particle_count) / particles_per_solid(m, n_flow, f.mass_fractions) /
                                 (f.solids_fraction * shape.area)
                       : f.height;
  std::vector<Layer> layers;
  switch (f.initial_condition) {
    case InitialCondition::mixed:
      layers.push_back({g, h, f.mass_fractions});
      break;
    case InitialCondition::overburden:
      layers.push_back({g, h - f.overburden, f.mass_fractions});
      layers.push_back({h - f.overburden, h, only_floating});
      break;
    case InitialCondition::layered:
      layers.push_back({g, h - f.mixed_layer, only_sinking});
      layers.push_back({h - f.mixed_layer, h, f.mass_fractions});
      break;
  }
  const double stretch = f.solids_fraction / f.pour_solids_fraction;
  info.pour_top = g + (h - g) * stretch;

  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Particles& p = sys.particles;
  std::int64_t next_id = static_cast<std::int64_t>(p.n_owned);
  info.per_species.assign(static_cast<std::size_t>(n_flow), 0);
  double placed_volume = 0.0;
  for (const Layer& layer : layers) {
    const std::vector<long> counts =
        f.particle_count > 0
            ? counts_for(m, n_flow, layer.mass_fractions, 0.0, f.particle_count)
            : counts_for(m, n_flow, layer.mass_fractions, f.solids_fraction * shape.area * (layer.z1 - layer.z0), 0);
    const double zp0 = g + (layer.z0 - g) * stretch, zp1 = g + (layer.z1 - g) * stretch;
    for (int s = 0; s < n_flow; ++s) {
      const Species& sp = species_of(m, s);
      const double rho = m.materials.at(static_cast<std::size_t>(sp.material)).density;
      for (long k = 0; k < counts[static_cast<std::size_t>(s)]; ++k) {
        const double r = sp.mean_radius() * (1.0 + sp.polydispersity * (2.0 * u01(rng) - 1.0));
        const double z = zp1 - zp0 > 2.0 * r ? zp0 + r + (zp1 - zp0 - 2.0 * r) * u01(rng) : 0.5 * (zp0 + zp1);
        const Vec3 v = f.initial_speed * Vec3{gauss(rng), gauss(rng), gauss(rng)};
        p.add(next_id++, s, r, sphere_mass(rho, r), shape.sample(rng, r, z), v);
        placed_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
        ++info.per_species[static_cast<std::size_t>(s)];
      }
    }
  }
  info.flowing = p.n_owned - info.glued;
  info.pour_solids_fraction = placed_volume / (shape.area * (info.pour_top - g));
  const double top = info.pour_top;
  const Confinement in_pour = [&](Vec3& x, double r) {
    shape.confine(x, r);
    x.z = std::clamp(x.z, g + r, top - r);
  };
  info.relax_iterations = relax_overlaps(p, sys.domain, in_pour, 1e-6, 50000).iterations;
  sys.domain.hi.z = top;
}

/// The common part of all cells once the shape, walls and motions are set.
SplitBottomInfo fill_cell(System& sys, const GluedLayerSpec& glued, const FillSpec& fill, const BaseShape& shape,
                          int n_flow, int wall_material, bool place) {
  SplitBottomInfo info;
  info.glued_species = sys.model.n_species() - 1;
  info.base_area = shape.area;
  info.glued_top = glued.diameter_max;
  info.glued_per_motion.assign(sys.motions.size(), 0);
  info.pour_top = info.glued_top + (fill.height - info.glued_top) * fill.solids_fraction / fill.pour_solids_fraction;
  sys.domain.hi.z = info.pour_top;
  sys.gravity = {0, 0, -fill.gravity};
  if (!place) return info;
  std::mt19937_64 rng(fill.seed);
  place_glued(sys, glued, shape, info.glued_species, wall_material, largest_flowing_radius(sys.model, n_flow), rng,
              info);
  place_fill(sys, fill, shape, n_flow, rng, info);
  return info;
}

}  // namespace

SplitBottomInfo build_parallel_split_bottom(const ParallelSplitBottomSpec& spec, System& sys, int wall_material) {
  const char* who = "parallel_split_bottom";
  ContactModel& model = sys.model;
  const int n_flow = model.n_species();
  check_glued(spec.glued, who);
  check_fill(spec.fill, model, n_flow, spec.glued.diameter_max, who);
  const double d_max = 2.0 * largest_flowing_radius(model, n_flow);
  if (!(spec.length_x > 0.0 && spec.width_y >= 4.0 * d_max)) {
    throw InputError(fmt::format("{}: cell {} x {} m is too small; allowed: length > 0, width >= {} m (4 diameters)",
                                 who, spec.length_x, spec.width_y, 4.0 * d_max));
  }
  add_glued_species(model, spec.glued, wall_material);

  const double half = 0.5 * spec.width_y;
  Domain& d = sys.domain;
  d.periodic = {true, false, false};
  d.lo = {0.0, -half, 0.0};
  d.hi = {spec.length_x, half, spec.fill.height};
  sys.motions.push_back(Motion::translating({-spec.speed, 0, 0}));
  sys.motions.back().name = "half y<0";
  sys.motions.push_back(Motion::translating({spec.speed, 0, 0}));
  sys.motions.back().name = "half y>0";
  const int minus = static_cast<int>(sys.motions.size()) - 2, plus = minus + 1;
  const Vec3 ey{0, 1, 0};
  sys.walls.planes.push_back(
      {{0, 0, 0}, {0, 0, 1}, wall_material, minus, "base y<0", PlaneRegion::band(ey, -kInf, 0.0)});
  sys.walls.planes.push_back({{0, 0, 0}, {0, 0, 1}, wall_material, plus, "base y>0", PlaneRegion::band(ey, 0.0, kInf)});
  sys.walls.planes.push_back({{0, -half, 0}, {0, 1, 0}, wall_material, minus, "wall y-", PlaneRegion::everywhere()});
  sys.walls.planes.push_back({{0, half, 0}, {0, -1, 0}, wall_material, plus, "wall y+", PlaneRegion::everywhere()});

  BaseShape shape;
  shape.who = who;
  shape.area = spec.length_x * spec.width_y;
  shape.sample = [&spec, half](std::mt19937_64& rng, double r, double z) {
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double x = spec.length_x * u01(rng);
    return Vec3{x, -half + r + (spec.width_y - 2.0 * r) * u01(rng), z};
  };
  shape.confine = [half](Vec3& x, double r) { x.y = std::clamp(x.y, -half + r, half - r); };
  shape.split_offset = [](const Vec3& x) { return x.y; };
  shape.strip_area = [&spec, half](double c) { return 2.0 * std::min(c, half) * spec.length_x; };
  shape.keep_off_split = [](Vec3& x, double c) { x.y = x.y < 0.0 ? std::min(x.y, -c) : std::max(x.y, c); };
  shape.glued_group = [minus, plus](const Vec3& x) { return x.y < 0.0 ? minus : plus; };
  return fill_cell(sys, spec.glued, spec.fill, shape, n_flow, wall_material, spec.place_particles);
}

SplitBottomInfo build_circular_split_bottom(const CircularSplitBottomSpec& spec, System& sys, int wall_material) {
  const char* who = spec.sector_angle > 0.0 ? "circular_split_bottom" : "experiment_cell";
  ContactModel& model = sys.model;
  const int n_flow = model.n_species();
  check_glued(spec.glued, who);
  check_fill(spec.fill, model, n_flow, spec.glued.diameter_max, who);
  const double r_max = largest_flowing_radius(model, n_flow);
  if (!(spec.r_inner >= 0.0 && spec.r_inner < spec.r_split && spec.r_split < spec.r_outer)) {
    throw InputError(fmt::format("{}: radii R_i = {}, R_s = {}, R_o = {} m are invalid; allowed: 0 <= R_i < R_s < R_o",
                                 who, spec.r_inner, spec.r_split, spec.r_outer));
  }
  if (!(spec.r_outer - spec.r_inner >= 8.0 * r_max)) {
    throw InputError(fmt::format("{}: the gap R_o - R_i = {} m is too narrow; allowed: at least {} m (4 diameters)",
                                 who, spec.r_outer - spec.r_inner, 8.0 * r_max));
  }
  const bool sector = spec.sector_angle > 0.0;
  if (sector) {
    // The chord between the faces at R_i, 2 R_i sin(Θ/2), must hold two interaction ranges (2 r_max +
    // the default skin 0.2 r_max), so that no particle meets two images of one partner; the engine
    // checks it again with the run's skin (Domain::validate).
    const double need = 2.0 * 2.2 * r_max;
    const double chord = 2.0 * spec.r_inner * std::sin(0.5 * spec.sector_angle);
    if (!(spec.sector_angle <= std::numbers::pi) || !(spec.r_inner > 0.0) || !(chord >= need)) {
      throw InputError(fmt::format(
          "{}: sector angle {} rad at R_i = {} m is invalid; allowed: angle <= pi, R_i > 0 "
          "and a chord 2 R_i sin(angle/2) of at least {} m (two interaction ranges), i.e. angle >= {:.4g} rad",
          who, spec.sector_angle, spec.r_inner, need,
          spec.r_inner > 0.5 * need ? 2.0 * std::asin(0.5 * need / spec.r_inner) : kInf));
    }
  }
  add_glued_species(model, spec.glued, wall_material);

  Domain& d = sys.domain;
  d.periodic = {false, false, false};
  d.sector_angle = sector ? spec.sector_angle : 0.0;
  d.sector_inner_radius = sector ? spec.r_inner : 0.0;
  d.lo = {-spec.r_outer, -spec.r_outer, 0.0};
  d.hi = {spec.r_outer, spec.r_outer, spec.fill.height};
  sys.motions.push_back(Motion::rotating(spec.omega, {0, 0, 0}, {0, 0, 1}));
  sys.motions.back().name = "inner base";
  sys.motions.push_back(Motion::at_rest());
  sys.motions.back().name = "outer base";
  const int inner = static_cast<int>(sys.motions.size()) - 2, outer = inner + 1;
  sys.walls.planes.push_back(
      {{0, 0, 0}, {0, 0, 1}, wall_material, inner, "base r<R_s", PlaneRegion::annulus(0.0, spec.r_split)});
  sys.walls.planes.push_back(
      {{0, 0, 0}, {0, 0, 1}, wall_material, -1, "base r>=R_s", PlaneRegion::annulus(spec.r_split, kInf)});
  if (spec.r_inner > 0.0) {
    sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, spec.r_inner, false, wall_material, inner, "inner wall"});
  }
  sys.walls.cylinders.push_back({{0, 0, 0}, {0, 0, 1}, spec.r_outer, true, wall_material, -1, "outer wall"});

  BaseShape shape;
  shape.who = who;
  const double angle = sector ? spec.sector_angle : 2.0 * std::numbers::pi;
  shape.area = 0.5 * angle * (spec.r_outer * spec.r_outer - spec.r_inner * spec.r_inner);
  shape.sample = [&spec, angle](std::mt19937_64& rng, double r, double z) {
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double a = spec.r_inner > 0.0 ? spec.r_inner + r : 0.0, b = spec.r_outer - r;
    const double rho = std::sqrt(a * a + (b * b - a * a) * u01(rng));
    const double th = angle * u01(rng);
    return Vec3{rho * std::cos(th), rho * std::sin(th), z};
  };
  shape.confine = [&spec](Vec3& x, double r) {
    const double rho = std::hypot(x.x, x.y);
    const double a = spec.r_inner > 0.0 ? spec.r_inner + r : 0.0, b = spec.r_outer - r;
    if (rho > 0.0 && (rho < a || rho > b)) {
      const double s = std::clamp(rho, a, b) / rho;
      x.x *= s;
      x.y *= s;
    }
  };
  shape.split_offset = [&spec](const Vec3& x) { return std::hypot(x.x, x.y) - spec.r_split; };
  shape.strip_area = [&spec, angle](double c) {
    const double a = std::max(spec.r_split - c, spec.r_inner), b = std::min(spec.r_split + c, spec.r_outer);
    return 0.5 * angle * (b * b - a * a);
  };
  shape.keep_off_split = [&spec](Vec3& x, double c) {
    const double rho = std::hypot(x.x, x.y);
    const double to = rho < spec.r_split ? std::min(rho, spec.r_split - c) : std::max(rho, spec.r_split + c);
    if (rho > 0.0 && to != rho) {
      x.x *= to / rho;
      x.y *= to / rho;
    }
  };
  shape.glued_group = [&spec, inner, outer](const Vec3& x) {
    return std::hypot(x.x, x.y) < spec.r_split ? inner : outer;
  };
  return fill_cell(sys, spec.glued, spec.fill, shape, n_flow, wall_material, spec.place_particles);
}

SplitBottomInfo build_experiment_cell(const ExperimentCellSpec& spec, System& sys, int wall_material) {
  CircularSplitBottomSpec c;
  c.r_inner = 0.0;
  c.r_outer = spec.r_outer;
  c.r_split = spec.r_split;
  c.omega = spec.omega;
  c.sector_angle = 0.0;
  c.glued = spec.glued;
  c.fill = spec.fill;
  c.place_particles = spec.place_particles;
  return build_circular_split_bottom(c, sys, wall_material);
}

}  // namespace demix
