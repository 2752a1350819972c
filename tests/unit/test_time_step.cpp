// The time-step rule (SPEC §1.5) uses the shortest contact the size distribution can produce:
// radii at the ends of each species' polydispersity range, every species pair, prescribed
// particles and walls, with the stiffness the engine applies. Checked against a brute-force
// minimum over a grid of radii and against collisions simulated by the engine.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "demix/contact/collision.hpp"
#include "demix/contact/presets.hpp"
#include "demix/contact/time_step.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"

using namespace demix;
using Partner = ContactCase::Partner;

namespace {

double mass(const ContactModel& m, int s, double r) {
  const Species& sp = m.species[static_cast<std::size_t>(s)];
  return 4.0 / 3.0 * M_PI * m.materials[static_cast<std::size_t>(sp.material)].density * r * r * r;
}

/// Hertz or linear duration of one contact, computed here from the pair entry as the engine's
/// Simulation::params does: table k_n, or k_n sqrt(R_eff / R_eff,table) per contact.
double reference_duration(const ContactModel& m, const PairEntry& e, double r_eff, double m_eff, double v) {
  const double kn = m.per_contact_radii ? e.kn * std::sqrt(r_eff / e.r_eff) : e.kn;
  if (m.law == ContactLaw::linear_spring_dashpot) return M_PI * std::sqrt(m_eff / kn);
  return 3.21 * std::pow(m_eff / kn, 0.4) * std::pow(v, -0.2);
}

/// Brute force: the shortest contact over a grid of radii inside every species' range (all
/// species free, as a model on its own), and every species on every wall material.
double brute_force_shortest(const ContactModel& m, double v, int n = 41) {
  double best = INFINITY;
  auto grid = [&](int s, int k) {
    const Species& sp = m.species[static_cast<std::size_t>(s)];
    return sp.mean_radius() * (1.0 - sp.polydispersity + 2.0 * sp.polydispersity * k / (n - 1));
  };
  for (int a = 0; a < m.n_species(); ++a) {
    for (int i = 0; i < n; ++i) {
      const double ra = grid(a, i), ma = mass(m, a, ra);
      for (int b = 0; b < m.n_species(); ++b) {
        for (int j = 0; j < n; ++j) {
          const double rb = grid(b, j), mb = mass(m, b, rb);
          best = std::min(best, reference_duration(m, m.pair_entry(a, b), ra * rb / (ra + rb), ma * mb / (ma + mb), v));
        }
      }
      for (int w : m.wall_materials) best = std::min(best, reference_duration(m, m.wall_entry(a, w), ra, ma, v));
    }
  }
  return best;
}

ContactModel with_species(ContactModel m, std::vector<Species> species, bool per_contact) {
  m.species = std::move(species);
  m.overrides.clear();
  m.per_contact_radii = per_contact;
  m.build();
  return m;
}

/// The engine's measured duration of the collision `c` describes (head-on, sphere–sphere or
/// sphere–wall), with the given steps per contact.
CollisionResult collide(const ContactModel& m, const ContactCase& c, double v, double steps) {
  CollisionSetup s;
  s.species_1 = c.species_a;
  s.radius_1 = c.radius_a;
  s.wall = c.partner == Partner::wall;
  if (s.wall) {
    s.wall_material = c.species_b;
  } else {
    s.species_2 = c.species_b;
    s.radius_2 = c.radius_b;
  }
  s.speed = v;
  s.steps_per_contact = steps;
  s.min_steps = 5;
  return simulate_collision(m, s);
}

}  // namespace

TEST(TimeStep, GlassSoftAtTheDissertationStepResolvesTheSmallestPairWith8Point3StepsNot9Point5) {
  // glass-soft at dt = 1e-5 s, 0.5 m/s: the mean 2 mm pair (R = 1 mm) is resolved with 9.45
  // steps, which the rule used to report ("9.5"). With radii uniform in R (1 ± 0.1) the
  // smallest pair (R = 0.9 mm) keeps the table k_n but has 0.9³ of the mass:
  // 9.45 · 0.9^{6/5} = 8.33 steps (the engine's collision of that pair lasts 8.4 steps, the
  // damping lengthening it by 1 %).
  System sys;
  EngineOptions opt;
  sys.model = make_preset("glass-soft").model;
  opt.dt = 1e-5;
  const PairEntry& e = sys.model.pair_entry(0, 0);
  const double mean_steps = contact_duration_estimate(sys.model.law, e.kn, e.m_eff, 0.5) / opt.dt;
  EXPECT_NEAR(mean_steps, 9.45, 0.01);
  Simulation sim(std::move(sys), opt);
  const double steps = sim.steps_per_shortest_contact(0.5);
  EXPECT_NEAR(steps, 8.33, 0.01);
  EXPECT_NEAR(steps / mean_steps, std::pow(0.9, 1.2), 1e-12);
  EXPECT_NEAR(steps, brute_force_shortest(sim.model(), 0.5) / sim.dt(), 1e-9);

  // The engine's collision of the two smallest 2 mm spheres at this very dt.
  CollisionSetup c;
  c.radius_1 = c.radius_2 = 0.9e-3;
  c.speed = 0.5;
  c.dt = 1e-5;
  c.min_steps = 5;
  const CollisionResult r = simulate_collision(sim.model(), c);
  EXPECT_NEAR(r.contact_time / c.dt, 8.4, 0.1);
  EXPECT_LT(r.contact_time / c.dt, 9.0);
}

TEST(TimeStep, ShortestContactIsTheBruteForceMinimumOverTheRadii) {
  // Every preset in table and per-contact mode; a wide size ratio (1 mm and 6 mm, ±20 %) where,
  // per contact, the shortest contact is not at the smallest radii of both; the linear law.
  std::vector<std::pair<std::string, ContactModel>> models;
  for (const std::string& name : preset_names()) {
    for (bool per_contact : {false, true}) {
      models.emplace_back(name + (per_contact ? " per-contact" : ""), make_preset(name, false, per_contact).model);
    }
  }
  const ContactModel soft = make_preset("glass-soft").model;
  for (bool per_contact : {false, true}) {
    models.emplace_back(std::string("1 mm + 6 mm") + (per_contact ? " per-contact" : ""),
                        with_species(soft, {{"1mm", 0, 1e-3, 0.2}, {"6mm", 0, 6e-3, 0.2}}, per_contact));
    ContactModel linear = soft;
    linear.law = ContactLaw::linear_spring_dashpot;
    linear.species[0].polydispersity = 0.3;
    linear.build();
    models.emplace_back(std::string("linear") + (per_contact ? " per-contact" : ""),
                        with_species(linear, linear.species, per_contact));
  }
  for (const auto& [name, m] : models) {
    for (double v : {0.05, 0.5}) {
      const ContactCase c = shortest_contact_case(m, v);
      const double brute = brute_force_shortest(m, v);
      EXPECT_NEAR(c.duration / brute, 1.0, 1e-12) << name << " v = " << v << ": " << c.describe(m);
      EXPECT_LE(c.duration, brute * (1 + 1e-12)) << name;
      // The returned case is consistent with the reference at its own radii.
      const double r_eff =
          c.partner == Partner::wall ? c.radius_a : c.radius_a * c.radius_b / (c.radius_a + c.radius_b);
      const PairEntry& e =
          c.partner == Partner::wall ? m.wall_entry(c.species_a, c.species_b) : m.pair_entry(c.species_a, c.species_b);
      EXPECT_NEAR(reference_duration(m, e, r_eff, c.m_eff, v) / c.duration, 1.0, 1e-12) << name;
    }
  }
  // Per contact, with 1 mm and 6 mm spheres the shortest 1 mm–6 mm contact is at the largest 6 mm
  // radius (m_eff saturates at the 1 mm mass while R_eff still grows), not at the smallest.
  const ContactModel wide = with_species(soft, {{"1mm", 0, 1e-3, 0.2}, {"6mm", 0, 6e-3, 0.2}}, true);
  const ContactCase lo = contact_case(wide, Partner::particle, 0, 1, 0.4e-3, 2.4e-3, 0.5);
  const ContactCase hi = contact_case(wide, Partner::particle, 0, 1, 0.4e-3, 3.6e-3, 0.5);
  EXPECT_LT(hi.duration, lo.duration);
}

TEST(TimeStep, TheShortestContactIsTheEnginesCollision) {
  // The limiting contact of each case, collided by the engine at 200 steps per contact, lasts
  // the predicted time within the formula's accuracy (+1.3 %: damping and 3.21 vs 3.218), and
  // shorter than the mean pair's collision by the predicted ratio.
  const ContactModel soft = make_preset("glass-soft").model;
  // Soft grains on a wall of hard glass: the wall contact limits.
  ContactModel hard_wall = soft;
  hard_wall.materials.push_back(glass(1.0));
  hard_wall.wall_materials = {1};
  hard_wall.build();
  ContactModel linear = soft;
  linear.law = ContactLaw::linear_spring_dashpot;
  linear.build();
  struct Case {
    std::string name;
    ContactModel model;
    Partner expected;
  };
  const ContactModel hard_per_contact = make_preset("glass-hard", false, true).model;
  const std::vector<Case> cases = {{"glass-soft", soft, Partner::particle},
                                   {"thesis-soft", make_preset("thesis-soft").model, Partner::particle},
                                   {"glass-hard per-contact", hard_per_contact, Partner::particle},
                                   {"hard wall", hard_wall, Partner::wall},
                                   {"linear", linear, Partner::particle}};
  for (const Case& k : cases) {
    const double v = 0.3;
    const ContactCase c = shortest_contact_case(k.model, v);
    EXPECT_EQ(c.partner, k.expected) << k.name << ": " << c.describe(k.model);
    EXPECT_NEAR(c.radius_a, 0.9e-3, 1e-15) << k.name;  // the smallest 2 mm sphere
    const CollisionResult r = collide(k.model, c, v, 200);
    EXPECT_NEAR(r.contact_time / c.duration, 1.0, 0.02) << k.name << ": " << c.describe(k.model);
    // The same contact between mean particles.
    ContactCase mean = c;
    mean.radius_a = 1e-3;
    mean.radius_b = c.partner == Partner::wall ? 0.0 : 1e-3;
    const ContactCase m = contact_case(k.model, c.partner, c.species_a, c.species_b, mean.radius_a, mean.radius_b, v);
    const CollisionResult rm = collide(k.model, m, v, 200);
    // (0.3 % apart for the tables: their η is fixed at the mean mass, a slightly larger damping
    // ratio for the lighter pair lengthens its contact a little)
    EXPECT_NEAR(r.contact_time / rm.contact_time, c.duration / m.duration, 0.004) << k.name;
    EXPECT_LT(r.contact_time, 0.92 * rm.contact_time) << k.name;
  }
}

TEST(TimeStep, PrescribedSpeciesMeetOnlyFreeParticles) {
  // Soft grains on 10 mm glued beads of hard glass: a grain on a fixed bead (m_eff = m_grain,
  // R_eff near the grain's radius, twice the soft modulus) is the shortest contact; two beads
  // never collide (both prescribed), although as free particles of the model alone their pair
  // would be shorter still.
  ContactModel m = make_preset("glass-soft").model;
  m.materials.push_back(glass(1.0));
  m.species.push_back({"glued", 1, 10e-3, 0.1});
  m.build();
  SpeciesRoles roles;
  roles.free = {1, 1, 0};
  roles.prescribed = {0, 0, 1};
  const ContactCase alone = shortest_contact_case(m, 0.5);
  EXPECT_EQ(alone.species_a, 2);
  const ContactCase c = shortest_contact_case(m, 0.5, roles);
  EXPECT_EQ(c.partner, Partner::prescribed) << c.describe(m);
  EXPECT_EQ(c.species_a, 0);
  EXPECT_EQ(c.species_b, 2);
  EXPECT_NEAR(c.m_eff, mass(m, 0, 0.9e-3), 1e-18);
  EXPECT_EQ(c.describe(m), "2mm (R = 0.9 mm) on a fixed glued (R = 4.5 mm)");

  // The roles of a particle set.
  Particles p;
  p.add(0, 0, 1e-3, 1e-5, {});
  p.add(1, 2, 1e-3, 1e-5, {}, {}, {}, 0);
  const SpeciesRoles r = species_roles(p, 3);
  EXPECT_EQ(r.free, (std::vector<char>{1, 0, 0}));
  EXPECT_EQ(r.prescribed, (std::vector<char>{0, 0, 1}));
}

TEST(TimeStep, MessagesNameTheLimitingPairAndRadii) {
  auto system = [](double dt) {
    System sys;
    EngineOptions opt;
    sys.model = make_preset("glass-soft").model;
    opt.dt = dt;
    opt.threads = 1;
    sys.domain.hi = {0.01, 0.01, 0.01};
    sys.particles.add(0, 0, 1e-3, sphere_mass(2520, 1e-3), {0.003, 0.005, 0.005});
    sys.particles.add(1, 1, 1.5e-3, sphere_mass(2520, 1.5e-3), {0.007, 0.005, 0.005});
    Simulation sim(std::move(sys), opt);
    return sim;
  };
  std::vector<std::string> warnings;
  Simulation ok = system(1e-5);  // 8.33 steps: a warning (< 20), no refusal
  ok.set_warning_sink([&](const std::string& w) { warnings.push_back(w); });
  ASSERT_NO_THROW(ok.setup());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("2mm (R = 0.9 mm) on 2mm (R = 0.9 mm)"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("with 8.3 steps"), std::string::npos) << warnings[0];

  Simulation bad = system(1.2e-5);  // 6.9 steps: refused
  bad.set_warning_sink([](const std::string&) {});
  try {
    bad.setup();
    FAIL() << "dt = 1.2e-5 s was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2mm (R = 0.9 mm) on 2mm (R = 0.9 mm)"), std::string::npos) << what;
    EXPECT_NE(what.find("only 6.9 steps"), std::string::npos) << what;
  }
}
