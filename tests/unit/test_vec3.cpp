// A rotation about z rounds each product, then the sum, wherever it is used (ghost refresh, the
// sector wrap, the springs' frames): a loop of rotations must give the bits of the formula
// evaluated one rounding at a time. GCC 12 vectorises "c x − s y, s x + c y" into a fused
// multiply-add-subtract even with -ffp-contract=off; before rotate_z avoided that form, a sector
// run's wrapped positions depended on whether the compiler vectorised the loop around the
// rotation (a restructuring of the rebuild changed them by 200 ulp).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "demix/boundary/periodic.hpp"
#include "demix/core/vec3.hpp"

namespace demix {
namespace {

/// c x − s y and s x + c y with every product and sum rounded on its own (volatile stores).
Vec3 rotate_reference(const Vec3& a, double c, double s) {
  volatile double cx = c * a.x, sy = s * a.y, sx = s * a.x, cy = c * a.y;
  volatile double x = cx - sy, y = sx + cy;
  return {x, y, a.z};
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The loops below are the shape the compiler vectorises (the engine's ghost refresh and wrap).
__attribute__((noinline)) void rotate_all(std::vector<Vec3>& v, double c, double s) {
  for (Vec3& x : v) x = rotate_z(x, c, s);
}
__attribute__((noinline)) void transform_all(std::vector<Vec3>& v, const ImageTransform& t) {
  for (Vec3& x : v) x = t.point(x);
}

TEST(Rotation, VectorisedLoopRoundsEachProduct) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (const double angle : {0.1, -0.1, 0.7853981633974483, 2.0}) {
    const double c = std::cos(angle), s = std::sin(angle);
    std::vector<Vec3> v(4096);
    for (Vec3& x : v) x = {u(g), u(g), u(g)};
    std::vector<Vec3> rotated = v, moved = v;
    rotate_all(rotated, c, s);
    transform_all(moved, ImageTransform{c, s, {}});
    int differ = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const Vec3 want = rotate_reference(v[k], c, s);
      for (const Vec3* got : {&rotated[k], &moved[k]}) {
        differ += !same_bits(got->x, want.x) || !same_bits(got->y, want.y) || !same_bits(got->z, want.z);
      }
    }
    EXPECT_EQ(differ, 0) << "angle " << angle << ": rotations rounded differently from the formula";
  }
}

TEST(Rotation, ComposedTransformRoundsEachProduct) {
  // then(): the rotation of a composition, cos and sin of the summed angle product by product.
  const ImageTransform a{std::cos(0.3), std::sin(0.3), {}}, b{std::cos(-0.1), std::sin(-0.1), {1e-3, 0, 0}};
  const ImageTransform ab = a.then(b);
  volatile double p = b.c * a.c, q = b.s * a.s, r = b.s * a.c, w = b.c * a.s;
  volatile double c = p - q, s = r + w;
  EXPECT_TRUE(same_bits(ab.c, c));
  EXPECT_TRUE(same_bits(ab.s, s));
  EXPECT_NEAR(std::atan2(ab.s, ab.c), 0.2, 1e-15);
}

}  // namespace
}  // namespace demix
