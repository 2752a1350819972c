#pragma once
// The combined 2-D advection–diffusion–segregation model (the future-work model of SPEC §4.3):
// shear-driven [6.16]/[7.1] and gravity-driven [6.22] segregation with the Gray–Thornton closure
// R^{p,l} − 1 = φ^s, carried by a given mean flow, on a y–z (parallel cell, planar) or r–z
// (circular cell, axisymmetric) grid:
//   ∂φ/∂t + ∇·( φ u + φ(1−φ) v_seg − D ∇φ ) = 0,   v_seg = q (1/ρ) ∇σ^k + s_g ê_z,
// s_g = g cos ζ / c_D [6.22] (large particles rise along +z, normal to the incline), no flux
// through any wall. Conservative finite volumes on the shared kernel (fv.hpp); the mean flow is
// upwinded (first order, monotone), segregation and diffusion are central (second order).
#include <string>
#include <vector>

#include "demix/continuum/fv.hpp"

namespace demix::continuum {

enum class Geometry { planar, axisymmetric };

struct Grid2D {
  Geometry geometry = Geometry::planar;
  double x_min = 0, x_max = 0;  ///< y range (planar) or r range (axisymmetric, r_min ≥ 0), m
  int nx = 0;
  double z_min = 0, z_max = 0;  ///< height range, m
  int nz = 0;
};

/// Cell-centred input fields, index k·nx + i (i along x, k along z). Velocity either as cell
/// values (interpolated to faces) or as a streamfunction at the (nx+1)(nz+1) cell corners, which
/// makes the discrete flow exactly divergence-free: u_x = ∂ψ/∂z, u_z = −∂ψ/∂x (planar) and the
/// Stokes form r u_r = ∂ψ/∂z, r u_z = −∂ψ/∂r (axisymmetric).
/// A cell velocity that is not discretely divergence-free (a DEM field) is projected onto one with
/// project_fields_flow (projection.hpp), which replaces ux, uz by the streamfunction.
struct Fields2D {
  std::vector<double> sigma_k;         ///< kinetic stress σ^k (Pa)
  std::vector<double> rho;             ///< bulk density ρ = ρ_m f (kg/m³)
  std::vector<double> ux, uz;          ///< mean velocity (m/s); empty: no cell velocity
  std::vector<double> streamfunction;  ///< corner values, index k·(nx+1) + i; takes precedence
  /// Optional mobility w ≥ 0 per cell (empty: 1 everywhere) scaling the diffusivity and the
  /// gravity segregation speed, D(x) = D w(x), s_g(x) = s_g w(x), e.g. w = γ̇/γ̇_max: in dense
  /// flows both scale with the shear rate (D ∝ γ̇ d², percolation speed ∝ γ̇ d), so a region that
  /// does not shear (w = 0) neither diffuses nor segregates under gravity. The face value is the
  /// mean of the two cells'. The kinetic-stress term q (1/ρ) ∇σ^k is not scaled (σ^k is local).
  std::vector<double> mobility;
};

struct Model2DParams {
  double q = 0.0;            ///< kinetic-stress segregation coefficient [7.1], s
  double diffusivity = 0.0;  ///< D, m²/s (> 0)
  double gravity_speed = 0;  ///< s_g = g cos ζ / c_D [6.22], m/s
};

/// s_g = g cos ζ / c_D: the Gray–Thornton segregation speed of [6.22] with R^{p,l} − 1 = φ^s.
double gray_thornton_speed(double g, double incline_rad, double c_d);

class Model2D {
 public:
  Model2D(const Grid2D& grid, const Fields2D& fields, const Model2DParams& p);
  [[nodiscard]] const FvSystem& system() const { return sys_; }
  [[nodiscard]] const Grid2D& grid() const { return grid_; }
  [[nodiscard]] const std::vector<double>& x_centres() const { return xc_; }
  [[nodiscard]] const std::vector<double>& z_centres() const { return zc_; }
  [[nodiscard]] std::size_t index(int i, int k) const { return static_cast<std::size_t>(k * grid_.nx + i); }

 private:
  Grid2D grid_;
  std::vector<double> xc_, zc_;
  FvSystem sys_;
};

/// Column names of a 2-D fields CSV: the module's own (x, z, sigma_k, u_x, u_z), or a cell grid of
/// `demix analyze --grid y,z` / `r,z` (y_center or r_center, z_center, sigma_k_yy, v_mix, w_mix).
struct FieldColumns {
  std::string x = "x", z = "z", sigma = "sigma_k", ux = "u_x", uz = "u_z";
  bool velocity = true;  ///< read ux, uz when present (false: no mean flow)
  /// The columns of an analyze grid whose first axis is `axis` ("y" or "r"); σ from `sigma`.
  static FieldColumns analyze(const std::string& axis, const std::string& sigma);
};

/// Reads the 2-D fields from CSV: columns x, z (cell centres of the grid, any order), sigma_k,
/// rho or f_mix (then ρ = rho_material f_mix), and optionally u_x, u_z (names per `columns`).
Fields2D read_fields_csv(const std::string& path, const Grid2D& grid, double rho_material,
                         const FieldColumns& columns = {});

}  // namespace demix::continuum
