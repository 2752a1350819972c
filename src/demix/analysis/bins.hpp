#pragma once
// Bins for coarse-graining [3.16]: slabs normal to x, y or z, or cylindrical shells in r about an
// axis parallel to z. A sphere contributes the exact part of its volume inside each bin (sphere–
// slab in closed form, sphere–shell by tanh–sinh quadrature of the exact disc–disc overlap area
// over the sphere's slices, to better than 1e-12 relative); periodic images along a periodic slab
// axis are included, so a sphere straddling a periodic face adds to the bins on both sides.
#include <utility>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix::analysis {

enum class Axis { x = 0, y = 1, z = 2, r = 3 };

/// Volume of the part of a sphere (radius R) below the plane at height h above its centre.
double sphere_below(double R, double h);

/// Volume of the part of a sphere (radius R, centre at distance d from the axis) inside the
/// infinite cylinder of radius rho about that axis.
double sphere_in_cylinder(double R, double d, double rho);

/// Area of the intersection of two discs of radii a and b whose centres are d apart.
double disc_overlap_area(double a, double b, double d);

struct Bins {
  Axis axis = Axis::y;
  int n = 1;
  double lo = 0.0, hi = 1.0;   ///< range of the binned coordinate (r ≥ 0 for shells)
  double cx = 0.0, cy = 0.0;   ///< shells: the axis passes through (cx, cy), parallel to z
  bool periodic = false;       ///< slabs: the binned axis is periodic with the period below
  double period_lo = 0.0, period = 0.0;
  /// Slabs: the cross-section area normal to the axis; shells: the height along z. Sets V_bin.
  double extent = 1.0;
  /// Shells: the fraction of the full turn the data cover (a periodic sector of angle Θ: Θ/2π).
  double turn_fraction = 1.0;

  double edge(int k) const { return k == n ? hi : lo + (hi - lo) * k / n; }
  double center(int k) const { return 0.5 * (edge(k) + edge(k + 1)); }
  double volume(int k) const;

  /// Appends (bin, volume inside it) for the sphere of radius R at c, periodic images included.
  void sphere(const Vec3& c, double R, std::vector<std::pair<int, double>>& out) const;
  /// Appends (bin, fraction of the segment inside it) for the segment from a to a + b.
  void segment(const Vec3& a, const Vec3& b, std::vector<std::pair<int, double>>& out) const;
  /// The bin holding point p (periodic images considered), or −1.
  int locate(const Vec3& p) const;
};

}  // namespace demix::analysis
