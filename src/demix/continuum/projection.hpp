#pragma once
// Projection of a mean-flow field (e.g. the binned DEM flow of `demix analyze --grid`) onto a
// discretely divergence-free field with no flux through the walls, in the face-flux
// discretisation of the 2-D model (model2d.hpp):
//   U_f = A_f ½(u_L + u_R)·n_f on every interior face (A_f = dz or r_f dz for x-faces, dx or
//   ½(r_{i+1}² − r_i²) for z-faces, per unit depth / per radian); wall faces carry nothing.
// The discrete divergence of cell c is (B U)_c = Σ_f ±U_f (its net outflow). The projection is the
// least-squares (Helmholtz) one in the norm ‖U‖² = Σ_f U_f² d_f / A_f (≈ ∫ |u|² dV):
//   U' = U − G p,  (G p)_f = (A_f / d_f)(p_R − p_L),  L p = B U,  L = B G,
// L the (cylindrical in r–z) 5-point Laplacian with Neumann walls, p fixed in one cell (L is
// singular only by the constant, and Σ_c (B U)_c = 0 exactly). Then B U' = 0 in every cell to
// round-off and U' is orthogonal to G p, so ‖U‖² = ‖U'‖² + ‖G p‖².
#include <vector>

#include "demix/continuum/model2d.hpp"

namespace demix::continuum {

/// Volume fluxes of the interior faces: x[k·(nx−1) + i] between cells (i,k) and (i+1,k) (toward
/// +x), z[k·nx + i] between (i,k) and (i,k+1) (toward +z).
struct FaceFluxes2D {
  std::vector<double> x, z;
};

/// The model's face fluxes of cell velocities (ux, uz indexed k·nx + i), as Model2D forms them.
FaceFluxes2D face_fluxes(const Grid2D& grid, const std::vector<double>& ux, const std::vector<double>& uz);

/// Net outflow Σ_f ±U_f of each cell (index k·nx + i): the discrete divergence times the volume.
std::vector<double> discrete_divergence(const Grid2D& grid, const FaceFluxes2D& u);

/// The projection norm ‖U‖ = sqrt(Σ_f U_f² d_f / A_f).
double flux_norm(const Grid2D& grid, const FaceFluxes2D& u);

struct FlowProjection {
  FaceFluxes2D flux;                   ///< the projected face fluxes (those of streamfunction)
  std::vector<double> streamfunction;  ///< the same flow as corner values (Fields2D layout)
  double norm_original = 0.0;          ///< ‖U‖
  double norm_removed = 0.0;           ///< ‖G p‖
  double removed_fraction = 0.0;       ///< ‖G p‖ / ‖U‖ (0 for a zero field)
  double divergence_before = 0.0;      ///< max_c |(B U)_c| / max_f |U_f|
  double divergence_after = 0.0;       ///< max_c |(B U')_c| / max_f |U_f|
};

/// Projects face fluxes onto their discretely divergence-free part (see the header comment).
FlowProjection project_fluxes(const Grid2D& grid, const FaceFluxes2D& u);

/// Projects cell velocities: face_fluxes, then project_fluxes.
FlowProjection project_flow(const Grid2D& grid, const std::vector<double>& ux, const std::vector<double>& uz);

/// Corner streamfunction ψ (index k·(nx+1) + i, ψ = 0 on the walls) whose differences are the
/// given fluxes, in the convention of Fields2D::streamfunction: the z-fluxes summed along x from
/// the left wall; exact when B U = 0 (otherwise the divergence is left in the last column).
std::vector<double> streamfunction_from_fluxes(const Grid2D& grid, const FaceFluxes2D& u);

/// The face fluxes of a corner streamfunction, as Model2D forms them (divergence-free by
/// construction; no flux through the walls when ψ is constant on them).
FaceFluxes2D fluxes_from_streamfunction(const Grid2D& grid, const std::vector<double>& psi);

/// Replaces the cell velocities of `fields` by the projected flow (as its streamfunction).
FlowProjection project_fields_flow(const Grid2D& grid, Fields2D& fields);

}  // namespace demix::continuum
