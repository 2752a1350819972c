#include "demix/scenario/chute.hpp"

#include <fmt/format.h>
#include <cmath>
#include <limits>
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

// The dissertation's full-size chute [§2.4] and its two published cases.
constexpr double kThesisDepth = 0.040, kThesisWidth = 0.050, kThesisLength = 0.050;  // D, W, L, m
struct PublishedCase {
  double f;      ///< system solids fraction ⟨f⟩
  long flowing;  ///< flowing particles
};
constexpr PublishedCase kDilute{0.21, 2976}, kDense{0.60, 8089};

/// Particles per m³ of solid of the dissertation's mixture: 2 and 3 mm glass, 50/50 by mass (one
/// density, so 50/50 by volume), radii ±10 %.
double thesis_particles_per_solid_volume() { return 0.5 / mean_volume(1e-3, 0.1) + 0.5 / mean_volume(1.5e-3, 0.1); }

/// Mass fractions (one per flowing species, in [0, 1], adding up to 1) and ⟨f⟩ in (0, 0.62].
void check_mixture_and_fraction(const ChuteSpec& spec, int n_flow_species) {
  if (static_cast<int>(spec.mass_fractions.size()) != n_flow_species) {
    throw InputError(
        fmt::format("chute: {} mass fractions given for {} species", spec.mass_fractions.size(), n_flow_species));
  }
  double sum = 0.0;
  for (double m : spec.mass_fractions) {
    if (!(m >= 0.0 && m <= 1.0)) throw InputError(fmt::format("chute: mass fraction {} is outside [0, 1]", m));
    sum += m;
  }
  if (std::fabs(sum - 1.0) > 1e-9) throw InputError(fmt::format("chute: mass fractions add up to {}, not 1", sum));
  if (!(spec.solids_fraction > 0.0 && spec.solids_fraction <= 0.62) && spec.particle_count <= 0) {
    throw InputError(
        fmt::format("chute: solids fraction {} is invalid; allowed: 0 < f <= 0.62 "
                    "(random placement cannot pack denser)",
                    spec.solids_fraction));
  }
}

/// Share of the flowing solid volume of each species: mass fraction / density, normalised.
std::vector<double> volume_shares(const ChuteSpec& spec, const ContactModel& model) {
  std::vector<double> share(spec.mass_fractions.size());
  double sum = 0.0;
  for (std::size_t s = 0; s < share.size(); ++s) {
    const int material = model.species[s].material;
    share[s] = spec.mass_fractions[s] / model.materials.at(static_cast<std::size_t>(material)).density;
    sum += share[s];
  }
  for (double& v : share) v /= sum;
  return share;
}

}  // namespace

ChuteFractionRule dissertation_fraction_rule() {
  // Each published count is the solid volume V_s = N / n of the mixture (n particles per m³ of
  // solid); the line V_s = ⟨f⟩ V_f + C through both gives the slab V_f = D L (W − 2t) and the
  // solid C = 2 c D L that ⟨f⟩ does not count.
  const double n = thesis_particles_per_solid_volume();
  const double v1 = static_cast<double>(kDilute.flowing) / n, v2 = static_cast<double>(kDense.flowing) / n;
  const double slab = (v2 - v1) / (kDense.f - kDilute.f);
  const double held = v1 - kDilute.f * slab;
  const double wall_area = kThesisDepth * kThesisLength;
  return {0.5 * (kThesisWidth - slab / wall_area), 0.5 * held / wall_area};
}

namespace {

/// The volume ⟨f⟩ refers to and the flowing solid outside it: V_s = ⟨f⟩ slab + held.
struct FractionVolumes {
  double slab = 0.0, held = 0.0;
};

FractionVolumes fraction_volumes(const ChuteSpec& spec) {
  const double wall_area = spec.depth_x * spec.length_z;
  if (spec.fraction == ChuteFraction::free_slab) return {wall_area * 2.0 * spec.free_half_width(), 0.0};
  const ChuteFractionRule rule = dissertation_fraction_rule();
  return {wall_area * (spec.width_y - 2.0 * rule.inset), 2.0 * rule.held * wall_area};
}

}  // namespace

double chute_solid_volume(const ChuteSpec& spec) {
  const FractionVolumes v = fraction_volumes(spec);
  if (!(v.slab > 0.0)) {
    const double inset = dissertation_fraction_rule().inset;
    throw InputError(
        fmt::format("chute: width {} m leaves no room for the dissertation's slab (W - 2 x {:.4g} m) "
                    "that the solids fraction refers to; allowed: width > {:.4g} m, or "
                    "fraction_convention = \"free_slab\"",
                    spec.width_y, inset, 2.0 * inset));
  }
  return spec.solids_fraction * v.slab + v.held;
}

double chute_fraction_of(const ChuteSpec& spec, double solid_volume) {
  const FractionVolumes v = fraction_volumes(spec);
  return v.slab > 0.0 ? (solid_volume - v.held) / v.slab : std::numeric_limits<double>::quiet_NaN();
}

std::vector<long> chute_flowing_counts(const ChuteSpec& spec, const ContactModel& model) {
  check_mixture_and_fraction(spec, model.n_species());
  const std::vector<double> share = volume_shares(spec, model);
  std::vector<double> mean_vol(share.size());
  double per_solid_volume = 0.0;  // particles per m³ of flowing solid
  for (std::size_t s = 0; s < share.size(); ++s) {
    mean_vol[s] = mean_volume(model.species[s].mean_radius(), model.species[s].polydispersity);
    per_solid_volume += share[s] / mean_vol[s];
  }
  const double solid =
      spec.particle_count > 0 ? static_cast<double>(spec.particle_count) / per_solid_volume : chute_solid_volume(spec);
  std::vector<long> counts(share.size());
  for (std::size_t s = 0; s < share.size(); ++s) counts[s] = std::lround(solid * share[s] / mean_vol[s]);
  return counts;
}

ChuteInfo build_chute(const ChuteSpec& spec, System& sys, int wall_material) {
  ContactModel& model = sys.model;
  const int n_flow_species = model.n_species();
  check_mixture_and_fraction(spec, n_flow_species);
  const double half = spec.free_half_width();
  if (!(half > 0.0)) throw InputError("chute: the rough layers leave no room between the walls");
  // Counted before the rough species joins the model: errors leave the model as it was.
  const std::vector<long> counts = spec.place_particles ? chute_flowing_counts(spec, model) : std::vector<long>{};

  // Species for the rough spheres (same material as the walls), then tables for it.
  ChuteInfo info;
  model.species.push_back({"rough", wall_material, spec.rough_diameter, 0.0});
  model.add_wall_material(wall_material);
  model.build();
  info.rough_species = model.n_species() - 1;

  Particles& p = sys.particles;
  const double y_wall = 0.5 * spec.width_y;
  Domain& d = sys.domain;
  d.periodic = {true, false, true};
  d.lo = {0.0, -y_wall, 0.0};
  d.hi = {spec.depth_x, y_wall, spec.length_z};
  sys.walls.planes.push_back({{0, -y_wall, 0}, {0, 1, 0}, wall_material, -1, "wall y-"});
  sys.walls.planes.push_back({{0, y_wall, 0}, {0, -1, 0}, wall_material, -1, "wall y+"});
  sys.gravity = {0, 0, -spec.gravity};
  sys.motions.push_back(Motion::at_rest());
  sys.motions.back().name = "rough walls";
  const int fixed = static_cast<int>(sys.motions.size() - 1);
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

  // Flowing particles, placed in the free slab between the rough layers.
  const double free_volume = spec.depth_x * 2.0 * half * spec.length_z;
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
  info.realised_fraction = chute_fraction_of(spec, placed_volume);
  // Relax: flowing particles may use the whole gap up to the flat walls; the rough spheres
  // are fixed obstacles.
  const RelaxResult rel = relax_overlaps(p, d, {d.lo.x, -y_wall, d.lo.z}, {d.hi.x, y_wall, d.hi.z}, 1e-6, 50000);
  info.relax_iterations = rel.iterations;
  return info;
}

}  // namespace demix
