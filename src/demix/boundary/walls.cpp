#include "demix/boundary/walls.hpp"

#include <cmath>

namespace demix {

bool PlaneRegion::contains(const Vec3& offset, const Vec3& normal) const {
  switch (kind) {
    case Kind::everywhere:
      return true;
    case Kind::annulus: {
      const double rho = norm(offset - dot(offset, normal) * normal);
      return rho >= lo && rho < hi;
    }
    case Kind::band: {
      const double s = dot(offset, dir);
      return s >= lo && s < hi;
    }
  }
  return true;
}

WallContact wall_contact(const PlaneWall& w, const Vec3& x, double r) {
  const double d = dot(x - w.point, w.normal);  // signed distance into the particle region
  const Vec3 c = x - d * w.normal;
  if (r - d > 0.0 && !w.region.contains(c - w.point, w.normal)) return {-1.0, -w.normal, c};
  return {r - d, -w.normal, c};
}

WallContact wall_contact(const CylinderWall& w, const Vec3& x, double r) {
  const Vec3 rel = x - w.axis_point;
  const Vec3 radial = rel - dot(rel, w.axis_dir) * w.axis_dir;
  const double rho = norm(radial);
  const Vec3 out = rho > 0.0 ? radial / rho : Vec3{1, 0, 0};  // radial unit vector
  if (w.particles_inside) {
    const double gap = w.radius - rho;
    return {r - gap, out, x + gap * out};
  }
  const double gap = rho - w.radius;
  return {r - gap, -out, x - gap * out};
}

void take_pose(const Walls& walls, WallPose& p) {
  p.plane_points.resize(walls.planes.size());
  p.plane_normals.resize(walls.planes.size());
  p.cylinder_points.resize(walls.cylinders.size());
  p.cylinder_axes.resize(walls.cylinders.size());
  for (std::size_t w = 0; w < walls.planes.size(); ++w) {
    p.plane_points[w] = walls.planes[w].point;
    p.plane_normals[w] = walls.planes[w].normal;
  }
  for (std::size_t w = 0; w < walls.cylinders.size(); ++w) {
    p.cylinder_points[w] = walls.cylinders[w].axis_point;
    p.cylinder_axes[w] = walls.cylinders[w].axis_dir;
  }
}

WallPose pose_of(const Walls& walls) {
  WallPose p;
  take_pose(walls, p);
  return p;
}

void set_pose(Walls& walls, const WallPose& pose) {
  for (std::size_t w = 0; w < walls.planes.size(); ++w) {
    walls.planes[w].point = pose.plane_points[w];
    walls.planes[w].normal = pose.plane_normals[w];
  }
  for (std::size_t w = 0; w < walls.cylinders.size(); ++w) {
    walls.cylinders[w].axis_point = pose.cylinder_points[w];
    walls.cylinders[w].axis_dir = pose.cylinder_axes[w];
  }
}

bool fits(const WallPose& pose, const Walls& walls) {
  return pose.plane_points.size() == walls.planes.size() && pose.plane_normals.size() == walls.planes.size() &&
         pose.cylinder_points.size() == walls.cylinders.size() && pose.cylinder_axes.size() == walls.cylinders.size();
}

}  // namespace demix
