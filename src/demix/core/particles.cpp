#include "demix/core/particles.hpp"

#include <cassert>

namespace demix {

std::size_t Particles::add(std::int64_t global_id, int species_index, double r, double m, const Vec3& x, const Vec3& v,
                           const Vec3& w, int motion_group) {
  assert(size() == n_owned && "add owned particles before ghosts exist");
  const bool free = motion_group == kFreeParticle;
  id.push_back(global_id);
  species.push_back(species_index);
  motion.push_back(motion_group);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(free ? 1.0 / m : 0.0);
  inv_inertia.push_back(free ? 1.0 / (0.4 * m * r * r) : 0.0);
  pos.push_back(x);
  vel.push_back(v);
  omega.push_back(w);
  force.emplace_back();
  torque.emplace_back();
  return n_owned++;
}

void Particles::add_ghost(std::size_t owner, const Vec3& x, const Vec3& v, const Vec3& w) {
  id.push_back(id[owner]);
  species.push_back(species[owner]);
  motion.push_back(motion[owner]);
  radius.push_back(radius[owner]);
  mass.push_back(mass[owner]);
  inv_mass.push_back(inv_mass[owner]);
  inv_inertia.push_back(inv_inertia[owner]);
  pos.push_back(x);
  vel.push_back(v);
  omega.push_back(w);
  force.emplace_back();
  torque.emplace_back();
}

void Particles::drop_ghosts() {
  const std::size_t n = n_owned;
  id.resize(n);
  species.resize(n);
  motion.resize(n);
  radius.resize(n);
  mass.resize(n);
  inv_mass.resize(n);
  inv_inertia.resize(n);
  pos.resize(n);
  vel.resize(n);
  omega.resize(n);
  force.resize(n);
  torque.resize(n);
}

void Particles::reserve(std::size_t n) {
  id.reserve(n);
  species.reserve(n);
  motion.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inv_mass.reserve(n);
  inv_inertia.reserve(n);
  pos.reserve(n);
  vel.reserve(n);
  omega.reserve(n);
  force.reserve(n);
  torque.reserve(n);
}

namespace {
template <class T>
void apply_order(std::vector<T>& a, const std::vector<std::size_t>& order, std::vector<T>& tmp, int threads) {
  if (tmp.capacity() < a.capacity()) tmp.reserve(a.capacity());  // both halves keep room for ghosts
  tmp.resize(order.size());
  T* out = tmp.data();
  const T* in = a.data();
  const std::size_t* o = order.data();
  const std::size_t n = order.size();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) out[k] = in[o[k]];
  a.swap(tmp);
}
}  // namespace

void Particles::permute(const std::vector<std::size_t>& order, int threads) {
  threads = threads > 1 ? threads : 1;
  assert(size() == n_owned && order.size() == n_owned);
  apply_order(id, order, scratch.i64, threads);
  apply_order(species, order, scratch.i32, threads);
  apply_order(motion, order, scratch.i32, threads);
  apply_order(radius, order, scratch.f64, threads);
  apply_order(mass, order, scratch.f64, threads);
  apply_order(inv_mass, order, scratch.f64, threads);
  apply_order(inv_inertia, order, scratch.f64, threads);
  apply_order(pos, order, scratch.v3, threads);
  apply_order(vel, order, scratch.v3, threads);
  apply_order(omega, order, scratch.v3, threads);
  apply_order(force, order, scratch.v3, threads);
  apply_order(torque, order, scratch.v3, threads);
}

}  // namespace demix
