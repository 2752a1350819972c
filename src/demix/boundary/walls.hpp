#pragma once
// Walls: infinite planes and cylinders. A wall only supplies geometry (overlap, normal, contact
// point) and the velocity of its surface; the contact law is the one used between particles,
// with R_eff = R_i and m_eff = m_i (a wall is infinitely large and heavy) and the wall's material.
#include <optional>
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// Part of a plane that exists (a split base is two planes with complementary regions). The
/// region is attached to the wall: it is measured from the wall's current point, so it moves
/// with a translating wall; a radial region stays put when the wall rotates about an axis
/// through its point. A contact counts only when the contact point lies in the region.
struct PlaneRegion {
  enum class Kind { everywhere, annulus, band };
  Kind kind = Kind::everywhere;
  double lo = 0.0;    ///< annulus: r_min; band: lowest coordinate along `dir`, m (inclusive)
  double hi = 0.0;    ///< annulus: r_max; band: highest coordinate along `dir`, m (exclusive)
  Vec3 dir{1, 0, 0};  ///< band: unit direction in the plane (fixed in space)

  static PlaneRegion everywhere() { return {}; }
  /// r_min ≤ r < r_max, r = distance in the plane from the wall's point.
  static PlaneRegion annulus(double r_min, double r_max) { return {Kind::annulus, r_min, r_max, {1, 0, 0}}; }
  /// lo ≤ (x − point)·dir < hi (±infinity for half-planes).
  static PlaneRegion band(const Vec3& dir, double lo, double hi) { return {Kind::band, lo, hi, dir}; }
  /// Whether `offset` (a point of the plane minus the wall's point; normal component ignored)
  /// lies in the region.
  bool contains(const Vec3& offset, const Vec3& normal) const;
};

struct PlaneWall {
  Vec3 point;            ///< a point on the plane, m
  Vec3 normal{0, 0, 1};  ///< unit normal pointing into the region where particles are
  int material = 0;      ///< index into ContactModel::materials
  int motion = -1;       ///< index into the motion list, -1 = at rest
  std::string name;
  PlaneRegion region{};  ///< where the plane exists (default: everywhere)
};

struct CylinderWall {
  Vec3 axis_point;               ///< a point on the axis, m
  Vec3 axis_dir{0, 0, 1};        ///< unit axis direction
  double radius = 0.0;           ///< m
  bool particles_inside = true;  ///< particles live inside (r < radius) or outside
  int material = 0;
  int motion = -1;
  std::string name;
};

/// Geometry of a sphere touching a wall.
struct WallContact {
  double overlap;  ///< R − distance from the centre to the surface (> 0: in contact; −1 when the
                   ///< closest point lies outside the wall's region)
  Vec3 normal;     ///< unit vector from the sphere's centre towards the wall
  Vec3 point;      ///< the point on the wall surface closest to the centre
};

WallContact wall_contact(const PlaneWall& w, const Vec3& x, double r);
WallContact wall_contact(const CylinderWall& w, const Vec3& x, double r);

/// All walls; wall w is planes[w] for w < planes.size(), else cylinders[w − planes.size()].
struct Walls {
  std::vector<PlaneWall> planes;
  std::vector<CylinderWall> cylinders;
  std::size_t size() const { return planes.size() + cylinders.size(); }
  int material(std::size_t w) const {
    return w < planes.size() ? planes[w].material : cylinders[w - planes.size()].material;
  }
  int motion(std::size_t w) const { return w < planes.size() ? planes[w].motion : cylinders[w - planes.size()].motion; }
  WallContact contact(std::size_t w, const Vec3& x, double r) const {
    return w < planes.size() ? wall_contact(planes[w], x, r) : wall_contact(cylinders[w - planes.size()], x, r);
  }
};

/// Where the walls are: what prescribed motion changes (the plane points and normals, the cylinder
/// axis points and directions), in the order of Walls. Saved at the start of a step (motion moves
/// the walls from it; an RK4 step that starts again returns to it) and in checkpoints.
struct WallPose {
  std::vector<Vec3> plane_points, plane_normals, cylinder_points, cylinder_axes;
};

/// The pose of `walls`.
WallPose pose_of(const Walls& walls);
/// The pose of `walls` into `pose`, reusing its storage (no allocation once it has the counts:
/// the engine saves the pose at every step).
void take_pose(const Walls& walls, WallPose& pose);
/// Puts `walls` in `pose`, which must have been taken of walls of the same counts.
void set_pose(Walls& walls, const WallPose& pose);
/// Whether `pose` has as many planes and cylinders as `walls`.
bool fits(const WallPose& pose, const Walls& walls);

}  // namespace demix
