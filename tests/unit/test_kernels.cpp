// Kernel property tests, run over every kernel (docs/theory.md §2).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pierflow/sph/kernels.hpp"

using namespace pierflow::sph;

template <class Shape>
class KernelTest : public ::testing::Test {};
using Shapes = ::testing::Types<CubicSpline, WendlandC2>;
TYPED_TEST_SUITE(KernelTest, Shapes);

namespace {
// Sum of V_j W and V_j grad W over a cubic lattice of spacing dx around the point p.
template <class Shape>
struct LatticeSums {
  double w = 0, gx = 0, gy = 0, gz = 0;
  double m[3][3] = {};  // sum V_j (x_j - p)_a (grad_p W)_b : delta_ab for a consistent kernel
};
template <class Shape>
LatticeSums<Shape> lattice_sums(const Kernel<Shape>& k, double dx, const double p[3]) {
  LatticeSums<Shape> s;
  const int n = static_cast<int>(std::ceil(k.support / dx)) + 2;
  const double vol = dx * dx * dx;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l) {
        const double q[3] = {i * dx, j * dx, l * dx};
        const double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
        const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (r >= k.support) continue;
        s.w += vol * k.w(r);
        const double f = k.grad_factor(r);
        s.gx += vol * f * d[0], s.gy += vol * f * d[1], s.gz += vol * f * d[2];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) s.m[a][b] += vol * (q[a] - p[a]) * f * d[b];
      }
  return s;
}
}  // namespace

TYPED_TEST(KernelTest, NormalisedToOne) {
  // 4 pi int_0^2h r^2 W(r) dr = 1, by Simpson's rule on 20000 intervals.
  const Kernel<TypeParam> k(0.37);
  const int n = 20000;
  const double dr = k.support / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * dr;
    const double c = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += c * r * r * k.w(r);
  }
  EXPECT_NEAR(4.0 * std::numbers::pi * sum * dr / 3.0, 1.0, 1e-9);
}

TYPED_TEST(KernelTest, CompactSupportAndSmoothEdge) {
  const Kernel<TypeParam> k(0.1);
  EXPECT_DOUBLE_EQ(k.support, 0.2);
  for (double r : {0.2, 0.2000001, 0.25, 1.0}) {
    EXPECT_EQ(k.w(r), 0.0) << r;
    EXPECT_EQ(k.grad_factor(r), 0.0) << r;
  }
  EXPECT_GT(k.w(0.1999), 0.0);
  EXPECT_LT(k.w(0.1999), 1e-6 * k.w(0.0));  // W vanishes continuously at the edge
}

TYPED_TEST(KernelTest, GradientMatchesFiniteDifference) {
  const Kernel<TypeParam> k(0.05);
  for (double q : {0.1, 0.5, 0.9, 1.0, 1.3, 1.7, 1.95}) {
    const double r = q * k.h, e = 1e-7 * k.h;
    const double fd = (k.w(r + e) - k.w(r - e)) / (2 * e);
    EXPECT_NEAR(k.grad_factor(r) * r, fd, 1e-6 * std::abs(fd) + 1e-9 * k.w_scale / k.h) << q;
  }
}

TYPED_TEST(KernelTest, PartitionOfUnityOnLattice) {
  // On a lattice the discrete sum of V W is 1 to within 2 % for h/dx in [1.2, 1.45) (Wendland C2
  // is the worse of the two there: 1.7 % at 1.2, 0.95 % at 1.3) and within 0.5 % from h/dx = 1.5,
  // on and off lattice points.
  for (double h_over_dx : {1.2, 1.3, 1.5, 2.0}) {
    const double dx = 0.01;
    const Kernel<TypeParam> k(h_over_dx * dx);
    const double points[2][3] = {{0, 0, 0}, {0.3 * dx, 0.1 * dx, 0.45 * dx}};
    for (const auto& p : points) {
      const auto s = lattice_sums(k, dx, p);
      EXPECT_NEAR(s.w, 1.0, h_over_dx < 1.45 ? 0.02 : 0.005) << "h/dx=" << h_over_dx;
    }
  }
}

TYPED_TEST(KernelTest, GradientSumVanishesAndFirstMomentIsIdentity) {
  const double dx = 0.02;
  const Kernel<TypeParam> k(1.3 * dx);
  const double on_lattice[3] = {0, 0, 0};
  const auto s = lattice_sums(k, dx, on_lattice);
  // Exactly zero by symmetry on a lattice point (up to round-off).
  EXPECT_NEAR(s.gx, 0.0, 1e-9 / dx);
  EXPECT_NEAR(s.gy, 0.0, 1e-9 / dx);
  EXPECT_NEAR(s.gz, 0.0, 1e-9 / dx);
  // sum V_j (x_j - x_i) (x) grad_i W_ij = I to within 2.5 % (measured at h/dx = 1.3: cubic 0.7 %,
  // Wendland 2.1 %): the SPH gradient of a linear field, which the strain-rate pass relies on.
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(s.m[a][b], a == b ? 1.0 : 0.0, 0.025) << a << b;
  // Off the lattice the gradient sum is small against 1/h.
  const double off[3] = {0.3 * dx, 0.1 * dx, 0.45 * dx};
  const auto o = lattice_sums(k, dx, off);
  EXPECT_LT(std::hypot(o.gx, o.gy, o.gz) * k.h, 0.02);
}

TEST(KernelValues, ExactPoints) {
  const double h = 0.2;
  const Kernel<CubicSpline> c(h);
  EXPECT_DOUBLE_EQ(c.w(0.0), 1.0 / (std::numbers::pi * h * h * h));
  EXPECT_DOUBLE_EQ(c.w(h), 0.25 / (std::numbers::pi * h * h * h));
  EXPECT_DOUBLE_EQ(c.grad_factor(h) * h, -0.75 / (std::numbers::pi * h * h * h * h));
  const Kernel<WendlandC2> w(h);
  EXPECT_DOUBLE_EQ(w.w(0.0), 21.0 / (16.0 * std::numbers::pi * h * h * h));
  EXPECT_DOUBLE_EQ(w.w(h), 21.0 / (16.0 * std::numbers::pi * h * h * h) * 0.0625 * 3.0);
  EXPECT_EQ(to_string(KernelKind::wendland_c2), "wendland-c2");
}
