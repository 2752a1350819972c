#pragma once
// Prescribed rigid motions, shared by moving walls and by particle groups that are moved instead
// of integrated (glued base beads, fixed rough-wall beads).
#include <string>

#include "demix/core/vec3.hpp"

namespace demix {

struct Motion {
  enum class Kind { fixed, translation, rotation };
  Kind kind = Kind::fixed;
  Vec3 velocity;            ///< translation velocity V, m/s
  double omega = 0.0;       ///< rotation rate Ω about the axis, rad/s (right-handed)
  Vec3 axis_point;          ///< a point on the rotation axis, m
  Vec3 axis_dir{0, 0, 1};   ///< unit direction of the rotation axis
  double start_time = 0.0;  ///< before this time the motion is at rest (e.g. while filling), s
  std::string name;

  static Motion at_rest() { return {}; }
  static Motion translating(const Vec3& v) {
    Motion m;
    m.kind = Kind::translation;
    m.velocity = v;
    return m;
  }
  static Motion rotating(double rate, const Vec3& point = {}, const Vec3& dir = {0, 0, 1});

  bool active(double t) const { return kind != Kind::fixed && t >= start_time; }

  /// Velocity of the moving body at point x (V, or Ω â × (x − p)); zero before start_time.
  Vec3 velocity_at(const Vec3& x, double t) const;
  /// Angular velocity of the moving body (Ω â for rotations, else 0).
  Vec3 angular_velocity(double t) const;
  /// Where a point of the body at x is after a further time dt, starting at time t.
  Vec3 advance_point(const Vec3& x, double t, double dt) const;
  /// Where a direction fixed in the body points after a further time dt.
  Vec3 advance_direction(const Vec3& d, double t, double dt) const;
};

/// Rotation of vector v about the unit axis a by the angle with cosine c and sine s (Rodrigues).
Vec3 rotate_about(const Vec3& v, const Vec3& a, double c, double s);

}  // namespace demix
