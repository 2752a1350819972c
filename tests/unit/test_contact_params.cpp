// Pair parameters from material properties [3.13] against Tables 3.1 and 3.2, and alpha(e).
#include <gtest/gtest.h>

#include <cmath>

#include "demix/contact/presets.hpp"
#include "demix/contact/restitution.hpp"
#include "demix/core/error.hpp"

using namespace demix;

namespace {

struct Row {
  double da, db, kn, kt, eta_n, eta_t;
};
constexpr Row kHard[] = {{2e-3, 2e-3, 1.18e9, 1.56e9, 7.83, 8.99},
                         {3e-3, 3e-3, 1.45e9, 1.91e9, 15.93, 18.27},
                         {2e-3, 3e-3, 1.30e9, 1.71e9, 10.19, 11.68}};
constexpr Row kSoft[] = {{2e-3, 2e-3, 1.57e6, 2.06e6, 2.85e-1, 3.26e-1},
                         {3e-3, 3e-3, 1.92e6, 2.52e6, 5.79e-1, 6.64e-1},
                         {2e-3, 3e-3, 1.72e6, 2.26e6, 3.70e-1, 4.24e-1}};

void expect_stiffness_matches(const std::string& preset, const Row (&table)[3]) {
  const Preset p = make_preset(preset);
  for (const Row& r : table) {
    const int a = find_species_by_diameter(p.model, r.da), b = find_species_by_diameter(p.model, r.db);
    const PairParams q = p.model.table_params(a, b, false);
    EXPECT_NEAR(q.kn / r.kn, 1.0, 0.015) << preset << " kn " << r.da << "-" << r.db;
    EXPECT_NEAR(q.kt / r.kt, 1.0, 0.015) << preset << " kt " << r.da << "-" << r.db;
    EXPECT_DOUBLE_EQ(q.mu, 0.4);
  }
}

void expect_verbatim(const std::string& preset, const Row (&table)[3]) {
  const Preset p = make_preset(preset);
  for (const Row& r : table) {
    const int a = find_species_by_diameter(p.model, r.da), b = find_species_by_diameter(p.model, r.db);
    for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
      const PairParams q = p.model.table_params(x, y, false);
      EXPECT_DOUBLE_EQ(q.kn, r.kn);
      EXPECT_DOUBLE_EQ(q.kt, r.kt);
      EXPECT_NEAR(q.eta_n, r.eta_n, 1e-12 * r.eta_n);
      EXPECT_NEAR(q.eta_t, r.eta_t, 1e-12 * r.eta_t);
    }
  }
}

}  // namespace

TEST(ContactParams, MaterialPresetsReproduceTableStiffness) {
  expect_stiffness_matches("glass-hard", kHard);
  expect_stiffness_matches("glass-soft", kSoft);  // E divided by 751
}

TEST(ContactParams, ThesisPresetsAreTablesVerbatim) {
  expect_verbatim("thesis-hard", kHard);
  expect_verbatim("thesis-soft", kSoft);
}

TEST(ContactParams, TableDampingImpliesAlphaNearPointZeroNineNine) {
  // SPEC §1.4: the tables' damping equals ≈ 0.099 sqrt(m_eff k) for every pair.
  for (const char* name : {"thesis-hard", "thesis-soft"}) {
    const Preset p = make_preset(name);
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) EXPECT_NEAR(p.model.pair_entry(a, b).alpha_n, 0.099, 0.002) << name;
    }
  }
}

TEST(Restitution, LinearDashpotMatchesClosedForm) {
  // Linear spring–dashpot with η = α sqrt(m k): damping ratio ζ = α/2 and, with an attractive
  // tail allowed, e = exp(−π ζ / sqrt(1 − ζ²)) exactly; contact time π / (ω0 sqrt(1 − ζ²)).
  for (double e : {0.5, 0.7, 0.9, 0.99}) {
    const double alpha = solve_alpha(ContactLaw::linear_spring_dashpot, e, false);
    const double l = std::log(e);
    const double zeta = -l / std::sqrt(M_PI * M_PI + l * l);
    EXPECT_NEAR(alpha, 2.0 * zeta, 1e-6) << e;
    const auto c = dimensionless_collision(ContactLaw::linear_spring_dashpot, alpha, false);
    EXPECT_NEAR(c.contact_time, M_PI / std::sqrt(1 - zeta * zeta), 1e-6);
  }
}

TEST(Restitution, HertzTsujiAlphaForPointNine) {
  // SPEC §1.4: α(0.9) ≈ 0.075 (attractive tail allowed) and ≈ 0.077 (normal force clamped).
  const double a = solve_alpha(ContactLaw::hertz_mindlin_tsuji, 0.9, false);
  const double ac = solve_alpha(ContactLaw::hertz_mindlin_tsuji, 0.9, true);
  EXPECT_NEAR(a, 0.075, 0.002);
  EXPECT_NEAR(ac, 0.077, 0.002);
  EXPECT_GT(ac, a);
  EXPECT_NEAR(dimensionless_collision(ContactLaw::hertz_mindlin_tsuji, a, false).restitution, 0.9, 1e-9);
  // Undamped Hertz contact time in units t* = δ*/v0, from energy conservation:
  // τ = 2 (5/4)^{2/5} (2/5) B(2/5, 1/2) ≈ 3.218 (SPEC §1.5 rounds it to 3.21).
  const double tau = 2.0 * std::pow(1.25, 0.4) * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  EXPECT_NEAR(dimensionless_collision(ContactLaw::hertz_mindlin_tsuji, 0.0, false).contact_time, tau, 1e-6);
  EXPECT_NEAR(dimensionless_collision(ContactLaw::hertz_mindlin_tsuji, 0.0, false).restitution, 1.0, 1e-9);
}

TEST(Restitution, RejectsImpossibleRestitution) {
  EXPECT_THROW(solve_alpha(ContactLaw::hertz_mindlin_tsuji, 1.2, false), InputError);
  EXPECT_THROW(solve_alpha(ContactLaw::hertz_mindlin_tsuji, 0.0, false), InputError);
  EXPECT_THROW(make_preset("glass-medium"), InputError);
}
