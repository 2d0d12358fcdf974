// The tube demonstrator's verification properties (METHOD section 2) on
// the shipped prm/tube_demonstrator.prm: exact zero torsion on straight
// segments, first-order convergence of the accumulated torsion T (E14), no
// twist of the markers in pseudo-time thanks to the first-frame transport
// (E8), and a valid morphed mesh.
#include <gtest/gtest.h>
#include <morphing/tube_demonstrator.h>
#include <morphing/tube_mesh.h>

#include <cmath>
#include <iostream>
#include <map>

using namespace dealii;
using namespace evar;

namespace
{
  TubeDemonstratorParameters
  shipped_parameters()
  {
    TubeDemonstratorParameters p;
    p.read(std::string(EVAR_SOURCE_DIR) + "/prm/tube_demonstrator.prm");
    return p;
  }

  // Angle of the normal n about the tangent t, measured from the fixed unit
  // vector g (g normal to t).
  double
  angle_about(const CurveFrame &f, const Tensor<1, 3> &g)
  {
    return std::atan2(f.normal * cross_product_3d(f.tangent, g), f.normal * g);
  }

  // Steps of an angle history (unwrapped): the largest step, the mean
  // step, and the largest jump, i.e. change of the step from one pseudo-time
  // step to the next |d_k - d_{k-1}|.
  struct StepStatistics
  {
    double max_step  = 0.;
    double mean_step = 0.;
    double max_jump  = 0.;
  };

  StepStatistics
  step_statistics(const std::vector<double> &angles)
  {
    StepStatistics      s;
    std::vector<double> d;
    for (unsigned int k = 1; k < angles.size(); ++k)
      {
        double dk = angles[k] - angles[k - 1];
        dk -= 2. * numbers::PI * std::round(dk / (2. * numbers::PI));
        d.push_back(dk);
        s.max_step = std::max(s.max_step, std::abs(dk));
        s.mean_step += std::abs(dk) / (angles.size() - 1);
      }
    for (unsigned int k = 1; k < d.size(); ++k)
      s.max_jump = std::max(s.max_jump, std::abs(d[k] - d[k - 1]));
    return s;
  }
} // namespace

TEST(TubeDemonstratorTest, ParameterFileParses)
{
  const auto p = shipped_parameters();
  EXPECT_EQ(p.torsion_n_curve_points.size(), 6u);
  // The target curve has the tube's length (checked at parse time to 1e-9).
  EXPECT_NEAR(p.target->length(), p.length, 1e-9 * p.length);
}

TEST(TubeDemonstratorTest,
     TorsionVanishesOnStraightSegmentsAndConvergesAtFirstOrder)
{
  const auto       p = shipped_parameters();
  TubeDemonstrator demo(p);

  // (1) Straight segments: every pseudo-time, every n_C but the coarsest.
  const auto straight = p.target->straight_intervals();
  ASSERT_EQ(straight.size(), 5u);
  const double L                = p.length;
  double       max_straight_tau = 0.;
  for (unsigned int k = 1; k < p.torsion_n_curve_points.size(); ++k)
    {
      const unsigned int n       = p.torsion_n_curve_points[k];
      Morpher            morpher = demo.make_morpher(n);
      for (unsigned int step = 0; step <= p.torsion_steps; ++step)
        {
          const double xi = static_cast<double>(step) / p.torsion_steps;
          morpher.advance_to(xi);
          ASSERT_EQ(morpher.guard_result().n_sweeps, 0u)
            << "the demonstrator curve is designed to leave the guard idle";
          if (step % (p.torsion_steps / 4) != 0)
            continue;
          const auto tau = discrete_torsion(morpher.curve(), morpher.frames());
          for (const auto &[a, b] : straight)
            {
              // Points whose stencil (tangents at j-1..j+1, binormals at
              // j-1, j+1, hence points j-2..j+2 and, for b^{j+1}, the
              // tangent at j+1) lies on the segment: x^{j-1}..x^{j+2}.
              // Index correspondence (E10) keeps the sampling s_j = L j/(n-1)
              // of C_T for every interpolated curve.
              unsigned int resolved = 0;
              double       max_tau  = 0.;
              for (unsigned int j = 1; j + 2 < n; ++j)
                {
                  const double s_lo = L * (j - 1.) / (n - 1.);
                  const double s_hi = L * (j + 2.) / (n - 1.);
                  if (s_lo >= a - 1e-12 && s_hi <= b + 1e-12)
                    {
                      ++resolved;
                      max_tau = std::max(max_tau, std::abs(tau.tau[j]));
                      max_straight_tau = std::max(max_straight_tau, max_tau);
                    }
                }
              EXPECT_GE(resolved, 1u) << "segment [" << a << ", " << b
                                      << "] not resolved at n_C = " << n;
              // Exactly zero up to rounding: points on a line are collinear
              // to ~1e-16 mm, the frame is copied, and n.(b^{j+1} - b^{j-1})
              // ~ 1e-16 is divided by |c'| >= 3e-4 mm (n_C = 1280 at
              // t = 0.5): ~3e-13 1/mm; 1e-12 as required by the brief.
              EXPECT_LE(max_tau, 1e-12)
                << "n_C = " << n << ", xi = " << xi << ", segment [" << a
                << ", " << b << "]";
            }
        }
    }

  std::cout << "Largest |tau| on resolved straight segments: "
            << max_straight_tau << " 1/mm" << std::endl;

  // (2) T = 0 at t = 0, first-order decay at t > 0 (the study of the app).
  std::map<std::pair<unsigned int, double>, double> T;
  for (const auto &row : demo.torsion_study())
    T[{row.n_points, row.t}] = row.accumulated_torsion;
  for (const unsigned int n : p.torsion_n_curve_points)
    // Straight C_I: only rounding of the copied frames, ~1e-16 per point.
    EXPECT_LE(T.at({n, 0.}), 1e-12) << n;
  for (const double t : {0.25, 0.5, 0.75, 1.})
    {
      const double slope = std::log(T.at({160, t}) / T.at({1280, t})) /
                           std::log((1280. - 1.) / (160. - 1.));
      std::cout << "t = " << t << ": T(160) = " << T.at({160, t})
                << ", T(1280) = " << T.at({1280, t})
                << ", log-log slope = " << slope << std::endl;
      // First order (E14, METHOD): the brief's window [0.8, 1.3].
      EXPECT_GE(slope, 0.8) << t;
      EXPECT_LE(slope, 1.3) << t;
    }
}

TEST(TubeDemonstratorTest, MarkersDoNotTwistInPseudoTime)
{
  const auto         p = shipped_parameters();
  TubeDemonstrator   demo(p);
  const unsigned int n       = 160;
  Morpher            morpher = demo.make_morpher(n);

  // The distal end segment of C(t) is straight with direction in
  // span(e_z, t_T,end) (E10 of two straight segments), so g normal to both
  // is normal to it at every t: a fixed, smooth reference for the angle.
  Tensor<1, 3> e_z;
  e_z[2]                   = 1.;
  const Tensor<1, 3> t_end = p.target->tangent(p.length);
  Tensor<1, 3>       g     = cross_product_3d(e_z, t_end);
  g /= g.norm();

  std::vector<double> with_transport, fresh;
  for (unsigned int step = 0; step <= 100; ++step)
    {
      const double xi = step / 100.;
      morpher.advance_to(xi);
      with_transport.push_back(angle_about(morpher.frames().back(), g));
      // Without (E8): the first frame chosen afresh at every step by the
      // same rule as at set-up without a user hint.
      const auto &curve = morpher.curve();
      const auto  t0    = curve_tangents(curve.points())[0];
      const auto  frames =
        rotation_minimising_frames(curve, initial_frame(t0, Tensor<1, 3>()));
      fresh.push_back(angle_about(frames.back(), g));
    }
  const auto s = step_statistics(with_transport);
  const auto f = step_statistics(fresh);
  std::cout << "End marker angle per pseudo-time step: with (E8) max step "
            << s.max_step << " rad, mean " << s.mean_step << ", max jump "
            << s.max_jump << "; fresh first frame: max step " << f.max_step
            << " rad, mean " << f.mean_step << ", max jump " << f.max_jump
            << std::endl;
  // Smooth in pseudo-time: no jump (change of the step between consecutive
  // steps) larger than twice the mean step. (The step itself is not
  // compared with the mean: the marker's natural rotation rate grows
  // smoothly from ~0 at xi = 0 to its largest value at xi = 1, so the
  // largest step is about 2.3 times the mean step without any jump. For a
  // smooth angle the jump is O(dxi^2), here ~5 % of the mean step.)
  EXPECT_LE(s.max_jump, 2. * s.mean_step);
  // The marker rotates at all (the test is not vacuous): the end segment
  // turns by 53 degrees, its rotation-minimising frame by a few degrees.
  EXPECT_GT(s.mean_step * 100., 1e-2);
  // The criterion detects the twist that (E8) prevents: with a freshly
  // chosen first frame the marker jumps by 90 degrees (the least-aligned
  // axis switches at the first step).
  EXPECT_GT(f.max_jump, 2. * f.mean_step);
}

TEST(TubeDemonstratorTest, MorphReproducesTheTubeAtStartAndKeepsElementsValid)
{
  const auto       p = shipped_parameters();
  TubeDemonstrator demo(p);
  Morpher          morpher = demo.make_morpher(p.n_curve_points);
  const auto      &X       = demo.tube().get_vertices();
  // xi = 0: the local coordinates (E9) rebuild every node (rounding of a
  // frame rotation of coordinates of size <= 1 mm: 1e-14).
  for (const auto &[id, x] : morpher.target_positions())
    EXPECT_NEAR(x.distance(X[id]), 0., 1e-14);
  for (unsigned int step = 1; step <= 10; ++step)
    {
      morpher.advance_to(step / 10.);
      std::vector<Point<3>> x(X.size());
      for (const auto &[id, target] : morpher.target_positions())
        x[id] = target;
      // No inverted element: the curvature radius stays above eps_r = 1.5
      // times the tube radius, so every corner Jacobian stays positive.
      EXPECT_GT(min_corner_jacobian(demo.tube(), x), 0.) << step;
    }
}
