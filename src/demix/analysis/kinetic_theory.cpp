#include "demix/analysis/kinetic_theory.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace demix::analysis::kinetic {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double dynamic_temperature(double m, double T) { return m * T; }

double number_density(double f, double r) { return f / (4.0 * kPi * r * r * r / 3.0); }

double mixture_dynamic_temperature(double ni, double TDi, double nk, double TDk) {
  return (ni * TDi + nk * TDk) / (ni + nk);
}

double xi(double n1, double r1, double n2, double r2) { return 2.0 * kPi * (n1 * r1 * r1 + n2 * r2 * r2) / 3.0; }

double radial_distribution(double ri, double rk, double f, double xi_) {
  const double a = ri * rk / (ri + rk), h = 1.0 - f;
  return 1.0 / h + 6.0 * a * xi_ / (h * h) + 8.0 * a * a * xi_ * xi_ / (h * h * h);
}

double collision_factor(double g, double ri, double rk, double ni, double nk, double e) {
  const double rik = ri + rk;
  return kPi / 3.0 * g * rik * rik * rik * ni * nk * (1.0 + e);
}

double partial_pressure(double ni, double T, double dTDi, double dTDj, double Kii, double Kij, double mi, double mj) {
  // k = i: (m_i ΔT_Di + m_i ΔT_Di)/(2 m_i) = ΔT_Di; k = j: the mass-weighted pair term.
  return ni * (T + dTDi) + Kii * (T + dTDi) + Kij * (T + (mi * dTDj + mj * dTDi) / (mi + mj));
}

double diffusion_coefficient(double ni, double nk, double ri, double rk, double Kik, double mi, double mk, double TD) {
  return ni * nk / (ni + nk) * (ri + rk) / Kik * std::sqrt(kPi * (mi + mk) * TD / (32.0 * mi * mk));
}

double driving_pressure(double Pi, double Pk, double gradPi, double gradPk, double n, double TD) {
  const double q = Pk / Pi;
  return (q * gradPi - gradPk) / (n * TD * (q + 1.0));
}

double driving_temperature(double Kik, double n, double TD, double mi, double mk, double gradTD) {
  return -(Kik / (n * TD)) * ((mk - mi) / (mk + mi)) * gradTD;
}

double driving_density(double Kik, double n, double ni, double nk, double gradni, double gradnk) {
  return -(Kik / n) * (gradni / ni - gradnk / nk);
}

double driving_force(double dP, double dT, double dn) { return dP + dT + dn; }

double relative_velocity(double ni, double nk, double Dik, double di) {
  return -((ni + nk) * (ni + nk) / (ni * nk)) * Dik * di;
}

State local_state(const Pair& p, double fi, double fk, double Ti, double Tk) {
  State s;
  s.fi = fi;
  s.fk = fk;
  s.Ti = Ti;
  s.Tk = Tk;
  s.f = fi + fk;
  s.ni = number_density(fi, p.ri);
  s.nk = number_density(fk, p.rk);
  s.n = s.ni + s.nk;
  s.TDi = dynamic_temperature(p.mi, Ti);
  s.TDk = dynamic_temperature(p.mk, Tk);
  s.TD = mixture_dynamic_temperature(s.ni, s.TDi, s.nk, s.TDk);
  s.dTDi = s.TDi - s.TD;
  s.dTDk = s.TDk - s.TD;
  s.xi = xi(s.ni, p.ri, s.nk, p.rk);
  s.gii = radial_distribution(p.ri, p.ri, s.f, s.xi);
  s.gkk = radial_distribution(p.rk, p.rk, s.f, s.xi);
  s.gik = radial_distribution(p.ri, p.rk, s.f, s.xi);
  s.Kii = collision_factor(s.gii, p.ri, p.ri, s.ni, s.ni, p.e);
  s.Kkk = collision_factor(s.gkk, p.rk, p.rk, s.nk, s.nk, p.e);
  s.Kik = collision_factor(s.gik, p.ri, p.rk, s.ni, s.nk, p.e);
  const bool literal = p.form == PressureForm::literal;
  s.Pi = partial_pressure(s.ni, literal ? s.TDi : s.TD, s.dTDi, s.dTDk, s.Kii, s.Kik, p.mi, p.mk);
  s.Pk = partial_pressure(s.nk, literal ? s.TDk : s.TD, s.dTDk, s.dTDi, s.Kkk, s.Kik, p.mk, p.mi);
  s.Dik = diffusion_coefficient(s.ni, s.nk, p.ri, p.rk, s.Kik, p.mi, p.mk, s.TD);
  return s;
}

std::vector<double> gradient(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> g(n, kNaN);
  const auto ok = [&](std::size_t j) { return j < n && std::isfinite(y[j]) && std::isfinite(x[j]); };
  for (std::size_t j = 0; j < n; ++j) {
    if (!ok(j)) continue;
    const bool left = j > 0 && ok(j - 1), right = ok(j + 1);
    if (left && right) {
      const double h1 = x[j] - x[j - 1], h2 = x[j + 1] - x[j];
      g[j] = -h2 / (h1 * (h1 + h2)) * y[j - 1] + (h2 - h1) / (h1 * h2) * y[j] + h1 / (h2 * (h1 + h2)) * y[j + 1];
    } else if (right) {
      g[j] = (y[j + 1] - y[j]) / (x[j + 1] - x[j]);
    } else if (left) {
      g[j] = (y[j] - y[j - 1]) / (x[j] - x[j - 1]);
    }
  }
  return g;
}

Prediction predict(const Pair& p, const std::vector<double>& x, const std::vector<double>& fi,
                   const std::vector<double>& fk, const std::vector<double>& Ti, const std::vector<double>& Tk) {
  const std::size_t n = x.size();
  Prediction out;
  std::vector<double> Pi(n, kNaN), Pk(n, kNaN), TD(n, kNaN), ni(n, kNaN), nk(n, kNaN);
  for (std::size_t j = 0; j < n; ++j) {
    const bool defined = fi[j] > 0 && fk[j] > 0 && std::isfinite(Ti[j]) && std::isfinite(Tk[j]);
    State s = defined ? local_state(p, fi[j], fk[j], Ti[j], Tk[j]) : State{};
    if (defined) {
      Pi[j] = s.Pi;
      Pk[j] = s.Pk;
      TD[j] = s.TD;
      ni[j] = s.ni;
      nk[j] = s.nk;
    } else {
      s.fi = fi[j];
      s.fk = fk[j];
      s.Ti = Ti[j];
      s.Tk = Tk[j];
      for (double* v : {&s.ni, &s.nk, &s.n, &s.f, &s.TDi, &s.TDk, &s.TD, &s.dTDi, &s.dTDk, &s.xi, &s.gii, &s.gkk,
                        &s.gik, &s.Kii, &s.Kkk, &s.Kik, &s.Pi, &s.Pk, &s.Dik})
        *v = kNaN;
    }
    out.state.push_back(s);
  }
  out.gradPi = gradient(x, Pi);
  out.gradPk = gradient(x, Pk);
  out.gradTD = gradient(x, TD);
  out.gradni = gradient(x, ni);
  out.gradnk = gradient(x, nk);
  for (std::size_t j = 0; j < n; ++j) {
    const State& s = out.state[j];
    const double dP = driving_pressure(s.Pi, s.Pk, out.gradPi[j], out.gradPk[j], s.n, s.TD);
    const double dT = driving_temperature(s.Kik, s.n, s.TD, p.mi, p.mk, out.gradTD[j]);
    const double dn = driving_density(s.Kik, s.n, s.ni, s.nk, out.gradni[j], out.gradnk[j]);
    const double d = driving_force(dP, dT, dn);
    out.dP.push_back(dP);
    out.dT.push_back(dT);
    out.dn.push_back(dn);
    out.d.push_back(d);
    out.v_rel.push_back(relative_velocity(s.ni, s.nk, s.Dik, d));
  }
  return out;
}

}  // namespace demix::analysis::kinetic
