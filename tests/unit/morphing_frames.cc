// Discrete rotation-minimising frames (E6, E7): orthonormality, robustness
// of the first frame, straight curves, and convergence on a helix against
// the exact rotation-minimising angle -int tau ds.
#include <gtest/gtest.h>
#include <morphing/curve_frames.h>

#include <cmath>
#include <iostream>

using namespace dealii;
using namespace evar;

TEST(CurveFramesTest, FirstFrameIsRobustWhenTheHintIsParallelToTheTangent)
{
  Tensor<1, 3> t;
  t[2] = 1.;
  for (const double scale : {1., -3., 0.})
    {
      const CurveFrame f = initial_frame(t, scale * t);
      // Orthonormal, right-handed to rounding (1e-15: a few ulps of 1).
      EXPECT_NEAR(f.normal.norm(), 1., 1e-15);
      EXPECT_NEAR(f.binormal.norm(), 1., 1e-15);
      EXPECT_NEAR(f.normal * f.tangent, 0., 1e-15);
      EXPECT_NEAR((cross_product_3d(f.tangent, f.normal) - f.binormal).norm(),
                  0.,
                  1e-15);
    }
}

TEST(CurveFramesTest, TransportIsDefinedWhenTheTangentTurnsOntoTheBinormal)
{
  // b_prev parallel to the new tangent: the projection (E7) is undefined,
  // the minimal rotation z -> y about -x keeps n = x and gives b = -z.
  CurveFrame f;
  f.tangent[2]  = 1.;
  f.normal[0]   = 1.;
  f.binormal[1] = 1.;
  Tensor<1, 3> t;
  t[1]               = 1.;
  const CurveFrame g = transport_frame(f, t);
  Tensor<1, 3>     mz;
  mz[2] = -1.;
  // Exact up to rounding of cos(90 degrees) ~ 1e-16.
  EXPECT_NEAR((g.normal - f.normal).norm(), 0., 1e-15);
  EXPECT_NEAR((g.binormal - mz).norm(), 0., 1e-15);
}

TEST(CurveFramesTest, StraightCurveKeepsTheFrame)
{
  std::vector<Point<3>> x;
  for (unsigned int j = 0; j < 50; ++j)
    x.emplace_back(0.3 * j, -0.2 * j, 0.1 * j);
  const ControlCurve curve(x);
  Tensor<1, 3>       hint;
  hint[0]      = 1.;
  const auto t = curve_tangents(x);
  const auto frames =
    rotation_minimising_frames(curve, initial_frame(t[0], hint));
  for (const auto &f : frames)
    // Copying a frame along a constant tangent: rounding only (1e-14).
    EXPECT_NEAR((f.normal - frames[0].normal).norm(), 0., 1e-14);
  // Discrete torsion (E14) vanishes to rounding on a straight curve: tau is
  // n.(db)/|c'|, |c'| ~ 0.37, rounding of b ~ 1e-16, so 1e-14 is generous.
  const auto tau = discrete_torsion(curve, frames);
  for (const double v : tau.tau)
    EXPECT_LE(std::abs(v), 1e-14);
  EXPECT_LE(tau.accumulated, 1e-13);
}

TEST(CurveFramesTest, HelixRotationConvergesToTheExactRotationMinimisingAngle)
{
  // Helix x = (a cos phi, a sin phi, c phi), two turns; torsion
  // tau = c/(a^2 + c^2). The exact rotation-minimising normal makes the angle
  // theta(s) = theta(0) - tau s with the Frenet normal N = -(cos, sin, 0).
  const double              a = 0.1, c = 0.05, w = std::sqrt(a * a + c * c);
  const double              tau = c / (w * w), phi_end = 4. * numbers::PI;
  std::vector<double>       errors;
  std::vector<unsigned int> ns = {40, 80, 160, 320, 640, 1280};
  for (const unsigned int n : ns)
    {
      std::vector<Point<3>> x(n);
      for (unsigned int j = 0; j < n; ++j)
        {
          const double phi = phi_end * j / (n - 1.);
          x[j] = Point<3>(a * std::cos(phi), a * std::sin(phi), c * phi);
        }
      const ControlCurve curve(x);
      Tensor<1, 3>       hint;
      hint[0]      = -1.; // the Frenet normal at phi = 0
      const auto t = curve_tangents(x);
      const auto frames =
        rotation_minimising_frames(curve, initial_frame(t[0], hint));
      double max_error = 0., previous = 0., unwrapped = 0.;
      for (unsigned int j = 0; j < n; ++j)
        {
          const double       phi = phi_end * j / (n - 1.);
          const double       s   = w * phi;
          const Tensor<1, 3> N({-std::cos(phi), -std::sin(phi), 0.});
          const Tensor<1, 3> B(
            {c * std::sin(phi) / w, -c * std::cos(phi) / w, a / w});
          const double theta =
            std::atan2(frames[j].normal * B, frames[j].normal * N);
          double d = theta - previous;
          d -= 2. * numbers::PI * std::round(d / (2. * numbers::PI));
          unwrapped += (j == 0 ? theta : d);
          previous = theta;
          if (j == 0)
            continue;
          max_error = std::max(max_error, std::abs(unwrapped - (-tau * s)));
        }
      // The starting angle: the hint is the Frenet normal projected on the
      // discrete tangent, theta(0) = 0 up to O(h^2); it enters the error.
      errors.push_back(max_error);
    }
  std::cout << "Helix: max |theta_j - (-tau s_j)| over n_C:";
  for (unsigned int k = 0; k < ns.size(); ++k)
    std::cout << ' ' << ns[k] << ": " << errors[k];
  std::cout << '\n';
  std::vector<double> orders;
  for (unsigned int k = 1; k < ns.size(); ++k)
    {
      orders.push_back(std::log(errors[k - 1] / errors[k]) /
                       std::log((ns[k] - 1.) / (ns[k - 1] - 1.)));
      std::cout << "  measured order " << ns[k - 1] << " -> " << ns[k] << ": "
                << orders.back() << '\n';
    }
  // The projection scheme (E7) is exactly first order: per step it twists
  // the frame by about (kappa h)^2/4 sin(2 psi) (psi: angle of b to the
  // bending axis), which sums to C h. Its second-order term has the opposite
  // sign here, so the measured order approaches 1 from below
  // (1 - order halves per refinement). Asserted: order >= 1 up to that
  // pre-asymptotic defect, 0.05 from n_C = 160 on, and within 0.01 of 1 at
  // the finest pair; and 1 - order shrinks with refinement (the rate tends
  // to exactly 1, not to something below).
  for (unsigned int k = 1; k < orders.size(); ++k)
    EXPECT_GE(orders[k], 1. - 0.05) << "refinement " << k;
  EXPECT_NEAR(orders.back(), 1., 0.01);
  for (unsigned int k = 2; k < orders.size(); ++k)
    EXPECT_LT(std::abs(1. - orders[k]), std::abs(1. - orders[k - 1]));
  // Absolute size: bounded by the accumulated per-step twist estimate
  // n (kappa h)^2/4 = kappa^2 h L/4, kappa = a/w^2 (the bound is attained
  // only if sin(2 psi) = 1 everywhere, so it is not tight).
  const double kappa = a / (w * w), L = w * phi_end;
  const double h = L / (ns.back() - 1.);
  EXPECT_LE(errors.back(), kappa * kappa * h * L / 4.);
}
