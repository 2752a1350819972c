// Shells and r–z cells in the polar frame (SPEC §2.2: u = streamwise θ, v = radial r, w = vertical
// z; docs/analysis.md "Frames of the columns"): each particle's velocity is taken in its own local
// basis (e_θ, e_r, e_z) before the means [3.17], fluctuations [3.18], T [3.19], mixture [3.21],
// fluxes [3.22] and kinetic stress; each contact's F ⊗ l in the basis at its contact point [6.23].
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "demix/analysis/profiles.hpp"

using demix::Vec3;
using namespace demix::analysis;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 2520.0;

void add(Frame& f, std::int64_t id, int species, double r, const Vec3& x, const Vec3& v) {
  f.id.push_back(id);
  f.species.push_back(species);
  f.motion.push_back(-1);
  f.radius.push_back(r);
  f.pos.push_back(x);
  f.vel.push_back(v);
  f.omega.push_back({});
}

Vec3 e_r(double th) { return {std::cos(th), std::sin(th), 0.0}; }
Vec3 e_theta(double th) { return {-std::sin(th), std::cos(th), 0.0}; }

/// The angular range of the data: a full circle, or a sector near θ = 0 as in a sector run.
struct Turn {
  double th0, th1;
  const char* name;
};
constexpr Turn kTurns[] = {{0.0, 2.0 * kPi, "full circle"}, {0.0, 0.1, "sector 0 < theta < 0.1"}};

/// Four shells 10 mm wide from r = 60 mm about the z axis (height 20 mm); with `cells`, r–z cells
/// of two 10 mm rows in z.
ProfileOptions shells(const Turn& t, bool cells) {
  ProfileOptions o;
  o.bins.axis = Axis::r;
  o.bins.n = 4;
  o.bins.lo = 0.06;
  o.bins.hi = 0.10;
  o.bins.extent = 0.02;
  o.bins.turn_fraction = (t.th1 - t.th0) / (2.0 * kPi);
  if (cells) {
    o.bins.n2 = 2;
    o.bins.axis2 = Axis::z;
    o.bins.lo2 = 0.0;
    o.bins.hi2 = 0.02;
  }
  o.density = kRho;
  return o;
}

const std::vector<double>& extra(const Profiles& p, const std::string& name) {
  for (const auto& [n, col] : p.extra)
    if (n == name) return col;
  throw std::runtime_error("no column " + name);
}

std::string where(const Turn& t, bool cells, std::size_t k) {
  return std::string(t.name) + (cells ? ", r-z cell " : ", shell ") + std::to_string(k);
}

}  // namespace

// Rigid rotation v = Ω × x of two species on rings at the shells' centres (so that every
// particle of a shell has the same r): in the polar frame every fluctuation vanishes, so T = 0
// for each species and the mixture, the radial flux is 0 and ū = Ω r, to round-off. (In the
// Cartesian frame of the unchanged code the mean rotation counted as fluctuation: T_mix =
// Ω² r² / 3 over a full circle.)
TEST(PolarFrame, RigidRotationHasNoTemperatureNoRadialFlux) {
  const double Om = 0.7;
  for (const Turn& turn : kTurns)
    for (const bool cells : {false, true}) {
      std::mt19937_64 rng(3);
      std::uniform_real_distribution<double> th(turn.th0, turn.th1), zz(0.002, 0.018);
      Dataset d;
      d.species_names = {"small", "large"};
      for (int frame = 0; frame < 2; ++frame) {
        Frame f;
        f.time = 0.1 * frame;
        std::int64_t id = 0;
        for (int k = 0; k < 4; ++k)
          for (int i = 0; i < 600; ++i) {
            const double r = 0.065 + 0.01 * k, t = th(rng);
            const Vec3 x = r * e_r(t) + Vec3{0, 0, zz(rng)};
            add(f, id++, i % 2, i % 2 ? 1.5e-3 : 1e-3, x, cross(Vec3{0, 0, Om}, x));
          }
        d.frames.push_back(f);
      }
      const ProfileOptions o = shells(turn, cells);
      const Profiles p = compute_profiles(d, o);
      ASSERT_EQ(p.species.size(), 2u);
      for (std::size_t k = 0; k < p.center.size(); ++k) {
        const double U = Om * p.center[k];
        for (const SpeciesProfile* s : {&p.species[0], &p.species[1], &p.mix}) {
          const std::string at = where(turn, cells, k) + ", " + s->name;
          EXPECT_LT(std::fabs(s->T[k]), 1e-30) << at;
          for (double c : s->corr[k]) EXPECT_LT(std::fabs(c), 1e-30) << at;
          for (double c : s->sigma_k[k]) EXPECT_LT(std::fabs(c), 1e-26) << at;
          EXPECT_NEAR(s->vel[k][0], U, 1e-13 * U) << at;        // u: streamwise θ
          EXPECT_LT(std::fabs(s->vel[k][1]), 1e-13 * U) << at;  // v: radial
          EXPECT_EQ(s->vel[k][2], 0.0) << at;
        }
        for (const SpeciesProfile& s : p.species)
          for (double c : s.flux[k]) EXPECT_LT(std::fabs(c), 1e-13 * s.f[k] * U) << where(turn, cells, k) << s.name;
        // The polar means of the mixture are the columns u_theta and u_r as well.
        EXPECT_EQ(extra(p, "u_theta")[k], p.mix.vel[k][0]);
        EXPECT_EQ(extra(p, "u_r")[k], p.mix.vel[k][1]);
      }
    }
}

namespace {

/// One species' generated flow in the polar frame: mean (U(r), V, 0) plus Gaussian fluctuations
/// with covariance L Lᵀ in (u, v, w) = (θ, r, z).
struct SpeciesFlow {
  double radius, V;
  double L[3][3];
  double C(int a, int b) const {
    double c = 0;
    for (int k = 0; k < 3; ++k) c += L[a][k] * L[b][k];
    return c;
  }
};

double U_of(double r) { return 0.7 * r - 20.0 * (r - 0.06) * (r - 0.06); }  // a sheared azimuthal flow, m/s

/// What the test knows of one (cell, species): Σ w, Σ w², the weighted means and covariance of
/// the generated polar components (population form, as [3.17], [3.18]).
struct Direct {
  double sw = 0, sw2 = 0;
  double m[3] = {}, c[3][3] = {};
};

}  // namespace

// A synthetic polar shear flow u(r) = U(r) with species-dependent mean radial velocities and
// fluctuation covariances (different variances and u'v' per species) on rings at the shells'
// centres, spheres wholly inside their cell: per species the code recovers exactly (1e-12) the
// volume-weighted sample means and covariance of the generated polar components, and within 5
// standard errors the generating ones: ū = U(r), v̄ = V_s, ⟨u'v'⟩, T, σ^k_s = ρ f_s ⟨v'v'⟩_s, the
// mixture's σ^k_θr = ρ Σ f_s ⟨u'v'⟩_s and the radial relative flux f_s (v̄_s − v̄_mix) [3.22].
TEST(PolarFrame, SyntheticShearFlowRecoveredPerSpecies) {
  const SpeciesFlow flows[2] = {
      {1.0e-3, 2.0e-3, {{0.010, 0, 0}, {0.004, 0.006, 0}, {0, 0.002, 0.005}}},
      {1.5e-3, -3.0e-3, {{0.006, 0, 0}, {0.002, 0.004, 0}, {0.001, 0, 0.003}}},
  };
  // Particles per species and cell; they overlap freely (the fields do not look at overlaps, and
  // many samples keep the sampling error small), so that f exceeds 1 in the sector.
  const int n_per = 3000;
  for (const Turn& turn : kTurns)
    for (const bool cells : {false, true}) {
      const ProfileOptions o = shells(turn, cells);
      const int ncell = o.bins.count();
      std::mt19937_64 rng(17);
      std::uniform_real_distribution<double> th(turn.th0, turn.th1), uni(0.0, 1.0);
      std::normal_distribution<double> g(0.0, 1.0);
      Dataset d;
      d.species_names = {"small", "large"};
      Frame f;
      std::vector<Direct> direct(static_cast<std::size_t>(2 * ncell));
      std::int64_t id = 0;
      for (int cell = 0; cell < ncell; ++cell) {
        const int k1 = cells ? cell / 2 : cell, k2 = cells ? cell % 2 : 0;
        const double r = o.bins.center(k1);
        for (int s = 0; s < 2; ++s)
          for (int i = 0; i < n_per; ++i) {
            const SpeciesFlow& fl = flows[s];
            const double R = fl.radius * (0.9 + 0.2 * uni(rng)), t = th(rng);
            // Wholly inside the cell's z range (cells) or the shells' height.
            const double zlo = cells ? 0.01 * k2 : 0.0, z = zlo + R + (0.01 * (cells ? 1 : 2) - 2 * R) * uni(rng);
            const double zeta[3] = {g(rng), g(rng), g(rng)};
            double q[3] = {U_of(r), fl.V, 0.0};
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) q[a] += fl.L[a][b] * zeta[b];
            const Vec3 x = r * e_r(t) + Vec3{0, 0, z};
            add(f, id++, s, R, x, q[0] * e_theta(t) + q[1] * e_r(t) + Vec3{0, 0, q[2]});
            Direct& D = direct[static_cast<std::size_t>(cell * 2 + s)];
            const double w = 4.0 / 3.0 * kPi * R * R * R;
            D.sw += w;
            D.sw2 += w * w;
            for (int a = 0; a < 3; ++a) {
              D.m[a] += w * q[a];
              for (int b = 0; b < 3; ++b) D.c[a][b] += w * q[a] * q[b];
            }
          }
      }
      for (Direct& D : direct)
        for (int a = 0; a < 3; ++a) D.m[a] /= D.sw;
      for (Direct& D : direct)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) D.c[a][b] = D.c[a][b] / D.sw - D.m[a] * D.m[b];
      d.frames.push_back(f);
      const Profiles p = compute_profiles(d, o);
      ASSERT_EQ(p.species.size(), 2u);
      constexpr int idx[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
      for (std::size_t k = 0; k < static_cast<std::size_t>(ncell); ++k) {
        const double vbin = o.bins.volume(static_cast<int>(k));
        double fs[2], fmix = 0, vmix = 0;
        for (std::size_t s = 0; s < 2; ++s) {
          fs[s] = direct[k * 2 + s].sw / vbin;  // [3.16], whole spheres
          fmix += fs[s];
          vmix += fs[s] * direct[k * 2 + s].m[1];
        }
        vmix /= fmix;  // [3.21]
        double uv_mix = 0, uv_mix_known = 0, uv_mix_se = 0, V_mix_known = 0, var_v[2];
        for (std::size_t s = 0; s < 2; ++s) {
          const SpeciesProfile& sp = p.species[s];
          const Direct& D = direct[k * 2 + s];
          const SpeciesFlow& fl = flows[s];
          const std::string at = where(turn, cells, k) + ", " + sp.name;
          const double neff = D.sw * D.sw / D.sw2;
          ASSERT_NEAR(sp.f[k], fs[s], 1e-12 * fs[s]) << at;
          // Exactly the sample statistics of the generated polar components.
          for (std::size_t a = 0; a < 3; ++a) EXPECT_NEAR(sp.vel[k][a], D.m[a], 1e-14) << at << " mean " << a;
          for (std::size_t c = 0; c < 6; ++c)
            EXPECT_NEAR(sp.corr[k][c], D.c[idx[c][0]][idx[c][1]], 1e-14) << at << " corr " << c;
          EXPECT_NEAR(sp.T[k], (D.c[0][0] + D.c[1][1] + D.c[2][2]) / 3.0, 1e-14) << at;
          EXPECT_NEAR(sp.flux[k][1], fs[s] * (D.m[1] - vmix), 1e-15) << at;
          EXPECT_NEAR(sp.sigma_k[k][1], kRho * fs[s] * D.c[1][1], 1e-12 * kRho * fs[s] * D.c[1][1]) << at;
          // And the generating flow, within 5 standard errors.
          const double r = p.center[k];
          EXPECT_NEAR(sp.vel[k][0], U_of(r), 5 * std::sqrt(fl.C(0, 0) / neff)) << at;
          EXPECT_NEAR(sp.vel[k][1], fl.V, 5 * std::sqrt(fl.C(1, 1) / neff)) << at;
          EXPECT_NEAR(sp.vel[k][2], 0.0, 5 * std::sqrt(fl.C(2, 2) / neff)) << at;
          for (int c = 0; c < 6; ++c) {
            const int a = idx[c][0], b = idx[c][1];
            const double se = std::sqrt((fl.C(a, a) * fl.C(b, b) + fl.C(a, b) * fl.C(a, b)) / neff);
            EXPECT_NEAR(sp.corr[k][static_cast<std::size_t>(c)], fl.C(a, b), 5 * se) << at << " corr " << c;
            if (c == 3) uv_mix_se += fs[s] * se;
          }
          double trC2 = 0;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) trC2 += fl.C(a, b) * fl.C(a, b);
          const double T = (fl.C(0, 0) + fl.C(1, 1) + fl.C(2, 2)) / 3.0;
          EXPECT_NEAR(sp.T[k], T, 5 * std::sqrt(2 * trC2 / neff) / 3.0) << at;
          uv_mix += fs[s] * D.c[0][1];
          uv_mix_known += fs[s] * fl.C(0, 1);
          V_mix_known += fs[s] * fl.V;
          var_v[s] = fl.C(1, 1) / neff;
        }
        V_mix_known /= fmix;
        const std::string at = where(turn, cells, k);
        // Mixture [3.21] and its kinetic stress σ^k_θr (column sigma_k_xy in shells).
        EXPECT_NEAR(p.mix.corr[k][3], uv_mix / fmix, 1e-14) << at;
        EXPECT_NEAR(p.mix.sigma_k[k][3], kRho * uv_mix, 1e-12 * std::fabs(kRho * uv_mix)) << at;
        EXPECT_NEAR(p.mix.sigma_k[k][3], kRho * uv_mix_known, 5 * kRho * uv_mix_se) << at;
        // Radial relative flux f_s (V_s − V_mix) within 5 standard errors (v̄_s − v̄_mix =
        // (f_o/f_mix)(v̄_s − v̄_o), o the other species); the streamwise one 0 likewise.
        for (std::size_t s = 0; s < 2; ++s) {
          const double fo = fs[1 - s] / fmix, known = fs[s] * (flows[s].V - V_mix_known);
          const double se = fs[s] * fo * std::sqrt(var_v[0] + var_v[1]);
          EXPECT_NEAR(p.species[s].flux[k][1], known, 5 * se) << at << ", " << p.species[s].name;
          const double se_u = fs[s] * fo * std::sqrt((flows[0].C(0, 0) + flows[1].C(0, 0)) / (0.9 * n_per));
          EXPECT_NEAR(p.species[s].flux[k][0], 0.0, 5 * se_u) << at << ", " << p.species[s].name;
        }
        EXPECT_NEAR(p.species[0].flux[k][1] + p.species[1].flux[k][1], 0.0, 1e-12 * std::fabs(p.species[0].flux[k][1]))
            << at;
        // Different temperatures per species, as generated (T_small / T_large ≈ 2.7).
        EXPECT_GT(p.species[0].T[k], 2.0 * p.species[1].T[k]) << at;
      }
    }
}

namespace {

/// Rings of M spheres at the shells' centres r_k (k = 0 … 3), species k % 2, over the angles of
/// `turn`, at height 5 mm; radial bonds between neighbouring rings at the same angle with normal
/// force N and tangential force T (on the inner particle: −N e_r − T e_θ), branch L e_r, contact
/// point at r_k + `point_at`.
Dataset bonded_rings(const Turn& turn, double N, double T, double point_at) {
  constexpr int M = 48;
  const double L = 0.01;
  Dataset d;
  d.species_names = {"small", "large"};
  Frame f;
  for (int k = 0; k < 4; ++k)
    for (int m = 0; m < M; ++m) {
      const double r = 0.065 + 0.01 * k, t = turn.th0 + (turn.th1 - turn.th0) * (m + 0.5) / M;
      add(f, k * M + m, k % 2, 1e-3, r * e_r(t) + Vec3{0, 0, 0.005}, {});
      if (k == 3) continue;
      Contact c;
      c.id_i = k * M + m;
      c.id_j = (k + 1) * M + m;
      c.force = -N * e_r(t) - T * e_theta(t);
      c.branch = L * e_r(t);
      c.point = (r + point_at) * e_r(t) + Vec3{0, 0, 0.005};
      f.contacts.push_back(c);
    }
  f.has_contacts = true;
  d.frames.push_back(f);
  return d;
}

}  // namespace

// Contact stress in the polar frame at each contact point: radial bonds carry σ_rr = M N L / V
// and σ_θr = M T L / (2V) (columns sigma_c_yy, sigma_c_xy), nothing in θθ, zz, θz, rz, for a full
// ring and for a sector near θ = 0 alike (in Cartesian components the same bonds give
// σ_yy = M N L / (2V) on a full ring and ≈ 0 in the sector). Branch spreading: the inner shells
// hold two half bonds; point assignment (contact point inside the inner particle's shell): shells
// 0–2 hold M bonds. Unlike pairs split half to each species [6.24, 6.25].
TEST(PolarFrame, ContactStressInTheLocalBasis) {
  constexpr int M = 48;
  const double N = 0.02, T = 0.005, L = 0.01;
  for (const Turn& turn : kTurns)
    for (const bool cells : {false, true})
      for (const StressMethod method : {StressMethod::branch, StressMethod::point}) {
        ProfileOptions o = shells(turn, cells);
        o.method = method;
        const Profiles p = compute_profiles(bonded_rings(turn, N, T, method == StressMethod::point ? 0.004 : 0.005), o);
        for (std::size_t k = 0; k < p.center.size(); ++k) {
          const std::string at = where(turn, cells, k) + (method == StressMethod::point ? " point" : " branch");
          const std::size_t k1 = cells ? k / 2 : k;
          const bool loaded_row = !cells || k % 2 == 0;  // the rings lie in the lower z row
          double bonds = 0;                              // bonds (or halves) in this cell
          if (loaded_row) {
            if (method == StressMethod::point)
              bonds = k1 < 3 ? M : 0;
            else
              bonds = (k1 == 0 || k1 == 3) ? 0.5 * M : M;
          }
          const double V = o.bins.volume(static_cast<int>(k));
          const double rr = bonds * N * L / V, tr = bonds * T * L / (2 * V), scale = M * N * L / V;
          const Sym6& s = p.mix.sigma_c[k];
          EXPECT_NEAR(s[0], 0.0, 1e-12 * scale) << at << " theta-theta";
          EXPECT_NEAR(s[1], rr, 1e-12 * scale) << at << " rr";
          EXPECT_NEAR(s[2], 0.0, 1e-12 * scale) << at << " zz";
          EXPECT_NEAR(s[3], tr, 1e-12 * scale) << at << " theta-r";
          EXPECT_NEAR(s[4], 0.0, 1e-12 * scale) << at << " theta-z";
          EXPECT_NEAR(s[5], 0.0, 1e-12 * scale) << at << " rz";
          for (const SpeciesProfile& sp : p.species) EXPECT_NEAR(sp.sigma_c[k][1], 0.5 * rr, 1e-12 * scale) << at;
        }
      }
}
