#pragma once
// Walls: infinite planes and cylinders. A wall only supplies geometry (overlap, normal, contact
// point) and the velocity of its surface; the contact law is the one used between particles,
// with R_eff = R_i and m_eff = m_i (a wall is infinitely large and heavy) and the wall's material.
#include <optional>
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

struct PlaneWall {
  Vec3 point;              ///< a point on the plane, m
  Vec3 normal{0, 0, 1};    ///< unit normal pointing into the region where particles are
  int material = 0;        ///< index into ContactModel::materials
  int motion = -1;         ///< index into the motion list, -1 = at rest
  std::string name;
};

struct CylinderWall {
  Vec3 axis_point;         ///< a point on the axis, m
  Vec3 axis_dir{0, 0, 1};  ///< unit axis direction
  double radius = 0.0;     ///< m
  bool particles_inside = true;  ///< particles live inside (r < radius) or outside
  int material = 0;
  int motion = -1;
  std::string name;
};

/// Geometry of a sphere touching a wall.
struct WallContact {
  double overlap;  ///< R − distance from the centre to the surface (> 0: in contact)
  Vec3 normal;     ///< unit vector from the sphere's centre towards the wall
  Vec3 point;      ///< the point on the wall surface closest to the centre
};

WallContact wall_contact(const PlaneWall& w, const Vec3& x, double r);
WallContact wall_contact(const CylinderWall& w, const Vec3& x, double r);

struct Walls {
  std::vector<PlaneWall> planes;
  std::vector<CylinderWall> cylinders;
  std::size_t size() const { return planes.size() + cylinders.size(); }
};

}  // namespace demix
