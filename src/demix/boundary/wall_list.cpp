#include "demix/boundary/wall_list.hpp"

namespace demix {

bool wall_in_reach(const Walls& walls, std::size_t w, const Vec3& x, double r, double skin) {
  // A moving wall may close in on a particle by more than the skin between builds: always listed.
  if (walls.motion(w) >= 0) return true;
  const double reach = r + skin;
  if (w < walls.planes.size()) {
    // The whole plane, its region ignored: a particle may slide into the region meanwhile.
    const PlaneWall& pl = walls.planes[w];
    return reach - dot(x - pl.point, pl.normal) > 0.0;
  }
  return wall_contact(walls.cylinders[w - walls.planes.size()], x, reach).overlap > 0.0;
}

long WallList::entry(std::size_t i, std::size_t w) const {
  long found = -1;
  for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) {
    if (wall_of_[e] == w) found = e;
  }
  return found;
}

void WallList::reset(std::size_t n) {
  first_.assign(n + 1, 0);
  wall_of_.clear();
  spring_.clear();
}

void WallList::keep_for_hand_over() {
  old_first_.swap(first_);
  old_wall_of_.swap(wall_of_);
  old_spring_.swap(spring_);
}

Vec3 WallList::previous_spring(std::uint32_t old_i, std::size_t w) const {
  for (std::uint32_t e = old_first_[old_i]; e < old_first_[old_i + 1]; ++e) {
    if (old_wall_of_[e] == w) return old_spring_[e];
  }
  return {};
}

void WallList::rotate(std::size_t i, const ImageTransform& t) {
  for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) spring_[e] = t.vector(spring_[e]);
}

std::vector<Vec3> WallList::dense(std::size_t n, std::size_t n_walls) const {
  std::vector<Vec3> out(n * n_walls, Vec3{});
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t e = first_[i]; e < first_[i + 1]; ++e) out[i * n_walls + wall_of_[e]] = spring_[e];
  }
  return out;
}

std::size_t WallList::memory_bytes() const {
  return held(first_) + held(wall_of_) + held(spring_) + held(old_first_) + held(old_wall_of_) + held(old_spring_);
}

}  // namespace demix
