#include "demix/continuum/model1d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "demix/continuum/eigen.hpp"
#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

namespace {

double interpolate(const std::vector<double>& x, const std::vector<double>& v, double at) {
  if (at <= x.front()) return v.front();
  if (at >= x.back()) return v.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const auto i = static_cast<std::size_t>(it - x.begin());
  const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

// max |v_i| (written out: Eigen's vectorised lpNorm<Infinity> trips a GCC 12 false warning).
double max_abs(const Eigen::VectorXd& v) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) m = std::max(m, std::abs(v(i)));
  return m;
}

}  // namespace

double logistic(double x) {
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

StressProfile StressProfile::exponential(double a, double b, double rho) {
  if (!std::isfinite(a) || !std::isfinite(b))
    throw InputError(fmt::format("--sigma-k-exp {} {}: A and B must be finite numbers", a, b));
  if (!(rho > 0.0) || !std::isfinite(rho))
    throw InputError(fmt::format("--rho {}: the density must be > 0 (kg/m^3)", rho));
  StressProfile p;
  p.analytic_ = true;
  p.a_ = a;
  p.b_ = b;
  p.rho0_ = rho;
  return p;
}

StressProfile StressProfile::table(std::vector<double> y, std::vector<double> sigma, std::vector<double> rho,
                                   const std::string& source) {
  if (y.size() < 2) throw InputError(fmt::format("{}: a profile needs at least 2 bins, got {}", source, y.size()));
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]) || !std::isfinite(sigma[i]))
      throw InputError(fmt::format("{}: row {}: bin_center and sigma_k_yy must be finite", source, i + 1));
    if (!(rho[i] > 0.0) || !std::isfinite(rho[i]))
      throw InputError(fmt::format("{}: row {}: density {} kg/m^3 is not > 0", source, i + 1, rho[i]));
    if (i > 0 && !(y[i] > y[i - 1]))
      throw InputError(
          fmt::format("{}: row {}: bin_center {} does not increase (previous {})", source, i + 1, y[i], y[i - 1]));
  }
  StressProfile p;
  p.analytic_ = false;
  p.y_ = std::move(y);
  p.sigma_ = std::move(sigma);
  p.rho_ = std::move(rho);
  return p;
}

StressProfile StressProfile::read_csv(const std::string& path, double rho_material) {
  const CsvTable t = CsvTable::read(path);
  const std::vector<double>& y = t.column("bin_center");
  const std::vector<double>& s = t.column("sigma_k_yy");
  std::vector<double> rho;
  if (t.has("rho")) {
    rho = t.column("rho");
  } else if (t.has("f_mix")) {
    if (!(rho_material > 0.0)) throw InputError(fmt::format("--rho-material {}: must be > 0 (kg/m^3)", rho_material));
    rho = t.column("f_mix");
    for (std::size_t i = 0; i < rho.size(); ++i) {
      if (!(rho[i] > 0.0)) throw InputError(fmt::format("{}:{}: f_mix {} is not > 0", path, t.line_of(i), rho[i]));
      rho[i] *= rho_material;
    }
  } else {
    throw InputError(fmt::format("CSV file '{}' needs a column 'rho' or 'f_mix'", path));
  }
  for (std::size_t i = 1; i < y.size(); ++i)
    if (!(y[i] > y[i - 1]))
      throw InputError(
          fmt::format("{}:{}: bin_center {} does not increase (previous {})", path, t.line_of(i), y[i], y[i - 1]));
  return table(y, s, rho, path);
}

double StressProfile::sigma(double y) const {
  if (analytic_) return a_ * std::exp(b_ * std::abs(y));
  return interpolate(y_, sigma_, y);
}

double StressProfile::rho(double y) const { return analytic_ ? rho0_ : interpolate(y_, rho_, y); }

Model1D::Model1D(const Model1DParams& p, const StressProfile& profile) : p_(p) {
  if (!(p.width > 0.0) || !std::isfinite(p.width))
    throw InputError(fmt::format("--width {}: must be > 0 (m)", p.width));
  if (p.cells < 2) throw InputError(fmt::format("--cells {}: need at least 2 cells", p.cells));
  if (!(p.diffusivity > 0.0) || !std::isfinite(p.diffusivity))
    throw InputError(fmt::format("--D {}: the diffusivity must be > 0 (m^2/s)", p.diffusivity));
  if (!std::isfinite(p.q)) throw InputError(fmt::format("--q {}: must be a finite number (s)", p.q));
  if (!std::isfinite(p.drift)) throw InputError(fmt::format("--drift {}: must be a finite number (m/s)", p.drift));
  const auto n = static_cast<std::size_t>(p.cells);
  h_ = p.width / static_cast<double>(n);
  y_.resize(n);
  std::vector<double> sigma(n), rho(n);
  for (std::size_t j = 0; j < n; ++j) {
    y_[j] = -0.5 * p.width + (static_cast<double>(j) + 0.5) * h_;
    sigma[j] = profile.sigma(y_[j]);
    rho[j] = profile.rho(y_[j]);
  }
  sys_.volume.assign(n, h_);
  speed_.resize(n - 1);
  for (std::size_t f = 0; f + 1 < n; ++f) {
    const double rho_f = 0.5 * (rho[f] + rho[f + 1]);
    speed_[f] = p.q * (sigma[f + 1] - sigma[f]) / (h_ * rho_f) + p.drift;
    Face face;
    face.left = static_cast<int>(f);
    face.right = static_cast<int>(f + 1);
    face.seg = speed_[f];
    face.diff = p.diffusivity / h_;
    sys_.faces.push_back(face);
  }
}

std::vector<double> Model1D::steady_state(double mass) const {
  const std::size_t n = y_.size();
  const double total = h_ * static_cast<double>(n);
  if (!(mass >= 0.0 && mass <= total))
    throw InputError(fmt::format("steady state: mass {} outside the allowed range [0, W = {}]", mass, total));
  if (mass == 0.0) return std::vector<double>(n, 0.0);
  if (mass == total) return std::vector<double>(n, 1.0);
  // Quadrature solution: logit φ = ψ + C with ψ' = a/D (exact in the continuum), C by bisection.
  std::vector<double> psi(n, 0.0);
  for (std::size_t f = 0; f + 1 < n; ++f) psi[f + 1] = psi[f] + speed_[f] * h_ / p_.diffusivity;
  const auto [pmin, pmax] = std::minmax_element(psi.begin(), psi.end());
  double lo = -*pmax - 800.0, hi = -*pmin + 800.0;
  auto mass_of = [&](double c) {
    double m = 0;
    for (const double v : psi) m += h_ * logistic(v + c);
    return m;
  };
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mass_of(mid) < mass ? lo : hi) = mid;
  }
  std::vector<double> phi(n);
  for (std::size_t j = 0; j < n; ++j) phi[j] = logistic(psi[j] + 0.5 * (lo + hi));

  // Newton on the discrete equations: F_f = 0 on the N−1 faces, Σ h φ = mass.
  const auto ni = static_cast<Eigen::Index>(n);
  Eigen::SparseMatrix<double> jm(ni, ni);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  Eigen::VectorXd r(ni);
  auto residual = [&](const std::vector<double>& v, Eigen::VectorXd& out) {
    for (std::size_t f = 0; f + 1 < n; ++f)
      out(static_cast<Eigen::Index>(f)) = face_flux(sys_.faces[f], v[f], v[f + 1]);
    out(ni - 1) = (total_mass(sys_, v) - mass) / total;
    return max_abs(out);
  };
  double norm = residual(phi, r);
  for (int it = 0; it < 100; ++it) {
    std::vector<Eigen::Triplet<double>> t;
    for (std::size_t f = 0; f + 1 < n; ++f) {
      const Face& face = sys_.faces[f];
      double dma = 0, dmb = 0;
      mobility_derivatives(phi[f], phi[f + 1], dma, dmb);
      const double dl = face.seg * dma + face.diff;
      const double dr = face.seg * dmb - face.diff;
      t.emplace_back(static_cast<int>(f), static_cast<int>(f), dl);
      t.emplace_back(static_cast<int>(f), static_cast<int>(f + 1), dr);
    }
    for (std::size_t j = 0; j < n; ++j) t.emplace_back(static_cast<int>(n - 1), static_cast<int>(j), h_ / total);
    jm.setFromTriplets(t.begin(), t.end());
    lu.compute(jm);
    if (lu.info() != Eigen::Success) break;
    const Eigen::VectorXd d = lu.solve(-r);
    if (!d.allFinite()) break;
    double step = 1.0;
    std::vector<double> trial(n);
    bool improved = false;
    for (int k = 0; k < 60; ++k, step *= 0.5) {
      bool inside = true;
      for (std::size_t j = 0; j < n; ++j) {
        trial[j] = phi[j] + step * d(static_cast<Eigen::Index>(j));
        if (!(trial[j] >= 0.0 && trial[j] <= 1.0)) inside = false;
      }
      if (!inside) continue;
      Eigen::VectorXd rt(ni);
      const double nt = residual(trial, rt);
      if (nt < norm || nt < 1e-300) {
        phi = trial;
        r = rt;
        norm = nt;
        improved = true;
        break;
      }
    }
    const double change = step * max_abs(d);
    if (!improved || change < 1e-15) break;
  }
  const double scale = p_.diffusivity / h_;
  if (!(norm <= 1e-10 * scale) && !(norm <= 1e-13))
    throw SimulationError(fmt::format("steady state: Newton did not converge (residual {})", norm));
  return phi;
}

Solution1D solve(const Model1D& model, const std::vector<double>& phi0, const std::vector<double>& times,
                 const IntegratorOptions& opt) {
  Solution1D out;
  Integrator integ(model.system(), phi0, opt);
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!(times[k] >= 0.0) || (k > 0 && !(times[k] > times[k - 1])))
      throw InputError(fmt::format("output times must be >= 0 and increasing; time {} is {}", k, times[k]));
    integ.advance_to(times[k]);
    out.times.push_back(times[k]);
    out.phi.push_back(integ.phi());
  }
  return out;
}

double segregation_index(const std::vector<double>& phi) {
  const std::size_t n = phi.size();
  if (n < 2) return 0.0;
  double mean = 0.0;
  for (const double v : phi) mean += v;
  mean /= static_cast<double>(n);
  double s = 0.0;
  for (const double v : phi) s += (v - mean) * (v - mean);
  return std::sqrt(s / static_cast<double>(n - 1));
}

}  // namespace demix::continuum
