#include "demix/boundary/periodic.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "demix/core/error.hpp"

namespace demix {

ImageTransform ImageTransform::then(const ImageTransform& o) const {
  // o(this(x)) = R_o (R x + t) + t_o
  ImageTransform r;
  const double minus_os = -o.s;  // sums of products only (see rotate_z)
  r.c = o.c * c + minus_os * s;
  r.s = o.s * c + o.c * s;
  r.shift = o.point(shift);
  return r;
}

ImageTransform Domain::wrap(const Vec3& x) const {
  ImageTransform t;
  Vec3 y = x;
  for (int k = 0; k < 3; ++k) {
    if (!periodic[k]) continue;
    const double L = length(k);
    if (y[k] < lo[k] || y[k] >= hi[k]) {
      const double n = std::floor((y[k] - lo[k]) / L);
      t.shift[k] = -n * L;
      y[k] += t.shift[k];
      if (y[k] >= hi[k]) {  // rounding at the upper face
        y[k] -= L;
        t.shift[k] -= L;
      }
    }
  }
  if (has_sector()) {
    const double theta = std::atan2(y.y, y.x);  // (−π, π]
    if (theta < 0.0 || theta >= sector_angle) {
      const double turn = -std::floor(theta / sector_angle) * sector_angle;
      t = t.then(ImageTransform{std::cos(turn), std::sin(turn), {}});
    }
  }
  return t;
}

void Domain::validate(double cutoff) const {
  for (int k = 0; k < 3; ++k) {
    if (!periodic[k]) continue;
    if (!(length(k) >= 2.0 * cutoff)) {
      throw InputError(
          fmt::format("periodic length along axis {} is {} m; it must be at least twice the interaction range "
                      "({} m = largest diameter + skin) so that no particle meets two images of one partner",
                      "xyz"[k], length(k), 2.0 * cutoff));
    }
  }
  if (sector_angle < 0.0 || sector_angle > std::numbers::pi) {
    throw InputError(fmt::format("sector angle {} rad is invalid; allowed: 0 < angle <= pi", sector_angle));
  }
  if (has_sector() && !(sector_chord(sector_inner_radius) >= 2.0 * cutoff)) {
    // Spring look-up is keyed by the partner's id: a partner met through two images would be
    // ambiguous. The chord, not the arc, is the distance between the two images of a point.
    const double need = 2.0 * std::asin(std::min(1.0, cutoff / std::max(sector_inner_radius, 1e-300)));
    throw InputError(fmt::format(
        "sector of {:g} rad at the inner radius R_i = {:g} m: the chord between its faces, 2 R_i sin(angle/2) "
        "= {:.4g} m, is shorter than two interaction ranges ({:.4g} m = 2 x (largest diameter + skin)), so a "
        "particle could meet two images of one partner; allowed: angle >= {} at this R_i, or a larger R_i",
        sector_angle, sector_inner_radius, sector_chord(sector_inner_radius), 2.0 * cutoff,
        sector_inner_radius > cutoff ? fmt::format("{:.4g} rad", need) : std::string("(none: R_i too small)")));
  }
}

double Domain::sector_chord(double r) const { return 2.0 * r * std::sin(0.5 * sector_angle); }

void make_ghosts(Particles& p, const Domain& d, double cutoff, std::vector<GhostLink>& links) {
  if (links.capacity() < links.size() + links.size() / 8 + 16) links.reserve(links.size() + links.size() / 4 + 64);
  links.clear();
  auto add = [&](std::size_t src, const ImageTransform& step) {
    const std::size_t owner = src < p.n_owned ? src : links[src - p.n_owned].owner;
    const ImageTransform base = src < p.n_owned ? ImageTransform{} : links[src - p.n_owned].transform;
    const ImageTransform t = base.then(step);
    links.push_back({owner, t});
    p.add_ghost(owner, t.point(p.pos[owner]), t.vector(p.vel[owner]), t.vector(p.omega[owner]));
  };
  for (int k = 0; k < 3; ++k) {
    if (!d.periodic[k]) continue;
    const double L = d.length(k);
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double xk = p.pos[i][k];
      ImageTransform up, down;
      up.shift[k] = L;
      down.shift[k] = -L;
      if (xk < d.lo[k] + cutoff) add(i, up);
      if (xk >= d.hi[k] - cutoff) add(i, down);
    }
  }
  if (d.has_sector()) {
    const double th = d.sector_angle;
    const ImageTransform forward{std::cos(th), std::sin(th), {}};
    const ImageTransform backward{std::cos(th), -std::sin(th), {}};
    const std::size_t n = p.size();
    // Distance from x to the face at angle phi, a half-plane bounded by the z axis.
    auto to_face = [](const Vec3& x, double c, double s) {
      const double along = x.x * c + x.y * s;
      return along > 0.0 ? std::fabs(x.x * s - x.y * c) : std::hypot(x.x, x.y);
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (to_face(p.pos[i], 1.0, 0.0) < cutoff) add(i, forward);
      if (to_face(p.pos[i], std::cos(th), std::sin(th)) < cutoff) add(i, backward);
    }
  }
}

void refresh_ghosts(Particles& p, const std::vector<GhostLink>& links) {
  const std::size_t n0 = p.n_owned;
  for (std::size_t g = 0; g < links.size(); ++g) {
    const GhostLink& l = links[g];
    p.pos[n0 + g] = l.transform.point(p.pos[l.owner]);
    p.vel[n0 + g] = l.transform.vector(p.vel[l.owner]);
    p.omega[n0 + g] = l.transform.vector(p.omega[l.owner]);
  }
}

}  // namespace demix
