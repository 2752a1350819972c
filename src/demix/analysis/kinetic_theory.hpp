#pragma once
// Kinetic-theory prediction of the segregation velocity of a binary mixture (SPEC §3.4,
// dissertation [4.1]–[4.14], after Arnarson & Willits / Jenkins & Mancini): from measured profiles
// of each species' solids fraction f_i and kinematic temperature T_i along the segregation
// direction, the relative velocity v_i − v_k of species i (small) with respect to k (large).
// Units: SI; T kinematic (m²/s²), T_D = m T "dynamic" (J), n number density (1/m³).
// Equations [4.5]–[4.10] are steps of the dissertation's derivation that SPEC does not restate;
// the prediction needs only the ones below.
#include <array>
#include <string>
#include <vector>

#include "demix/core/enum_names.hpp"

namespace demix::analysis::kinetic {

/// [4.1] dynamic temperature T_D = m T.
double dynamic_temperature(double m, double T);
/// n = f / (4π r³/3): number density of spheres of radius r at solids fraction f (SPEC §3.4).
double number_density(double f, double r);
/// Mixture dynamic temperature: the number-weighted mean (n_i T_Di + n_k T_Dk)/(n_i + n_k).
/// (SPEC §3.4 names "T_D of the mixture" without a formula; this is the kinetic-theory mixture
/// temperature of Jenkins & Mancini, for which Σ_i n_i ΔT_Di = 0.)
double mixture_dynamic_temperature(double ni, double TDi, double nk, double TDk);
/// ξ = 2π (n_1 r_1² + n_2 r_2²)/3, used in [4.4].
double xi(double n1, double r1, double n2, double r2);
/// [4.4] radial distribution at contact (Boublik–Mansoori), with SPEC's correction of the third term:
/// g_ik = 1/(1−f) + 6 (r_i r_k/r_ik) ξ/(1−f)² + 8 (r_i r_k/r_ik)² ξ²/(1−f)³, r_ik = r_i + r_k,
/// f the total solids fraction.
double radial_distribution(double ri, double rk, double f, double xi);
/// [4.3] K_ik = (π/3) g_ik r_ik³ n_i n_k (1 + e).
double collision_factor(double g, double ri, double rk, double ni, double nk, double e);

/// Temperatures entering the partial pressure [4.2].
enum class PressureForm {
  /// P_i = n_i (T_D + ΔT_Di) + Σ_k K_ik [T_D + (m_i ΔT_Dk + m_k ΔT_Di)/(m_i + m_k)] with T_D the
  /// mixture's: the kinetic part is n_i T_Di and the collisional temperature of a pair is
  /// (m_i T_Dk + m_k T_Di)/(m_i + m_k) (Arnarson & Willits). Default.
  mixture,
  /// As SPEC prints it: T_Di (the species' own) in place of T_D in both places.
  literal,
};

/// The names of the forms on the command line (`analyze kinetic --pressure`).
inline constexpr std::array<NamedValue<PressureForm>, 2> kPressureFormNames{
    {{"mixture", PressureForm::mixture}, {"literal", PressureForm::literal}}};

/// [4.2] partial pressure of species i (k ∈ {i, j} sums over both species): with
/// K_ii, K_ij, ΔT_Di, ΔT_Dj, m_i, m_j and the temperature T of the chosen form (T_D or T_Di).
double partial_pressure(double ni, double T, double dTDi, double dTDj, double Kii, double Kij, double mi, double mj);
/// [4.12] D_ik = (n_i n_k/(n_i + n_k)) (r_i + r_k)/K_ik · sqrt(π (m_i + m_k) T_D / (32 m_i m_k)).
double diffusion_coefficient(double ni, double nk, double ri, double rk, double Kik, double mi, double mk, double TD);
/// [4.14a] d_P = ((P_k/P_i) ∇P_i − ∇P_k) / (n T_D (P_k/P_i + 1)).
double driving_pressure(double Pi, double Pk, double gradPi, double gradPk, double n, double TD);
/// [4.14b] d_T = −(K_ik/(n T_D)) ((m_k − m_i)/(m_k + m_i)) ∇T_D.
double driving_temperature(double Kik, double n, double TD, double mi, double mk, double gradTD);
/// [4.14c] d_n = −(K_ik/n) (∇n_i/n_i − ∇n_k/n_k).
double driving_density(double Kik, double n, double ni, double nk, double gradni, double gradnk);
/// [4.13] d_i = d_P + d_T + d_n.
double driving_force(double dP, double dT, double dn);
/// [4.11] v_i − v_k = −((n_i + n_k)²/(n_i n_k)) D_ik d_i.
double relative_velocity(double ni, double nk, double Dik, double di);

/// The two species: i (usually the small) and k.
struct Pair {
  double ri = 0, rk = 0;  ///< radii, m
  double mi = 0, mk = 0;  ///< masses, kg
  double e = 0.9;         ///< restitution coefficient in [4.3]
  PressureForm form = PressureForm::mixture;
};

/// The local state and every intermediate quantity of [4.1]–[4.4], [4.12] at one point.
struct State {
  double fi = 0, fk = 0, Ti = 0, Tk = 0;  ///< measured (T kinematic)
  double ni = 0, nk = 0, n = 0, f = 0;
  double TDi = 0, TDk = 0, TD = 0, dTDi = 0, dTDk = 0;
  double xi = 0, gii = 0, gkk = 0, gik = 0;
  double Kii = 0, Kkk = 0, Kik = 0;
  double Pi = 0, Pk = 0, Dik = 0;
};

/// [4.1]–[4.4], [4.12] at a point of solids fractions fi, fk and kinematic temperatures Ti, Tk.
State local_state(const Pair& p, double fi, double fk, double Ti, double Tk);

/// The prediction along a profile (positions x, increasing), with its gradients.
struct Prediction {
  std::vector<State> state;
  std::vector<double> gradPi, gradPk, gradTD, gradni, gradnk;  ///< d/dx by finite differences
  std::vector<double> dP, dT, dn, d;                           ///< [4.14a–c], [4.13], 1/m
  std::vector<double> v_rel;                                   ///< [4.11]: v_i − v_k, m/s
};

/// d/dx of y on the points x: second-order three-point differences on the (possibly uneven) grid,
/// one-sided at the ends and next to undefined values; NaN where fewer than two neighbours are defined.
std::vector<double> gradient(const std::vector<double>& x, const std::vector<double>& y);

/// Evaluates the prediction at every point; NaN where a species is absent (f ≤ 0) or undefined.
Prediction predict(const Pair& p, const std::vector<double>& x, const std::vector<double>& fi,
                   const std::vector<double>& fk, const std::vector<double>& Ti, const std::vector<double>& Tk);

}  // namespace demix::analysis::kinetic
