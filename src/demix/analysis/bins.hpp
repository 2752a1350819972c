#pragma once
// Bins for coarse-graining [3.16]: slabs normal to x, y or z, or cylindrical shells in r about an
// axis parallel to z, and 2-D cells of two such cuts (SPEC §3.1: r–z, y–z grids; a single row of
// them restricts slabs or shells to a slab of a second axis, `--z-range`). A sphere contributes
// the exact part of its volume inside each bin (sphere–slab in closed form, sphere–shell by
// tanh–sinh quadrature of the exact disc–disc overlap area over the sphere's slices, to better
// than 1e-12 relative; 2-D cells by the same quadrature over slices normal to the second axis of
// the exact area of the slice disc in the strip or annulus of the first); periodic images along
// periodic slab axes are included, so a sphere straddling a periodic face adds to the bins on
// both sides. Vectors and tensors are written in the bins' frame (basis_at): Cartesian for slabs,
// the local polar basis for shells and r–z cells.
#include <array>
#include <utility>
#include <vector>

#include "demix/core/enum_names.hpp"
#include "demix/core/vec3.hpp"

namespace demix::analysis {

enum class Axis { x = 0, y = 1, z = 2, r = 3 };

/// The names of the binning axes on the command line (--axis, --grid).
inline constexpr std::array<NamedValue<Axis>, 4> kAxisNames{
    {{"x", Axis::x}, {"y", Axis::y}, {"z", Axis::z}, {"r", Axis::r}}};
/// The Cartesian axes only (slab directions, periodic directions).
inline constexpr std::array<NamedValue<Axis>, 3> kCartesianAxisNames{{{"x", Axis::x}, {"y", Axis::y}, {"z", Axis::z}}};

/// An orthonormal basis (e1, e2, e3) in which the fields of a bin are written: components 1, 2, 3
/// are the CSV's u, v, w of velocities and x, y, z of tensors (docs/analysis.md "Frames").
struct Basis {
  Vec3 e1{1.0, 0.0, 0.0}, e2{0.0, 1.0, 0.0}, e3{0.0, 0.0, 1.0};
  bool cartesian = true;  ///< (x̂, ŷ, ẑ): vectors are returned as they are, bit for bit
  /// The components (a·e1, a·e2, a·e3) of the Cartesian vector a.
  Vec3 operator()(const Vec3& a) const { return cartesian ? a : Vec3{dot(a, e1), dot(a, e2), dot(a, e3)}; }
};

/// Volume of the part of a sphere (radius R) below the plane at height h above its centre.
double sphere_below(double R, double h);

/// Volume of the part of a sphere (radius R, centre at distance d from the axis) inside the
/// infinite cylinder of radius rho about that axis.
double sphere_in_cylinder(double R, double d, double rho);

/// Area of the intersection of two discs of radii a and b whose centres are d apart.
double disc_overlap_area(double a, double b, double d);

/// Volume of the part of a sphere (radius R, centre at the origin) with y < e and z0 < z < z1.
double sphere_below_in_slab(double R, double e, double z0, double z1);

/// Volume of the part of a sphere (radius R, centre at distance d from a z-parallel axis, at
/// height 0) inside the cylinder of radius rho about that axis and with z0 < z < z1.
double sphere_in_cylinder_slab(double R, double d, double rho, double z0, double z1);

struct Bins {
  Axis axis = Axis::y;
  int n = 1;
  double lo = 0.0, hi = 1.0;  ///< range of the binned coordinate (r ≥ 0 for shells)
  double cx = 0.0, cy = 0.0;  ///< shells: the axis passes through (cx, cy), parallel to z
  bool periodic = false;      ///< slabs: the binned axis is periodic with the period below
  double period_lo = 0.0, period = 0.0;
  /// Slabs: the cross-section area normal to the axis; shells: the height along z. Sets V_bin.
  double extent = 1.0;
  /// Shells: the fraction of the full turn the data cover (a periodic sector of angle Θ: Θ/2π).
  double turn_fraction = 1.0;

  /// 2-D cells: n2 > 0 slabs of a second axis (x, y or z, not `axis`; z when `axis` is r) over
  /// [lo2, hi2]; cell (k1, k2) has index k1·n2 + k2. Then `extent` is, for slab × slab cells, the
  /// box length along the third axis (V = w1 w2 extent) and is unused for shell × z cells
  /// (V = turn_fraction π (r2² − r1²) w2). n2 = 0: 1-D bins.
  int n2 = 0;
  Axis axis2 = Axis::z;
  double lo2 = 0.0, hi2 = 1.0;
  bool periodic2 = false;
  double period2 = 0.0;
  /// n2 = 1 that only restricts the bins to lo2 < s2 < hi2 (`--z-range`): written as 1-D bins.
  bool restrict_only = false;

  int count() const { return n2 > 0 ? n * n2 : n; }
  double edge(int k) const { return k == n ? hi : lo + (hi - lo) * k / n; }
  double center(int k) const { return 0.5 * (edge(k) + edge(k + 1)); }
  double edge2(int k) const { return k == n2 ? hi2 : lo2 + (hi2 - lo2) * k / n2; }
  double center2(int k) const { return 0.5 * (edge2(k) + edge2(k + 1)); }
  /// Volume of bin (or cell) k.
  double volume(int k) const;

  /// Appends (bin, volume inside it) for the sphere of radius R at c, periodic images included.
  void sphere(const Vec3& c, double R, std::vector<std::pair<int, double>>& out) const;
  /// Appends (bin, fraction of the segment inside it) for the segment from a to a + b.
  void segment(const Vec3& a, const Vec3& b, std::vector<std::pair<int, double>>& out) const;
  /// The bin holding point p (periodic images considered), or −1.
  int locate(const Vec3& p) const;

  /// Whether the fields are polar (shells and r–z cells) rather than Cartesian (slabs, slab × slab).
  bool polar() const { return axis == Axis::r; }
  /// The basis of the bins' frame at the point p. Slabs: (x̂, ŷ, ẑ). Shells and r–z cells: the
  /// local polar basis at p (SPEC §2.2: u streamwise θ, v radial r, w vertical z),
  /// (e_θ, e_r, ẑ) with e_r = ((p_x − cx), (p_y − cy), 0)/r and e_θ = ẑ × e_r; on the axis (r = 0)
  /// e_r = x̂. A particle's velocity is taken in the basis at its centre, a contact's force and
  /// branch vector in the basis at its contact point.
  Basis basis_at(const Vec3& p) const;
};

}  // namespace demix::analysis
