#pragma once
// The 1-D kinetic-stress segregation model [7.1]–[7.3] (with an optional constant gravity-driven
// drift [6.22]) on −W/2 ≤ y ≤ W/2:
//   ∂φ/∂t + ∂/∂y [ a(y) φ(1−φ) ] − D ∂²φ/∂y² = 0,   a(y) = q (1/ρ) ∂σ^k_yy/∂y + s_g,
// φ = φ^l the large species (φ^s = 1 − φ), no net flux at y = ±W/2 [7.3].
#include <string>
#include <vector>

#include "demix/continuum/fv.hpp"

namespace demix::continuum {

/// ρ(y) and σ^k_yy(y): analytic σ^k_yy = A exp(B|y|) with constant ρ, or a table (piecewise linear
/// between bin centres, constant beyond the first and last).
class StressProfile {
 public:
  static StressProfile exponential(double a, double b, double rho);
  static StressProfile table(std::vector<double> y, std::vector<double> sigma, std::vector<double> rho,
                             const std::string& source);
  /// Reads an `analyze` profile CSV: columns `bin_center`, `sigma_k_yy` and `rho` or `f_mix`
  /// (then ρ = rho_material · f_mix).
  static StressProfile read_csv(const std::string& path, double rho_material);

  [[nodiscard]] double sigma(double y) const;
  [[nodiscard]] double rho(double y) const;
  [[nodiscard]] bool analytic() const { return analytic_; }
  [[nodiscard]] double a() const { return a_; }
  [[nodiscard]] double b() const { return b_; }
  [[nodiscard]] double rho_constant() const { return rho0_; }

 private:
  bool analytic_ = true;
  double a_ = 0, b_ = 0, rho0_ = 1;
  std::vector<double> y_, sigma_, rho_;
};

struct Model1DParams {
  double width = 0.0;      ///< W, m
  int cells = 0;           ///< N_y
  double q = 0.0;          ///< q = B/c_D [7.1], s
  double diffusivity = 0;  ///< D = d/c_D [7.1], m²/s (> 0)
  double drift = 0.0;      ///< s_g, constant extra segregation speed toward +y, m/s ([6.22])
};

/// The finite-volume form of [7.1] on a uniform grid of N cells: face speed
/// a_f = q (σ_{j+1} − σ_j)/(h ρ_f) + s_g with σ, ρ at cell centres, ρ_f their mean.
class Model1D {
 public:
  Model1D(const Model1DParams& p, const StressProfile& profile);

  [[nodiscard]] const FvSystem& system() const { return sys_; }
  [[nodiscard]] const std::vector<double>& centres() const { return y_; }
  [[nodiscard]] const std::vector<double>& face_speed() const { return speed_; }
  [[nodiscard]] double cell_size() const { return h_; }
  [[nodiscard]] const Model1DParams& params() const { return p_; }

  /// The steady no-flux profile of the discrete equations, found directly: zero flux on every
  /// face with Σ h φ_j = mass, by Newton from the quadrature solution of D φ' = a φ(1−φ).
  [[nodiscard]] std::vector<double> steady_state(double mass) const;

 private:
  Model1DParams p_;
  double h_ = 0.0;
  std::vector<double> y_, speed_;
  FvSystem sys_;
};

/// φ on the frames of a time grid (frame k at times[k]; frame 0 may be t = 0).
struct Solution1D {
  std::vector<double> times;
  std::vector<std::vector<double>> phi;
};

/// Integrates from `phi0` at t = 0 and records φ at each of `times` (ascending, ≥ 0).
Solution1D solve(const Model1D& model, const std::vector<double>& phi0, const std::vector<double>& times,
                 const IntegratorOptions& opt);

/// Segregation index σ̄ = sqrt( Σ_j (φ_j − ⟨φ⟩)² / (N_y − 1) ) (SPEC §3.3).
double segregation_index(const std::vector<double>& phi);

/// Logistic function 1/(1 + e^{−x}), evaluated without overflow.
double logistic(double x);

}  // namespace demix::continuum
