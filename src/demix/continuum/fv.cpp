#include "demix/continuum/fv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "demix/continuum/eigen.hpp"
#include "demix/core/error.hpp"

namespace demix::continuum {

namespace {

double clipped_p(double phi) { return std::max(0.0, phi * (1.0 - phi)); }
double clipped_dp(double phi) { return phi * (1.0 - phi) > 0.0 ? 1.0 - 2.0 * phi : 0.0; }

}  // namespace

void mobility_derivatives(double a, double b, double& dm_da, double& dm_db) {
  const double pa = clipped_p(a), pb = clipped_p(b);
  const double s = pa + pb;
  if (!(s > 0.0)) {
    dm_da = dm_db = 0.0;
    return;
  }
  dm_da = 2.0 * pb * pb / (s * s) * clipped_dp(a);
  dm_db = 2.0 * pa * pa / (s * s) * clipped_dp(b);
}

double mobility(double phi_left, double phi_right) {
  const double pa = clipped_p(phi_left), pb = clipped_p(phi_right);
  const double s = pa + pb;
  return s > 0.0 ? 2.0 * pa * pb / s : 0.0;
}

double face_flux(const Face& f, double phi_left, double phi_right) {
  const double up = f.vel >= 0.0 ? phi_left : phi_right;
  return f.seg * mobility(phi_left, phi_right) + f.vel * up - f.diff * (phi_right - phi_left);
}

std::vector<double> net_outflow(const FvSystem& sys, const std::vector<double>& phi) {
  std::vector<double> out(sys.cells(), 0.0);
  for (const Face& f : sys.faces) {
    const double flux = face_flux(f, phi[f.left], phi[f.right]);
    out[f.left] += flux;
    out[f.right] -= flux;
  }
  return out;
}

double total_mass(const FvSystem& sys, const std::vector<double>& phi) {
  double sum = 0.0, comp = 0.0;
  for (std::size_t j = 0; j < sys.cells(); ++j) {
    const double x = sys.volume[j] * phi[j];
    const double t = sum + x;
    comp += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  return sum + comp;
}

/// The Newton linear solve: Thomas algorithm when every face joins neighbours j, j+1 (1-D chains),
/// otherwise a sparse LU whose pattern is analysed once.
struct Integrator::Linear {
  bool tridiagonal = true;
  Eigen::SparseMatrix<double> matrix;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analysed = false;
  std::vector<double> sub, diag, sup;

  explicit Linear(const FvSystem& sys) {
    for (const Face& f : sys.faces)
      if (f.right != f.left + 1) tridiagonal = false;
  }

  /// Solves J δ = rhs with J = diag(V) + c ∂(outflow)/∂φ at φ; returns false if singular.
  bool solve(const FvSystem& sys, const std::vector<double>& phi, double c, std::vector<double>& rhs) {
    const std::size_t n = sys.cells();
    if (tridiagonal) {
      sub.assign(n, 0.0);
      diag.assign(sys.volume.begin(), sys.volume.end());
      sup.assign(n, 0.0);
      for (const Face& f : sys.faces) {
        double dl = 0, dr = 0;
        jac(f, phi, dl, dr);
        const auto l = static_cast<std::size_t>(f.left), r = static_cast<std::size_t>(f.right);
        diag[l] += c * dl;
        sup[l] += c * dr;
        sub[r] -= c * dl;
        diag[r] -= c * dr;
      }
      for (std::size_t j = 1; j < n; ++j) {
        if (diag[j - 1] == 0.0) return false;
        const double m = sub[j] / diag[j - 1];
        diag[j] -= m * sup[j - 1];
        rhs[j] -= m * rhs[j - 1];
      }
      if (diag[n - 1] == 0.0) return false;
      rhs[n - 1] /= diag[n - 1];
      for (std::size_t j = n - 1; j-- > 0;) rhs[j] = (rhs[j] - sup[j] * rhs[j + 1]) / diag[j];
      return std::all_of(rhs.begin(), rhs.end(), [](double v) { return std::isfinite(v); });
    }
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(n + 4 * sys.faces.size());
    for (std::size_t j = 0; j < n; ++j) {
      const auto jj = static_cast<int>(j);
      t.emplace_back(jj, jj, sys.volume[j]);
    }
    for (const Face& f : sys.faces) {
      double dl = 0, dr = 0;
      jac(f, phi, dl, dr);
      t.emplace_back(f.left, f.left, c * dl);
      t.emplace_back(f.left, f.right, c * dr);
      t.emplace_back(f.right, f.left, -c * dl);
      t.emplace_back(f.right, f.right, -c * dr);
    }
    const auto ni = static_cast<Eigen::Index>(n);
    matrix.resize(ni, ni);
    matrix.setFromTriplets(t.begin(), t.end());
    if (!analysed) {
      lu.analyzePattern(matrix);
      analysed = true;
    }
    lu.factorize(matrix);
    if (lu.info() != Eigen::Success) return false;
    const Eigen::Map<Eigen::VectorXd> b(rhs.data(), ni);
    const Eigen::VectorXd x = lu.solve(b);
    if (lu.info() != Eigen::Success || !x.allFinite()) return false;
    std::copy(x.data(), x.data() + ni, rhs.begin());
    return true;
  }

  static void jac(const Face& f, const std::vector<double>& phi, double& dl, double& dr) {
    const double a = phi[f.left], b = phi[f.right];
    double dma = 0, dmb = 0;
    mobility_derivatives(a, b, dma, dmb);
    dl = f.seg * dma + (f.vel >= 0.0 ? f.vel : 0.0) + f.diff;
    dr = f.seg * dmb + (f.vel < 0.0 ? f.vel : 0.0) - f.diff;
  }
};

Integrator::Integrator(const FvSystem& sys, std::vector<double> phi0, IntegratorOptions opt)
    : sys_(sys), opt_(opt), phi_(std::move(phi0)), lin_(std::make_unique<Linear>(sys)) {
  if (phi_.size() != sys_.cells())
    throw InputError(fmt::format("initial profile has {} values, the grid {} cells", phi_.size(), sys_.cells()));
  for (std::size_t j = 0; j < phi_.size(); ++j)
    if (!(phi_[j] >= 0.0 && phi_[j] <= 1.0))
      throw InputError(fmt::format("initial phi_l of cell {} is {}; allowed: 0 <= phi_l <= 1", j, phi_[j]));
  if (!(opt_.dt_max > 0.0) || !std::isfinite(opt_.dt_max))
    throw InputError(fmt::format("time step {} s is invalid; allowed: dt > 0", opt_.dt_max));
}

Integrator::~Integrator() = default;

bool Integrator::implicit_step(double dt, bool use_bdf2, std::vector<double>& out) {
  const std::size_t n = sys_.cells();
  std::vector<double> r(n);
  double c = dt;
  if (use_bdf2) {
    for (std::size_t j = 0; j < n; ++j) r[j] = (4.0 * phi_[j] - phi_prev_[j]) / 3.0;
    c = 2.0 * dt / 3.0;
  } else {
    r = phi_;
  }
  out = phi_;
  std::vector<double> rhs(n);
  for (int it = 0; it < opt_.max_newton; ++it) {
    const std::vector<double> div = net_outflow(sys_, out);
    for (std::size_t j = 0; j < n; ++j) rhs[j] = -(sys_.volume[j] * (out[j] - r[j]) + c * div[j]);
    if (!lin_->solve(sys_, out, c, rhs)) return false;
    double change = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      out[j] += rhs[j];
      change = std::max(change, std::abs(rhs[j]));
    }
    for (const double v : out)
      if (!(v >= -1e-12 && v <= 1.0 + 1e-12)) return false;
    if (change < opt_.newton_tol) return true;
  }
  return false;
}

void Integrator::advance_to(double t) {
  if (!(t >= time_)) throw InputError(fmt::format("output time {} s precedes the current {} s", t, time_));
  if (t == time_) return;
  const double span = t - time_;
  auto n = static_cast<long>(std::ceil(span / opt_.dt_max * (1.0 - 1e-12)));
  n = std::max(n, 1L);
  for (int halving = 0; halving <= opt_.max_halvings; ++halving, n *= 2) {
    const double dt = span / static_cast<double>(n);
    // BDF2 needs the previous level at the same spacing; otherwise restart with backward Euler.
    bool history = have_prev_ && std::abs(dt - last_dt_) <= 1e-12 * dt;
    std::vector<double> phi = phi_, prev = phi_prev_;
    const bool had_prev = have_prev_;
    const double last = last_dt_;
    bool ok = true;
    std::vector<double> next;
    for (long s = 0; s < n; ++s) {
      const bool bdf2 = opt_.scheme == TimeScheme::bdf2 && history;
      if (!implicit_step(dt, bdf2, next)) {
        ok = false;
        break;
      }
      phi_prev_ = phi_;
      phi_ = next;
      history = true;
    }
    if (ok) {
      have_prev_ = true;
      last_dt_ = dt;
      time_ = t;
      steps_ += n;
      return;
    }
    phi_ = phi;
    phi_prev_ = prev;
    have_prev_ = had_prev;
    last_dt_ = last;
  }
  throw SimulationError(fmt::format("implicit step failed to converge near t = {} s even with step {} s", time_,
                                    span / static_cast<double>(n)));
}

}  // namespace demix::continuum
