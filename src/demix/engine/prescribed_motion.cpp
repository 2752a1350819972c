// Prescribed motion of particles (glued and rough layers, moving halves) and walls: positions from
// the step's start, velocities and spins at the end of the sub-step (boundary/motion.hpp).
#include "demix/engine/simulation.hpp"

namespace demix {

void Simulation::move_prescribed(double t, double h, const std::vector<Vec3>* from) {
  Particles& P = particles_;
  const std::size_t n = P.n_owned;
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (std::size_t i = 0; i < n; ++i) {
    if (!P.is_free(i)) move_one(i, t, h, from ? (*from)[i] : P.pos[i]);
  }
}

void Simulation::move_one(std::size_t i, double t, double h, const Vec3& start) {
  Particles& P = particles_;
  const Motion& m = motions_[static_cast<std::size_t>(P.motion[i])];
  P.pos[i] = m.advance_point(start, t, h);
  P.vel[i] = m.velocity_at(P.pos[i], t + h);
  P.omega[i] = m.angular_velocity(t + h);
}

void Simulation::save_wall_pose() { take_pose(walls_, wall_start_); }

void Simulation::move_walls(double t, double h) {
  const WallPose& s = wall_start_;
  for (std::size_t w = 0; w < walls_.planes.size(); ++w) {
    PlaneWall& pl = walls_.planes[w];
    if (pl.motion < 0) continue;
    const Motion& m = motions_[static_cast<std::size_t>(pl.motion)];
    pl.point = m.advance_point(s.plane_points[w], t, h);
    pl.normal = m.advance_direction(s.plane_normals[w], t, h);
  }
  for (std::size_t w = 0; w < walls_.cylinders.size(); ++w) {
    CylinderWall& c = walls_.cylinders[w];
    if (c.motion < 0) continue;
    const Motion& m = motions_[static_cast<std::size_t>(c.motion)];
    c.axis_point = m.advance_point(s.cylinder_points[w], t, h);
    c.axis_dir = m.advance_direction(s.cylinder_axes[w], t, h);
  }
}

}  // namespace demix
