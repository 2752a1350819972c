#include "demix/scenario/chute.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <random>

#include "demix/core/error.hpp"
#include "demix/scenario/packing.hpp"

namespace demix {

namespace {

/// Mean volume of a sphere whose radius is uniform in R (1 ± p): (4/3)π R³ (1 + p²).
double mean_volume(double mean_radius, double p) {
  return 4.0 / 3.0 * std::numbers::pi * mean_radius * mean_radius * mean_radius * (1.0 + p * p);
}

}  // namespace

ChuteInfo build_chute(const ChuteSpec& spec, Simulation& sim, int wall_material) {
  ContactModel& model = sim.model;
  const int n_flow_species = model.n_species();
  if (static_cast<int>(spec.mass_fractions.size()) != n_flow_species) {
    throw InputError(fmt::format("chute: {} mass fractions given for {} species", spec.mass_fractions.size(),
                                 n_flow_species));
  }
  double sum = 0.0;
  for (double m : spec.mass_fractions) {
    if (!(m >= 0.0 && m <= 1.0)) throw InputError(fmt::format("chute: mass fraction {} is outside [0, 1]", m));
    sum += m;
  }
  if (std::fabs(sum - 1.0) > 1e-9) throw InputError(fmt::format("chute: mass fractions add up to {}, not 1", sum));
  if (!(spec.solids_fraction > 0.0 && spec.solids_fraction <= 0.62) && spec.particle_count <= 0) {
    throw InputError(fmt::format("chute: solids fraction {} is invalid; allowed: 0 < f <= 0.62 "
                                 "(random placement cannot pack denser)", spec.solids_fraction));
  }
  const double half = spec.free_half_width();
  if (!(half > 0.0)) throw InputError("chute: the rough layers leave no room between the walls");

  // Species for the rough spheres (same material as the walls), then tables for it.
  ChuteInfo info;
  model.species.push_back({"rough", wall_material, spec.rough_diameter, 0.0});
  model.add_wall_material(wall_material);
  model.build();
  info.rough_species = model.n_species() - 1;

  Particles& p = sim.particles;
  const double y_wall = 0.5 * spec.width_y;
  Domain& d = sim.domain;
  d.periodic = {true, false, true};
  d.lo = {0.0, -y_wall, 0.0};
  d.hi = {spec.depth_x, y_wall, spec.length_z};
  sim.walls.planes.push_back({{0, -y_wall, 0}, {0, 1, 0}, wall_material, -1, "wall y-"});
  sim.walls.planes.push_back({{0, y_wall, 0}, {0, -1, 0}, wall_material, -1, "wall y+"});
  sim.gravity = {0, 0, -spec.gravity};
  sim.motions.push_back(Motion::at_rest());
  sim.motions.back().name = "rough walls";
  const int fixed = static_cast<int>(sim.motions.size() - 1);
  if (!spec.place_particles) return info;

  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::int64_t next_id = static_cast<std::int64_t>(p.n_owned);

  // Rough layers: prescribed particles of the "fixed" motion group.
  const double rr = 0.5 * spec.rough_diameter;
  const double rho_wall = model.materials.at(static_cast<std::size_t>(wall_material)).density;
  const long per_wall = std::lround(spec.rough_areal_density * spec.depth_x * spec.length_z);
  for (int side : {-1, 1}) {
    for (long k = 0; k < per_wall; ++k) {
      const double off = spec.rough_offset_min + (spec.rough_offset_max - spec.rough_offset_min) * u01(rng);
      const Vec3 x{spec.depth_x * u01(rng), side * (y_wall - off), spec.length_z * u01(rng)};
      p.add(next_id++, info.rough_species, rr, sphere_mass(rho_wall, rr), x, {}, {}, fixed);
    }
  }
  info.rough = p.n_owned;

  // Relax the rough layers among themselves: free for now, confined to their offset band.
  for (int side : {-1, 1}) {
    Particles layer;
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if ((p.pos[i].y < 0) == (side < 0)) {
        members.push_back(i);
        layer.add(p.id[i], 0, p.radius[i], p.mass[i], p.pos[i]);
      }
    }
    const double a = y_wall - spec.rough_offset_max, b = y_wall - spec.rough_offset_min;
    const Vec3 lo{d.lo.x, side < 0 ? -b - rr : a - rr, d.lo.z};
    const Vec3 hi{d.hi.x, side < 0 ? -a + rr : b + rr, d.hi.z};
    relax_overlaps(layer, d, lo, hi, 1e-6, 20000);
    for (std::size_t k = 0; k < members.size(); ++k) p.pos[members[k]] = layer.pos[k];
  }

  // Flowing particles: counts from ⟨f⟩ in the free slab and the mass fractions.
  const double free_volume = spec.depth_x * 2.0 * half * spec.length_z;
  std::vector<double> volume_share(static_cast<std::size_t>(n_flow_species));
  double rho_mean_inv = 0.0;
  for (int s = 0; s < n_flow_species; ++s) {
    const double rho = model.materials.at(static_cast<std::size_t>(model.species[static_cast<std::size_t>(s)].material)).density;
    volume_share[static_cast<std::size_t>(s)] = spec.mass_fractions[static_cast<std::size_t>(s)] / rho;
    rho_mean_inv += volume_share[static_cast<std::size_t>(s)];
  }
  std::vector<long> counts(static_cast<std::size_t>(n_flow_species));
  double per_unit_volume = 0.0;  // particles per m³ of solid when normalised below
  for (int s = 0; s < n_flow_species; ++s) {
    const Species& sp = model.species[static_cast<std::size_t>(s)];
    volume_share[static_cast<std::size_t>(s)] /= rho_mean_inv;
    per_unit_volume += volume_share[static_cast<std::size_t>(s)] / mean_volume(sp.mean_radius(), sp.polydispersity);
  }
  const double solid = spec.particle_count > 0 ? static_cast<double>(spec.particle_count) / per_unit_volume
                                                : spec.solids_fraction * free_volume;
  for (int s = 0; s < n_flow_species; ++s) {
    const Species& sp = model.species[static_cast<std::size_t>(s)];
    counts[static_cast<std::size_t>(s)] = std::lround(solid * volume_share[static_cast<std::size_t>(s)] /
                                                       mean_volume(sp.mean_radius(), sp.polydispersity));
  }
  info.per_species.assign(static_cast<std::size_t>(n_flow_species), 0);
  std::normal_distribution<double> gauss(0.0, spec.initial_speed);
  double placed_volume = 0.0;
  for (int s = 0; s < n_flow_species; ++s) {
    const Species& sp = model.species[static_cast<std::size_t>(s)];
    const double rho = model.materials.at(static_cast<std::size_t>(sp.material)).density;
    for (long k = 0; k < counts[static_cast<std::size_t>(s)]; ++k) {
      const double r = sp.mean_radius() * (1.0 + sp.polydispersity * (2.0 * u01(rng) - 1.0));
      const Vec3 x{spec.depth_x * u01(rng), -half + 2.0 * half * u01(rng), spec.length_z * u01(rng)};
      p.add(next_id++, s, r, sphere_mass(rho, r), x, {gauss(rng), gauss(rng), gauss(rng)});
      placed_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      ++info.per_species[static_cast<std::size_t>(s)];
    }
  }
  info.flowing = p.n_owned - info.rough;
  info.solids_fraction = placed_volume / free_volume;
  // Relax: flowing particles may use the whole gap up to the flat walls; the rough spheres
  // are fixed obstacles.
  const RelaxResult rel = relax_overlaps(p, d, {d.lo.x, -y_wall, d.lo.z}, {d.hi.x, y_wall, d.hi.z}, 1e-6, 50000);
  info.relax_iterations = rel.iterations;
  return info;
}

}  // namespace demix
