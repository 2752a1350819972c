#include "demix/contact/collision.hpp"

#include <fmt/format.h>
#include <cmath>
#include <numbers>

#include "demix/contact/time_step.hpp"
#include "demix/core/error.hpp"

namespace demix {

namespace {

struct PairState {
  double overlap;
  Vec3 normal;     // from 1 to 2 (or to the wall)
  Vec3 v_contact;  // velocity of 2's contact point minus 1's
};

}  // namespace

CollisionResult simulate_collision(const ContactModel& model, const CollisionSetup& s) {
  if (!(s.radius_1 > 0.0) || (!s.wall && !(s.radius_2 > 0.0))) {
    throw InputError(fmt::format("sphere radii must be > 0 (got {} m and {} m)", s.radius_1, s.radius_2));
  }
  if (!(s.speed > 0.0)) throw InputError(fmt::format("impact speed {} m/s is invalid; allowed: > 0", s.speed));
  if (!(s.angle_deg >= 0.0 && s.angle_deg < 90.0)) {
    throw InputError(fmt::format("impact angle {} degrees is invalid; allowed: 0 <= angle < 90", s.angle_deg));
  }
  const Material& mat1 =
      model.materials.at(static_cast<std::size_t>(model.species.at(static_cast<std::size_t>(s.species_1)).material));
  const double m1 = sphere_mass(mat1.density, s.radius_1);
  double m2 = 0.0;
  if (!s.wall) {
    const Material& mat2 =
        model.materials.at(static_cast<std::size_t>(model.species.at(static_cast<std::size_t>(s.species_2)).material));
    m2 = sphere_mass(mat2.density, s.radius_2);
  }
  const double theta = s.angle_deg * std::numbers::pi / 180.0;
  const double vn = s.speed * std::cos(theta);
  const double vt = s.speed * std::sin(theta);

  // Time step: the estimate uses the parameters the engine will use for this pair.
  const PairEntry& entry =
      s.wall ? model.wall_entry(s.species_1, s.wall_material) : model.pair_entry(s.species_1, s.species_2);
  const double m_eff = s.wall ? m1 : m1 * m2 / (m1 + m2);
  double kn = entry.kn;
  if (model.per_contact_radii) {
    const double r_eff = s.wall ? s.radius_1 : s.radius_1 * s.radius_2 / (s.radius_1 + s.radius_2);
    kn = entry.at(r_eff, m_eff).kn;
  }
  const double tc = contact_duration_estimate(model.law, kn, m_eff, vn);
  const double dt = s.dt > 0.0 ? s.dt : tc / s.steps_per_contact;
  if (tc / dt < s.min_steps) {
    throw InputError(
        fmt::format("dt = {:g} s resolves this contact (about {:.3g} s at {:g} m/s) with only {:.1f} steps; "
                    "at least {:g} are required, i.e. dt <= {:.3g} s (100 steps: dt <= {:.3g} s)",
                    dt, tc, vn, tc / dt, s.min_steps, tc / s.min_steps, tc / 100.0));
  }

  System sys;
  EngineOptions opt;
  sys.model = model;
  opt.dt = dt;
  opt.integrator = s.integrator;
  opt.min_steps_per_contact = 0;  // checked above for this very contact
  opt.warn_steps_per_contact = 0;
  opt.threads = 1;
  // Start one step of free flight away from contact.
  const double gap = 1.5 * vn * dt;
  sys.particles.add(0, s.species_1, s.radius_1, m1, {0, 0, 0}, {vn, vt, 0});
  if (s.wall) {
    sys.walls.planes.push_back({{s.radius_1 + gap, 0, 0}, {-1, 0, 0}, s.wall_material, -1, "target"});
  } else {
    sys.particles.add(1, s.species_2, s.radius_2, m2, {s.radius_1 + s.radius_2 + gap, 0, 0});
  }
  opt.skin = 0.5 * std::min(s.radius_1, s.wall ? s.radius_1 : s.radius_2);
  Simulation sim(std::move(sys), opt);
  sim.setup();

  const Particles& P = sim.particles();
  auto state = [&]() {
    PairState st;
    if (s.wall) {
      const WallContact g = wall_contact(sim.walls().planes[0], P.pos[0], P.radius[0]);
      st.overlap = g.overlap;
      st.normal = g.normal;
      st.v_contact = -(P.vel[0] + cross(P.omega[0], P.radius[0] * g.normal));
    } else {
      const Vec3 d = P.pos[1] - P.pos[0];
      const double dist = norm(d);
      st.normal = d / dist;
      st.overlap = P.radius[0] + P.radius[1] - dist;
      st.v_contact = (P.vel[1] + cross(P.omega[1], -P.radius[1] * st.normal)) -
                     (P.vel[0] + cross(P.omega[0], P.radius[0] * st.normal));
    }
    return st;
  };

  const PairState before = state();
  const Vec3 vt_before = tangential_part(before.v_contact, before.normal);
  const Vec3 v1_before = P.vel[0];
  CollisionResult r;
  r.dt = dt;
  r.estimated_contact_time = tc;
  bool touched = false;
  double t_enter = 0.0, t_exit = 0.0;
  double prev_overlap = before.overlap, prev_time = sim.time();
  const long max_steps = static_cast<long>(50.0 * tc / dt) + 100;
  for (long k = 0; k < max_steps; ++k) {
    sim.step();
    ++r.steps;
    const PairState st = state();
    const double t = sim.time();
    if (!touched && st.overlap > 0.0) {
      touched = true;
      t_enter = prev_time + (t - prev_time) * (-prev_overlap) / (st.overlap - prev_overlap);
    }
    if (touched) r.max_overlap = std::max(r.max_overlap, st.overlap);
    if (touched && st.overlap <= 0.0) {
      t_exit = prev_time + (t - prev_time) * prev_overlap / (prev_overlap - st.overlap);
      const double vn_after = dot(st.v_contact, st.normal);
      r.restitution = vn_after / dot(before.v_contact, before.normal) * -1.0;
      r.contact_time = t_exit - t_enter;
      const double vt_mag = norm(vt_before);
      if (vt_mag > 0.0) {
        const Vec3 vt_after = tangential_part(st.v_contact, st.normal);
        r.tangential_restitution = -dot(vt_after, vt_before / vt_mag) / vt_mag;
      }
      r.omega_after = norm(P.omega[0]);
      r.tangential_velocity_change = norm(tangential_part(P.vel[0] - v1_before, st.normal));
      return r;
    }
    prev_overlap = st.overlap;
    prev_time = t;
  }
  throw SimulationError("the spheres did not separate within 50 contact times");
}

}  // namespace demix

#include <fmt/ranges.h>

#include "demix/contact/presets.hpp"

namespace demix {

int species_for_diameter(Preset& preset, double d) {
  if (!(d > 0.0) || !std::isfinite(d)) {
    throw InputError(fmt::format("diameter {} m is invalid; allowed: > 0 (in metres, e.g. 0.002)", d));
  }
  const int s = find_species_by_diameter(preset.model, d);
  if (s >= 0) return s;
  if (preset.name.starts_with("thesis")) {
    std::vector<std::string> allowed;
    for (const auto& sp : preset.model.species) allowed.push_back(fmt::format("{:g}", sp.diameter));
    throw InputError(
        fmt::format("preset '{}' is a published table for fixed species; diameter {:g} m is not one of them; "
                    "allowed: {} (m); use a glass-* preset for other sizes",
                    preset.name, d, fmt::join(allowed, ", ")));
  }
  ContactModel& m = preset.model;
  m.species.push_back({fmt::format("{:g}mm", d * 1e3), m.species.front().material, d, 0.0});
  m.build();
  return m.n_species() - 1;
}

}  // namespace demix
