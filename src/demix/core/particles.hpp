#pragma once
// Structure-of-arrays particle store (SI units).
//
// Local indices [0, n_owned) are the particles this process integrates or moves; indices
// [n_owned, size()) are ghost copies made for periodic boundaries (and, later, for neighbouring
// MPI ranks). Every particle has a stable global id that survives reordering and restart.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// Motion group index of a particle that is integrated by the equations of motion [3.3].
inline constexpr int kFreeParticle = -1;

struct Particles {
  // Per-particle properties, one array each.
  std::vector<std::int64_t> id;     ///< stable global id
  std::vector<int> species;         ///< index into the species list
  std::vector<int> motion;          ///< kFreeParticle, or the prescribed-motion group index
  std::vector<double> radius;       ///< m
  std::vector<double> mass;         ///< kg (of the sphere itself, also for prescribed ones)
  std::vector<double> inv_mass;     ///< 1/kg; 0 for prescribed particles (infinitely heavy)
  std::vector<double> inv_inertia;  ///< 1/(kg m^2), J = 2/5 m R^2; 0 for prescribed particles
  std::vector<Vec3> pos;            ///< m
  std::vector<Vec3> vel;            ///< m/s
  std::vector<Vec3> omega;          ///< rad/s
  std::vector<Vec3> force;          ///< N, total on the particle (contacts + gravity)
  std::vector<Vec3> torque;         ///< N m

  std::size_t n_owned = 0;

  /// Scratch storage for permute(), kept so that reordering does not allocate in steady state.
  struct Scratch {
    std::vector<std::int64_t> i64;
    std::vector<int> i32;
    std::vector<double> f64;
    std::vector<Vec3> v3;
  } scratch;

  std::size_t size() const { return id.size(); }
  bool is_free(std::size_t i) const { return motion[i] == kFreeParticle; }

  /// Appends an owned particle; ghosts must not exist yet (call drop_ghosts first).
  std::size_t add(std::int64_t global_id, int species_index, double r, double m, const Vec3& x, const Vec3& v = {},
                  const Vec3& w = {}, int motion_group = kFreeParticle);

  /// Appends a ghost copy of owned particle `owner` with the given kinematics.
  void add_ghost(std::size_t owner, const Vec3& x, const Vec3& v, const Vec3& w);

  /// Removes all ghosts (keeps capacity, so rebuilding ghosts does not allocate in steady state).
  void drop_ghosts();

  /// Reserves room for n particles in every array.
  void reserve(std::size_t n);

  /// Reorders the owned particles: new index k holds old particle order[k]. Ghosts must be dropped.
  /// The copies run on `threads` OpenMP threads.
  void permute(const std::vector<std::size_t>& order, int threads = 1);
};

}  // namespace demix
