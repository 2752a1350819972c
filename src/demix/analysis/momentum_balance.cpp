#include "demix/analysis/momentum_balance.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

namespace demix::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

/// Central differences of q over the bin centres c (one-sided at the ends); NaN where a
/// neighbour is NaN.
std::vector<double> gradient(const std::vector<double>& q, const std::vector<double>& c) {
  const std::size_t n = q.size();
  std::vector<double> g(n, kNaN);
  if (n < 2) return g;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
    g[k] = (q[b] - q[a]) / (c[b] - c[a]);
  }
  return g;
}

/// The momentum balance along the binned axis a for each component b (docs/analysis.md, "Momentum
/// balance"), in a time window of `frames` frames spanning `span` seconds:
///   ∂_t⟨ρ v_b⟩ + ∂_a(σ^c_ab + σ^k_ab + F^mean_ab + F^species_ab + F^corr_ab) − ρ_m f g_b = residual_b,
/// with ⟨ρ v_a v_b⟩ = F^mean + σ^k + F^species + F^corr the whole momentum flux of the particles:
/// F^mean = ρ_m f v̄_a v̄_b (the mean flow), σ^k [3.18] about each species' snapshot mean,
/// F^species = ρ_m Σ_s f_s Δv_s,a Δv_s,b (the species' relative motion [3.22]) and F^corr the
/// rest: the correlations in time of density and velocity that products of averages leave out.
void add_momentum_balance(Profiles& p, const Bins& bins, const ProfileOptions& o, const std::vector<Sym6>& flux_sum,
                          const std::vector<std::array<double, 3>>& first,
                          const std::vector<std::array<double, 3>>& last, double frames, double span) {
  static constexpr int idx[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
  const std::size_t nb = p.center.size();
  const int a = static_cast<int>(bins.axis);
  const auto ua = static_cast<std::size_t>(a);
  const double rho = o.density;
  const char* xyz = "xyz";
  for (int b = 0; b < 3; ++b) {
    const auto c = static_cast<std::size_t>(idx[a][b]);
    const auto ub = static_cast<std::size_t>(b);
    std::vector<double> sc(nb), sk(nb), mean(nb), species(nb), corr(nb), body(nb), dt(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      const double vbin = bins.volume(static_cast<int>(k)), f = p.mix.f[k];
      const bool occupied = f > 0.0;
      const double whole = rho * flux_sum[k][c] / (frames * vbin);  // ⟨ρ v_a v_b⟩
      sc[k] = p.mix.sigma_c[k][c];
      sk[k] = occupied ? p.mix.sigma_k[k][c] : 0.0;
      mean[k] = occupied ? rho * f * p.mix.vel[k][ua] * p.mix.vel[k][ub] : 0.0;
      species[k] = 0.0;
      for (const SpeciesProfile& s : p.species) {
        if (!(s.f[k] > 0.0) || !std::isfinite(s.vel[k][ua])) continue;
        species[k] += rho * s.f[k] * (s.vel[k][ua] - p.mix.vel[k][ua]) * (s.vel[k][ub] - p.mix.vel[k][ub]);
      }
      corr[k] = whole - sk[k] - mean[k] - species[k];
      body[k] = rho * (occupied ? f : 0.0) * o.gravity[b];
      dt[k] = span > 0.0 ? rho * (last[k][ub] - first[k][ub]) / (vbin * span) : 0.0;
    }
    const std::string ab = fmt::format("{}{}", xyz[a], xyz[b]), da = fmt::format("_d{}", xyz[a]);
    std::vector<std::vector<double>> terms{gradient(sc, p.center), gradient(sk, p.center), gradient(mean, p.center),
                                           gradient(species, p.center), gradient(corr, p.center)};
    std::vector<double> residual(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      residual[k] = dt[k] - body[k];
      for (const auto& t : terms) residual[k] += t[k];
    }
    p.extra.emplace_back("dsigma_c_" + ab + da, std::move(terms[0]));
    p.extra.emplace_back("dsigma_k_" + ab + da, std::move(terms[1]));
    p.extra.emplace_back("dflux_mean_" + ab + da, std::move(terms[2]));
    p.extra.emplace_back("dflux_species_" + ab + da, std::move(terms[3]));
    p.extra.emplace_back("dflux_corr_" + ab + da, std::move(terms[4]));
    p.extra.emplace_back(fmt::format("body_{}", xyz[b]), std::move(body));
    p.extra.emplace_back(fmt::format("dmomentum_{}_dt", xyz[b]), std::move(dt));
    p.extra.emplace_back(fmt::format("balance_residual_{}", xyz[b]), std::move(residual));
  }
}

}  // namespace demix::analysis
