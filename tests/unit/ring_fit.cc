// Issue 13, acceptance 1 (buckling measure, diameter, ovality): the ring fit
// of modules/core/ring_fit.h against closed forms on one rank: a circle in
// any plane gives its radius and no deviation; an ellipse of semi-axes a > b
// sampled evenly in its parameter gives the geometric least-squares radius
// R = mean r = (2/pi) a E(k), k^2 = 1 - b^2/a^2 (the mean of
// r(t) = sqrt(a^2 cos^2 t + b^2 sin^2 t) over a period; the trapezoidal rule
// of this periodic analytic function is exact to round-off for the N used),
// the buckling measure max(a - R, R - b) and the ovality (2a - 2b) / (2R).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/core/ring_fit.h>

#include <cmath>

using namespace dealii;
using namespace evar;

namespace
{
  // An orthonormal frame (e1, e2, n) of a tilted plane.
  struct Frame
  {
    Tensor<1, 3> e1, e2, n;
  };

  Frame
  tilted_frame()
  {
    Tensor<1, 3> n({0.3, -0.5, 0.8});
    n /= n.norm();
    Tensor<1, 3> e1({1., 0., 0.});
    e1 -= (e1 * n) * n;
    e1 /= e1.norm();
    return {e1, cross_product_3d(n, e1), n};
  }

  std::vector<Point<3>>
  ellipse(const Point<3>    &c,
          const Frame       &f,
          const double       a,
          const double       b,
          const unsigned int N,
          const double       phase = 0.)
  {
    std::vector<Point<3>> p;
    for (unsigned int i = 0; i < N; ++i)
      {
        const double t = phase + 2. * M_PI * i / N;
        p.push_back(c + a * std::cos(t) * f.e1 + b * std::sin(t) * f.e2);
      }
    return p;
  }
} // namespace

TEST(RingFit, CircleInATiltedPlaneHasNoDeviation)
{
  const Frame    f = tilted_frame();
  const Point<3> c(10., -20., 35.);
  const double   R = 12.5;
  const auto     fit =
    fit_rings({ellipse(c, f, R, R, 84, 0.1)}, {}, MPI_COMM_SELF)[0];
  std::cout << "circle: R = " << fit.radius << ", deviation "
            << fit.max_deviation << ", ovality " << fit.ovality()
            << ", |centre - c| = " << (fit.centre - c).norm()
            << ", |n x n_exact| = " << cross_product_3d(fit.normal, f.n).norm()
            << '\n';
  // Round-off of coordinates of size ~40 mm: 1e-12 mm is ~1e4 ulp.
  EXPECT_NEAR(fit.radius, R, 1e-12 * R);
  EXPECT_NEAR(fit.mean_diameter(), 2. * R, 1e-12 * R);
  EXPECT_LT(fit.max_deviation, 1e-12 * R);
  EXPECT_LT(fit.ovality(), 1e-12);
  EXPECT_LT((fit.centre - c).norm(), 1e-12 * R);
  EXPECT_LT(cross_product_3d(fit.normal, f.n).norm(), 1e-12);
  EXPECT_LT(fit.max_out_of_plane, 1e-12 * R);
  EXPECT_EQ(fit.n_points, 84u);
}

TEST(RingFit, EllipseGivesItsClosedForm)
{
  const Frame    f = tilted_frame();
  const Point<3> c(-3., 7., 1.);
  const double   a = 13., b = 10.;
  const double   k = std::sqrt(1. - b * b / (a * a));
  const double   R = 2. / M_PI * a * std::comp_ellint_2(k);
  const auto   fit = fit_rings({ellipse(c, f, a, b, 96)}, {}, MPI_COMM_SELF)[0];
  const double deviation = std::max(a - R, R - b);
  std::cout << "ellipse a = " << a << ", b = " << b << ": R = " << fit.radius
            << " (closed form " << R << "), deviation " << fit.max_deviation
            << " (closed form " << deviation << "), ovality " << fit.ovality()
            << " (closed form " << (a - b) / R << ")\n";
  // The discrete mean over 96 samples equals the integral to round-off
  // (Fourier coefficients of r(t) decay like ((a-b)/(a+b))^n, 0.13^48).
  EXPECT_NEAR(fit.radius, R, 1e-12 * a);
  EXPECT_NEAR(fit.mean_radius, R, 1e-12 * a);
  EXPECT_NEAR(fit.max_deviation, deviation, 1e-12 * a);
  EXPECT_NEAR(fit.ovality(), (a - b) / R, 1e-12);
  EXPECT_NEAR(2. * fit.max_radius, 2. * a, 1e-12 * a);
  EXPECT_NEAR(2. * fit.min_radius, 2. * b, 1e-12 * a);
  EXPECT_LT((fit.centre - c).norm(), 1e-12 * a);
  EXPECT_LT(cross_product_3d(fit.normal, f.n).norm(), 1e-12);
}

TEST(RingFit, GivenNormalProjectsAZigZagRing)
{
  // A zig-zag (stent-like) ring on a cylinder of radius R about the axis n:
  // projected along n it is a circle of radius R whatever its axial wave.
  const Frame           f = tilted_frame();
  const Point<3>        c(1., 2., 3.);
  const double          R = 12.5, A = 5.;
  std::vector<Point<3>> p;
  for (unsigned int i = 0; i < 160; ++i)
    {
      const double t = 2. * M_PI * i / 160; // 8 t hits the crests
      p.push_back(c + R * std::cos(t) * f.e1 + R * std::sin(t) * f.e2 +
                  A * std::sin(8 * t) * f.n);
    }
  const auto fit = fit_rings({p}, {f.n}, MPI_COMM_SELF)[0];
  EXPECT_NEAR(fit.radius, R, 1e-12 * R);
  EXPECT_LT(fit.max_deviation, 1e-12 * R);
  EXPECT_NEAR(fit.max_out_of_plane, A, 1e-12 * A);
  EXPECT_LT((fit.centre - c).norm(), 1e-12 * R);
}

TEST(RingFit, EmptyRingIsReportedEmpty)
{
  const auto fits =
    fit_rings({{}, ellipse(Point<3>(), tilted_frame(), 1., 1., 8)},
              {},
              MPI_COMM_SELF);
  EXPECT_EQ(fits[0].n_points, 0u);
  EXPECT_EQ(fits[0].mean_radius, 0.);
  EXPECT_NEAR(fits[1].radius, 1., 1e-13);
}
