#include "demix/analysis/bins.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <numbers>

namespace demix::analysis {

namespace {

constexpr double kPi = std::numbers::pi;

/// Tanh–sinh nodes on [0, 1]: abscissa u, its complement 1 − u (computed without cancellation)
/// and the weight. Step 1/16 up to |t| = 3.4: the integrands below (analytic inside each piece,
/// algebraic endpoint singularities) are integrated to about 1e-15 relative.
struct Node {
  double u, one_minus_u, w;
};

const std::vector<Node>& tanh_sinh_nodes() {
  static const std::vector<Node> nodes = [] {
    std::vector<Node> v;
    const double h = 1.0 / 16.0;
    for (int k = -54; k <= 54; ++k) {
      const double t = k * h;
      const double s = 0.5 * kPi * std::sinh(t);
      const double c = std::cosh(s);
      // x = tanh(s) on [-1, 1] → u = (1 + x)/2; 1 − u = 1/(1 + e^{2s}), u = 1/(1 + e^{−2s}).
      const double u = 1.0 / (1.0 + std::exp(-2.0 * s));
      const double um = 1.0 / (1.0 + std::exp(2.0 * s));
      const double w = h * 0.5 * 0.5 * kPi * std::cosh(t) / (c * c);  // dx/dt · h, times 1/2 for u
      v.push_back({u, um, w});
    }
    return v;
  }();
  return nodes;
}

/// ∫_{z0}^{z1} g(a(z)) dz over slices of a sphere of radius R, a(z) = sqrt(R² − z²) the slice's
/// radius, −R ≤ z0 < z1 ≤ R; split where a equals one of `kinks` (g is only continuous there) and
/// integrated piecewise by tanh–sinh. R ∓ z are formed from the piece ends without cancellation.
template <class G>
double slice_integral(double R, double z0, double z1, std::initializer_list<double> kinks, G g) {
  std::array<double, 8> cuts{};
  std::size_t nc = 0;
  cuts[nc++] = z0;
  for (double k : kinks) {
    if (!(k > 0.0 && k < R)) continue;
    const double h = std::sqrt((R - k) * (R + k));
    for (double zc : {-h, h}) {
      if (zc > z0 && zc < z1 && nc < cuts.size() - 1) cuts[nc++] = zc;
    }
  }
  cuts[nc++] = z1;
  for (std::size_t i = 1; i < nc; ++i)  // insertion sort (std::sort trips GCC 12's -Warray-bounds here)
    for (std::size_t j = i; j > 0 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
  const auto& nodes = tanh_sinh_nodes();
  double sum = 0.0;
  for (std::size_t p = 0; p + 1 < nc; ++p) {
    const double a0 = cuts[p], a1 = cuts[p + 1], L = a1 - a0;
    if (!(L > 0.0)) continue;
    const double rm = R - a1, rp = R + a0;  // ≥ 0
    double part = 0.0;
    for (const Node& q : nodes) {
      const double Rmz = rm + L * q.one_minus_u, Rpz = rp + L * q.u;
      part += q.w * g(std::sqrt(std::max(0.0, Rmz * Rpz)));
    }
    sum += part * L;
  }
  return sum;
}

/// Area of the part of a disc of radius a (centre at 0) with y < e.
double disc_below(double a, double e) {
  if (a <= 0.0 || e <= -a) return 0.0;
  if (e >= a) return kPi * a * a;
  const double t = e / a;
  return a * a * (0.5 * kPi + std::asin(t)) + e * std::sqrt((a - e) * (a + e));
}

/// Shifts m·period (m integer) of a coordinate s such that [s − R, s + R] + shift meets [lo, hi];
/// just 0 when not periodic.
std::vector<double> image_shifts(double s, double R, double lo, double hi, bool periodic, double period) {
  if (!periodic || period <= 0.0) return {0.0};
  std::vector<double> out;
  const double m0 = std::floor((lo - (s + R)) / period), m1 = std::ceil((hi - (s - R)) / period);
  for (double m = m0; m <= m1; m += 1.0) {
    const double si = s + m * period;
    if (si + R > lo && si - R < hi) out.push_back(m * period);
  }
  return out;
}

}  // namespace

double sphere_below_in_slab(double R, double e, double z0, double z1) {
  z0 = std::max(z0, -R);
  z1 = std::min(z1, R);
  if (!(z1 > z0) || e <= -R) return 0.0;
  if (e >= R) return sphere_below(R, z1) - sphere_below(R, z0);
  if (z0 <= -R && z1 >= R) return sphere_below(R, e);  // every slice: the sphere–plane cap
  return slice_integral(R, z0, z1, {std::fabs(e)}, [e](double a) { return disc_below(a, e); });
}

double sphere_in_cylinder_slab(double R, double d, double rho, double z0, double z1) {
  z0 = std::max(z0, -R);
  z1 = std::min(z1, R);
  if (!(z1 > z0) || rho <= 0.0 || rho <= d - R) return 0.0;
  if (rho >= d + R) return sphere_below(R, z1) - sphere_below(R, z0);
  if (z0 <= -R && z1 >= R) return sphere_in_cylinder(R, d, rho);  // every slice (symmetric in z)
  return slice_integral(R, z0, z1, {std::fabs(rho - d), rho + d},
                        [d, rho](double a) { return disc_overlap_area(a, rho, d); });
}

double sphere_below(double R, double h) {
  if (h <= -R) return 0.0;
  if (h >= R) return 4.0 / 3.0 * kPi * R * R * R;
  const double a = R + h;
  return kPi * a * a * (3.0 * R - a) / 3.0;  // cap of height a: π a² (3R − a)/3
}

double disc_overlap_area(double a, double b, double d) {
  if (a <= 0.0 || b <= 0.0) return 0.0;
  if (d >= a + b) return 0.0;
  if (d <= std::fabs(a - b)) {
    const double m = std::min(a, b);
    return kPi * m * m;
  }
  const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
  const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
  const double k = std::max(0.0, (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b));
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt(k);
}

double sphere_in_cylinder(double R, double d, double rho) {
  const double full = 4.0 / 3.0 * kPi * R * R * R;
  if (rho <= 0.0 || rho <= d - R) return 0.0;
  if (rho >= d + R) return full;
  // V = 2 ∫_0^R A(a(z)) dz with a(z) = sqrt(R² − z²), the slice's radius, and A the area of the
  // slice disc (centre at d) inside the disc of radius rho. A(a) has kinks where a = |rho − d|
  // and a = rho + d: integrate piecewise between the heights where these happen.
  std::array<double, 4> cuts{0.0, R, R, R};
  int nc = 1;
  for (double a : {std::fabs(rho - d), rho + d}) {
    if (a < R) cuts[static_cast<std::size_t>(nc++)] = std::sqrt((R - a) * (R + a));
  }
  if (nc == 3 && cuts[2] < cuts[1]) std::swap(cuts[1], cuts[2]);
  cuts[static_cast<std::size_t>(nc)] = R;
  const auto& nodes = tanh_sinh_nodes();
  double sum = 0.0;
  for (int p = 0; p < nc; ++p) {
    const double z0 = cuts[static_cast<std::size_t>(p)], z1 = cuts[static_cast<std::size_t>(p + 1)];
    const double L = z1 - z0;
    if (L <= 0.0) continue;
    double part = 0.0;
    for (const Node& q : nodes) {
      const double z = z0 + L * q.u;
      // R − z, accurately near the pole (the last piece ends at R).
      const double Rmz = p == nc - 1 ? L * q.one_minus_u : R - z;
      const double a = std::sqrt(std::max(0.0, Rmz * (R + z)));
      part += q.w * disc_overlap_area(a, rho, d);
    }
    sum += part * L;
  }
  return std::min(full, 2.0 * sum);
}

double Bins::volume(int k) const {
  if (n2 > 0) {
    const int k1 = k / n2;
    const double w2 = (hi2 - lo2) / n2;
    if (axis == Axis::r) {
      const double a = edge(k1), b = edge(k1 + 1);
      return kPi * (b * b - a * a) * w2 * turn_fraction;
    }
    return (edge(k1 + 1) - edge(k1)) * w2 * extent;
  }
  if (axis == Axis::r) {
    const double a = edge(k), b = edge(k + 1);
    return kPi * (b * b - a * a) * extent * turn_fraction;
  }
  return (edge(k + 1) - edge(k)) * extent;
}

void Bins::sphere(const Vec3& c, double R, std::vector<std::pair<int, double>>& out) const {
  const double w = (hi - lo) / n;
  if (n2 > 0) {
    // Rows of the second axis; in each, the cumulative volume below every edge of the first.
    const int a2 = static_cast<int>(axis2);
    const double w2 = (hi2 - lo2) / n2;
    const bool shell = axis == Axis::r;
    const double d = shell ? std::hypot(c.x - cx, c.y - cy) : 0.0;
    const double s1 = shell ? 0.0 : c[static_cast<int>(axis)];
    const std::vector<double> shifts1 =
        shell ? std::vector<double>{0.0} : image_shifts(s1, R, lo, hi, periodic, period);
    for (double sh2 : image_shifts(c[a2], R, lo2, hi2, periodic2, period2)) {
      const double s2 = c[a2] + sh2;
      const int r0 = std::max(0, static_cast<int>(std::floor((s2 - R - lo2) / w2)));
      const int r1 = std::min(n2 - 1, static_cast<int>(std::floor((s2 + R - lo2) / w2)));
      for (int k2 = r0; k2 <= r1; ++k2) {
        const double z0 = edge2(k2) - s2, z1 = edge2(k2 + 1) - s2;
        if (!(std::min(z1, R) > std::max(z0, -R))) continue;
        for (double sh1 : shifts1) {
          const double si = s1 + sh1;
          const double centre = shell ? d : si;
          int k0 = static_cast<int>(std::floor((centre - R - lo) / w));
          int k1 = static_cast<int>(std::floor((centre + R - lo) / w));
          k0 = std::max(k0, 0);
          k1 = std::min(k1, n - 1);
          if (k0 > k1) continue;
          auto cum = [&](double e) {
            return shell ? sphere_in_cylinder_slab(R, d, e, z0, z1) : sphere_below_in_slab(R, e - si, z0, z1);
          };
          double below = cum(edge(k0));
          for (int k = k0; k <= k1; ++k) {
            const double above = cum(edge(k + 1));
            if (above > below) out.emplace_back(k * n2 + k2, above - below);
            below = above;
          }
        }
      }
    }
    return;
  }
  if (axis == Axis::r) {
    const double d = std::hypot(c.x - cx, c.y - cy);
    int k0 = static_cast<int>(std::floor((d - R - lo) / w));
    int k1 = static_cast<int>(std::floor((d + R - lo) / w));
    k0 = std::max(k0, 0);
    k1 = std::min(k1, n - 1);
    if (k0 > k1) return;
    double below = sphere_in_cylinder(R, d, edge(k0));
    for (int k = k0; k <= k1; ++k) {
      const double above = sphere_in_cylinder(R, d, edge(k + 1));
      if (above > below) out.emplace_back(k, above - below);
      below = above;
    }
    return;
  }
  const int ax = static_cast<int>(axis);
  auto add_image = [&](double s) {
    int k0 = static_cast<int>(std::floor((s - R - lo) / w));
    int k1 = static_cast<int>(std::floor((s + R - lo) / w));
    k0 = std::max(k0, 0);
    k1 = std::min(k1, n - 1);
    if (k0 > k1) return;
    double below = sphere_below(R, edge(k0) - s);
    for (int k = k0; k <= k1; ++k) {
      const double above = sphere_below(R, edge(k + 1) - s);
      if (above > below) out.emplace_back(k, above - below);
      below = above;
    }
  };
  const double s = c[ax];
  if (!periodic || period <= 0.0) {
    add_image(s);
    return;
  }
  const double m0 = std::floor((lo - (s + R)) / period), m1 = std::ceil((hi - (s - R)) / period);
  for (double m = m0; m <= m1; m += 1.0) {
    const double si = s + m * period;
    if (si + R > lo && si - R < hi) add_image(si);
  }
}

void Bins::segment(const Vec3& a, const Vec3& b, std::vector<std::pair<int, double>>& out) const {
  if (n2 > 0) {
    // Break the segment where it crosses an edge of either axis (periodic images included),
    // then give each piece to the cell holding its midpoint.
    std::vector<double> ts{0.0, 1.0};
    auto slab_cuts = [&](int ax, double l0, double h0, int nn, bool per, double P) {
      const double s0 = a[ax], ds = b[ax];
      if (ds == 0.0) return;
      const double smin = std::min(s0, s0 + ds), smax = std::max(s0, s0 + ds);
      const std::vector<double> sh = image_shifts(0.5 * (smin + smax), 0.5 * (smax - smin), l0, h0, per, P);
      for (double m : sh)
        for (int k = 0; k <= nn; ++k) {
          const double e = (k == nn ? h0 : l0 + (h0 - l0) * k / nn) - m;
          const double t = (e - s0) / ds;
          if (t > 0.0 && t < 1.0) ts.push_back(t);
        }
    };
    if (axis == Axis::r) {
      const double px = a.x - cx, py = a.y - cy, qx = b.x, qy = b.y;
      const double qq = qx * qx + qy * qy, pq = px * qx + py * qy, pp = px * px + py * py;
      if (qq > 0.0) {
        for (int k = 0; k <= n; ++k) {
          const double rho = edge(k);
          const double disc = pq * pq - qq * (pp - rho * rho);
          if (disc <= 0.0) continue;
          for (double t : {(-pq - std::sqrt(disc)) / qq, (-pq + std::sqrt(disc)) / qq})
            if (t > 0.0 && t < 1.0) ts.push_back(t);
        }
      }
    } else {
      slab_cuts(static_cast<int>(axis), lo, hi, n, periodic, period);
    }
    slab_cuts(static_cast<int>(axis2), lo2, hi2, n2, periodic2, period2);
    std::sort(ts.begin(), ts.end());
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      const double dt = ts[i + 1] - ts[i];
      if (!(dt > 0.0)) continue;
      const int k = locate(a + b * (0.5 * (ts[i] + ts[i + 1])));
      if (k >= 0) out.emplace_back(k, dt);
    }
    return;
  }
  if (axis == Axis::r) {
    const double px = a.x - cx, py = a.y - cy, qx = b.x, qy = b.y;
    const double qq = qx * qx + qy * qy, pq = px * qx + py * qy, pp = px * px + py * py;
    if (qq <= 0.0) {
      const int k = locate(a);
      if (k >= 0) out.emplace_back(k, 1.0);
      return;
    }
    // Measure of {t in [0, 1] : |p + t q| <= rho} (an interval: the disc is convex).
    auto inside = [&](double rho) {
      const double disc = pq * pq - qq * (pp - rho * rho);
      if (disc <= 0.0) return 0.0;
      const double sq = std::sqrt(disc);
      const double t0 = std::max(0.0, (-pq - sq) / qq), t1 = std::min(1.0, (-pq + sq) / qq);
      return std::max(0.0, t1 - t0);
    };
    const double tmin = std::clamp(-pq / qq, 0.0, 1.0);
    const double rmin = std::hypot(px + tmin * qx, py + tmin * qy);
    const double rmax = std::max(std::sqrt(pp), std::hypot(px + qx, py + qy));
    const double w = (hi - lo) / n;
    const int k0 = std::max(0, static_cast<int>(std::floor((rmin - lo) / w)));
    const int k1 = std::min(n - 1, static_cast<int>(std::floor((rmax - lo) / w)));
    double below = inside(edge(k0));
    for (int k = k0; k <= k1; ++k) {
      const double above = inside(edge(k + 1));
      if (above > below) out.emplace_back(k, above - below);
      below = above;
    }
    return;
  }
  const int ax = static_cast<int>(axis);
  const double s0 = a[ax], ds = b[ax];
  if (ds == 0.0) {
    const int k = locate(a);
    if (k >= 0) out.emplace_back(k, 1.0);
    return;
  }
  const double w = (hi - lo) / n;
  auto add_image = [&](double shift) {
    const double lo_s = std::min(s0, s0 + ds) + shift, hi_s = std::max(s0, s0 + ds) + shift;
    const int k0 = std::max(0, static_cast<int>(std::floor((lo_s - lo) / w)));
    const int k1 = std::min(n - 1, static_cast<int>(std::floor((hi_s - lo) / w)));
    for (int k = k0; k <= k1; ++k) {
      const double len = std::min(hi_s, edge(k + 1)) - std::max(lo_s, edge(k));
      if (len > 0.0) out.emplace_back(k, len / std::fabs(ds));
    }
  };
  if (!periodic || period <= 0.0) {
    add_image(0.0);
    return;
  }
  const double smin = std::min(s0, s0 + ds), smax = std::max(s0, s0 + ds);
  const double m0 = std::floor((lo - smax) / period), m1 = std::ceil((hi - smin) / period);
  for (double m = m0; m <= m1; m += 1.0) add_image(m * period);
}

Basis Bins::basis_at(const Vec3& p) const {
  Basis b;
  if (!polar()) return b;
  const double dx = p.x - cx, dy = p.y - cy, r = std::hypot(dx, dy);
  b.cartesian = false;
  const double c = r > 0.0 ? dx / r : 1.0, s = r > 0.0 ? dy / r : 0.0;
  b.e1 = {-s, c, 0.0};  // e_θ
  b.e2 = {c, s, 0.0};   // e_r
  return b;
}

int Bins::locate(const Vec3& p) const {
  if (n2 > 0) {
    Bins one = *this;
    one.n2 = 0;
    const int k1 = one.locate(p);
    if (k1 < 0) return -1;
    double s2 = p[static_cast<int>(axis2)];
    if (periodic2 && period2 > 0.0 && (s2 < lo2 || s2 >= hi2)) s2 += std::ceil((lo2 - s2) / period2) * period2;
    if (s2 < lo2 || s2 >= hi2) return -1;
    const int k2 = std::clamp(static_cast<int>(std::floor((s2 - lo2) / (hi2 - lo2) * n2)), 0, n2 - 1);
    return k1 * n2 + k2;
  }
  double s = 0.0;
  if (axis == Axis::r) {
    s = std::hypot(p.x - cx, p.y - cy);
  } else {
    s = p[static_cast<int>(axis)];
    if (periodic && period > 0.0 && (s < lo || s >= hi)) {
      // The image of p that lies in the range, if any.
      const double m = std::ceil((lo - s) / period);
      s += m * period;
    }
  }
  if (s < lo || s >= hi) return -1;
  const int k = static_cast<int>(std::floor((s - lo) / (hi - lo) * n));
  return std::clamp(k, 0, n - 1);
}

}  // namespace demix::analysis
