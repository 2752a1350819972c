#pragma once
// The wall list: for each free particle, the walls it may touch before the next list build, with
// the tangential spring of each (particle, wall) entry [3.12]; and the kernel that adds the wall
// contacts and gravity to a particle's force.
//
// Free particles within R + skin of a wall at the build (they move less than the skin before the
// next one: engine/rebuild_check.hpp) have an entry for it; a moving wall is always listed (it may
// close in by more than the skin). Far fewer entries than particles × walls: most particles are
// nowhere near a wall, and prescribed ones never need one. A wall's spring lives in the frame of
// its particle, like the pair springs (engine/contact_history.hpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demix/boundary/motion.hpp"
#include "demix/boundary/periodic.hpp"
#include "demix/boundary/walls.hpp"
#include "demix/contact/contact_model.hpp"
#include "demix/contact/laws.hpp"
#include "demix/core/buffers.hpp"
#include "demix/core/particles.hpp"

namespace demix {

/// Whether a particle at x with radius r may touch wall w before the next build (skin: the list's).
bool wall_in_reach(const Walls& walls, std::size_t w, const Vec3& x, double r, double skin);

/// The law's coefficients for particle i against a wall of material slot `slot`.
inline PairParams wall_pair_params(const ContactModel& model, const Particles& P, std::size_t i, int slot) {
  if (!model.per_contact_radii) return model.table_wall_params(P.species[i], slot);
  return model.wall_entry(P.species[i], model.wall_materials[static_cast<std::size_t>(slot)])
      .at(P.radius[i], P.mass[i]);
}

class WallList {
 public:
  /// Entries of particle i: [begin(i), end(i)), in wall order.
  std::uint32_t begin(std::size_t i) const { return first_[i]; }
  std::uint32_t end(std::size_t i) const { return first_[i + 1]; }
  std::size_t wall(std::uint32_t e) const { return wall_of_[e]; }
  const Vec3& spring(std::uint32_t e) const { return spring_[e]; }
  std::size_t size() const { return wall_of_.size(); }
  Vec3* springs() { return spring_.data(); }
  std::vector<Vec3>& spring_vector() { return spring_; }
  /// Entry of particle i for wall w, or -1.
  long entry(std::size_t i, std::size_t w) const;

  /// No entries for n particles.
  void reset(std::size_t n);
  /// Builds the list from the current positions; spring_of(i, w) gives each entry's spring.
  template <class SpringOf>
  void build(const Particles& P, const Walls& walls, double skin, int threads, const SpringOf& spring_of);
  /// Before a rebuild: the current entries become the previous ones (previous_spring()).
  void keep_for_hand_over();
  /// The spring of the previous build's entry (old_i, w), or zero.
  Vec3 previous_spring(std::uint32_t old_i, std::size_t w) const;
  /// A particle rotated into the primary sector: its springs rotate with it.
  void rotate(std::size_t i, const ImageTransform& t);
  /// The springs as an n × walls table (a checkpoint), zero where no entry.
  std::vector<Vec3> dense(std::size_t n, std::size_t n_walls) const;

  std::size_t memory_bytes() const;

 private:
  std::vector<std::uint32_t> first_, wall_of_;
  std::vector<Vec3> spring_;
  std::vector<std::uint32_t> old_first_, old_wall_of_;  ///< the previous build's, for the hand-over
  std::vector<Vec3> old_spring_;
};

template <class SpringOf>
void WallList::build(const Particles& P, const Walls& walls, double skin, int threads, const SpringOf& spring_of) {
  const std::size_t n = P.n_owned, nw = walls.size();
  const int T = threads;
  reserve_with_headroom(first_, n + 1);
  first_.assign(n + 1, 0);
  std::uint32_t* wf = first_.data();
  if (nw > 0) {
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t c = 0;
      if (P.is_free(i)) {
        for (std::size_t w = 0; w < nw; ++w) c += wall_in_reach(walls, w, P.pos[i], P.radius[i], skin) ? 1u : 0u;
      }
      wf[i + 1] = c;
    }
    for (std::size_t i = 0; i < n; ++i) wf[i + 1] += wf[i];
  }
  const std::size_t m = wf[n];
  reserve_with_headroom(wall_of_, m);
  reserve_with_headroom(spring_, m);
  wall_of_.resize(m);
  spring_.resize(m);
  if (m == 0) return;
  std::uint32_t* wo = wall_of_.data();
  Vec3* ws = spring_.data();
#pragma omp parallel for num_threads(T) schedule(static) if (T > 1)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t e = wf[i];
    if (e == wf[i + 1]) continue;
    for (std::size_t w = 0; w < nw; ++w) {
      if (!wall_in_reach(walls, w, P.pos[i], P.radius[i], skin)) continue;
      wo[e] = static_cast<std::uint32_t>(w);
      ws[e++] = spring_of(i, w);
    }
  }
}

/// What the wall and gravity kernel reads besides the particles and the list.
struct WallForceInputs {
  const Walls& walls;
  const std::vector<Motion>& motions;
  const ContactModel& model;
  const int* wall_slot;  ///< material slot of each wall
  Vec3 gravity;          ///< m/s²
  double time;           ///< of the force evaluation (wall velocities), s
  double overlap_limit;  ///< deepest overlap allowed, as a fraction of R (infinity: none)
  Vec3* applied;         ///< if set: the force of each entry is kept here
};

/// How far ahead the kernel (and the drift) ask for the lines of particles that lower thread
/// ranges read with intent to write (engine/thread_ranges.hpp). Those lines are shared with another
/// core after its pair loop, and a store to them waits for the other copy's invalidation (about
/// 270 ns on the 2-core development VM); fetched ahead, the invalidations overlap.
constexpr std::size_t kWriteAhead = 24;

/// Wall contacts and gravity of the free particles [b, e), then the kick v += kick F/m,
/// ω += kick M/J of each (kick 0: none). Each particle only touches its own force, which is
/// complete once its walls are added: the kick follows in the same pass, and the walls see the
/// velocity before it. shared: lower ranges read these particles (their lines are fetched for
/// writing ahead). Overlaps beyond the limit are recorded in `deep`.
template <class Law, class Springs>
void add_wall_forces_and_gravity(Particles& P, const WallList& list, const WallForceInputs& in, Springs ws,
                                 std::size_t b, std::size_t e, double kick, DeepContact& deep, bool shared) {
  const bool clamp = in.model.clamp_normal;
  const std::size_t n_planes = in.walls.planes.size();
  for (std::size_t i = b; i < e; ++i) {
    if (shared && i + kWriteAhead < e) {
      __builtin_prefetch(&P.vel[i + kWriteAhead], 1);
      __builtin_prefetch(&P.omega[i + kWriteAhead], 1);
    }
    if (!P.is_free(i)) continue;
    P.force[i] += P.mass[i] * in.gravity;
    const double ri = P.radius[i];
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::size_t w = list.wall(k);
      if (w < n_planes) {
        // A plane is out of reach when the centre is at least R from it (wall_contact's test,
        // without the call).
        const PlaneWall& pl = in.walls.planes[w];
        if (ri - dot(P.pos[i] - pl.point, pl.normal) <= 0.0) {
          ws.separated(k);
          continue;
        }
      }
      const WallContact g = in.walls.contact(w, P.pos[i], ri);
      if (g.overlap <= 0.0) {
        ws.separated(k);
        continue;
      }
      if (g.overlap > in.overlap_limit * ri && g.overlap / ri > deep.fraction) {
        deep = {g.overlap / ri, P.id[i], -1 - static_cast<std::int64_t>(w)};
      }
      const int mo = in.walls.motion(w);
      const Vec3 v_wall = mo >= 0 ? in.motions[static_cast<std::size_t>(mo)].velocity_at(g.point, in.time) : Vec3{};
      const Vec3 vrel = v_wall - (P.vel[i] + cross(P.omega[i], ri * g.normal));
      const Vec3 vt = tangential_part(vrel, g.normal);
      const Vec3 xi_t = ws.load(k, g.normal, vt);
      const ContactForce c = evaluate_contact<Law>(wall_pair_params(in.model, P, i, in.wall_slot[w]), g.overlap,
                                                   g.normal, vrel, xi_t, clamp);
      ws.store(k, c.spring, vt);
      if (in.applied != nullptr) in.applied[k] = c.force;
      P.force[i] += c.force;
      P.torque[i] += cross(ri * g.normal, c.tangential);
    }
    if (kick != 0.0) {
      P.vel[i] += (kick * P.inv_mass[i]) * P.force[i];
      P.omega[i] += (kick * P.inv_inertia[i]) * P.torque[i];
    }
  }
}

}  // namespace demix
