#pragma once
// Conservative finite-volume kernel shared by the 1-D [7.1] and 2-D (combined [6.16]+[6.22])
// segregation models. The unknown is φ = φ^l, the large-species concentration of each cell.
//
// Each interior face f between cells L and R carries the flux of large species from L to R
//   F_f = S_f M(φ_L, φ_R) + U_f φ_up − K_f (φ_R − φ_L),
// where S_f = A_f a_f is the face area times the segregation speed a_f (the drift of the large
// species per unit φ(1−φ), e.g. a = q (1/ρ) ∂σ^k_yy/∂y in [7.1]), U_f = A_f u_n the volume flux of
// the mean flow (φ_up its upwind cell value) and K_f = A_f D / d_f the diffusive conductance.
// M is the harmonic mean of P = φ(1−φ) of the two cells: it is a second-order approximation of
// φ(1−φ) at the face and vanishes when either cell is pure (φ = 0 or 1), so the segregation flux
// can never empty a cell below 0 or fill it above 1. Wall faces are simply absent (zero flux,
// [7.3]), so Σ V_j φ_j changes only by round-off.
#include <cstddef>
#include <memory>
#include <vector>

namespace demix::continuum {

struct Face {
  int left = 0;       ///< cell on the negative side; flux counts positive from left to right
  int right = 0;      ///< cell on the positive side
  double seg = 0.0;   ///< S_f = A_f a_f (m³/s per unit φ(1−φ), or m²/s per unit depth in 1-D)
  double vel = 0.0;   ///< U_f = A_f u_n, volume flux of the mean flow from left to right
  double diff = 0.0;  ///< K_f = A_f D / d_f
};

struct FvSystem {
  std::vector<double> volume;  ///< V_j of each cell
  std::vector<Face> faces;     ///< interior faces only (walls carry no flux)
  [[nodiscard]] std::size_t cells() const { return volume.size(); }
};

/// Harmonic mean of P = φ(1−φ) (P clipped at 0 outside [0,1]); 0 when both vanish.
double mobility(double phi_left, double phi_right);

/// ∂M/∂φ_L and ∂M/∂φ_R of the harmonic-mean mobility.
void mobility_derivatives(double phi_left, double phi_right, double& dm_dleft, double& dm_dright);

/// Face flux F_f for cell values φ_L, φ_R.
double face_flux(const Face& f, double phi_left, double phi_right);

/// Net outflow Σ_f ±F_f of each cell.
std::vector<double> net_outflow(const FvSystem& sys, const std::vector<double>& phi);

/// Σ V_j φ_j with compensated (Neumaier) summation.
double total_mass(const FvSystem& sys, const std::vector<double>& phi);

enum class TimeScheme { backward_euler, bdf2 };

struct IntegratorOptions {
  TimeScheme scheme = TimeScheme::bdf2;  ///< BDF2 (started by one backward-Euler step)
  double dt_max = 0.0;                   ///< largest time step, s (> 0)
  int max_newton = 30;                   ///< Newton iterations per implicit step
  double newton_tol = 1e-13;             ///< converged when max |Δφ| is below this
  int max_halvings = 30;                 ///< step halvings before giving up (SimulationError)
};

/// Implicit (backward Euler or BDF2) integration of dφ/dt = −(1/V) net_outflow(φ), one Newton
/// solve per step. Steps whose Newton iteration fails or leaves [0,1] are redone with half the
/// step. Each converged Newton step preserves Σ V φ exactly up to round-off.
class Integrator {
 public:
  Integrator(const FvSystem& sys, std::vector<double> phi0, IntegratorOptions opt);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Integrates to time t (≥ time()); the step is the largest ≤ dt_max that divides the interval.
  void advance_to(double t);
  [[nodiscard]] const std::vector<double>& phi() const { return phi_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] long steps() const { return steps_; }

 private:
  struct Linear;
  bool implicit_step(double dt, bool use_bdf2, std::vector<double>& out);

  const FvSystem& sys_;
  IntegratorOptions opt_;
  std::vector<double> phi_, phi_prev_;
  double time_ = 0.0, last_dt_ = 0.0;
  bool have_prev_ = false;
  long steps_ = 0;
  std::unique_ptr<Linear> lin_;
};

}  // namespace demix::continuum
