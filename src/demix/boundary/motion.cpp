#include "demix/boundary/motion.hpp"

#include <cmath>

namespace demix {

Vec3 rotate_about(const Vec3& v, const Vec3& a, double c, double s) {
  return c * v + s * cross(a, v) + ((1.0 - c) * dot(a, v)) * a;
}

Motion Motion::rotating(double rate, const Vec3& point, const Vec3& dir) {
  Motion m;
  m.kind = Kind::rotation;
  m.omega = rate;
  m.axis_point = point;
  m.axis_dir = dir / norm(dir);
  return m;
}

Vec3 Motion::velocity_at(const Vec3& x, double t) const {
  if (!active(t)) return {};
  if (kind == Kind::translation) return velocity;
  return cross(omega * axis_dir, x - axis_point);
}

Vec3 Motion::angular_velocity(double t) const {
  if (!active(t) || kind != Kind::rotation) return {};
  return omega * axis_dir;
}

Vec3 Motion::advance_point(const Vec3& x, double t, double dt) const {
  if (!active(t)) return x;
  if (kind == Kind::translation) return x + dt * velocity;
  const double angle = omega * dt;
  return axis_point + rotate_about(x - axis_point, axis_dir, std::cos(angle), std::sin(angle));
}

Vec3 Motion::advance_direction(const Vec3& d, double t, double dt) const {
  if (!active(t) || kind != Kind::rotation) return d;
  const double angle = omega * dt;
  return rotate_about(d, axis_dir, std::cos(angle), std::sin(angle));
}

}  // namespace demix
