// Self-intersection guard (E11, E12): a control curve bent tighter than
// eps_r times the body radius is smoothed until (E11) holds, its length is
// kept, and the morphed tube has no inverted element (while the unguarded
// morph does).
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <gtest/gtest.h>
#include <morphing/arc_line_curve.h>
#include <morphing/morpher.h>
#include <morphing/self_intersection_guard.h>
#include <morphing/tube_mesh.h>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double r_in = 0.045, r_out = 0.05, eps_r = 1.5;

  // Line 0.3 - quarter circle of radius 0.04 (< r_out < eps_r r_out) - line
  // 0.3, in an oblique plane.
  ArcLineCurve
  tight_curve()
  {
    Tensor<1, 3> d, nh;
    d[0] = 1., d[1] = 0.5, d[2] = 0.8;
    nh[2] = 1.;
    ArcLineCurve c(Point<3>(0.1, -0.2, 0.3), d, nh);
    c.add_line(0.3);
    c.add_arc(0.04 * numbers::PI / 2., numbers::PI / 2., 0.7);
    c.add_line(0.3);
    return c;
  }

  ControlCurve
  straight(const double length, const unsigned int n)
  {
    std::vector<Point<3>> x(n);
    for (unsigned int j = 0; j < n; ++j)
      x[j] = Point<3>(0., 0., length * j / (n - 1.));
    return ControlCurve(x);
  }
} // namespace

TEST(SelfIntersectionGuardTest, SmoothsUntilTheCurvatureRadiusIsLargeEnough)
{
  const unsigned int    n  = 160;
  const ArcLineCurve    c  = tight_curve();
  const ControlCurve    CT = c.sample(n);
  std::vector<Point<3>> x  = CT.points();
  // Every point carries nodes out to the tube's outer radius.
  const std::vector<double> r_max(n, r_out);
  const auto                before = self_intersection_ratios(x, r_max);
  ASSERT_LT(*std::min_element(before.begin(), before.end()), 1.)
    << "the test curve must violate (E11) (even fold the tube)";

  const auto result = apply_self_intersection_guard(x, r_max, eps_r, 100000);
  const auto after  = self_intersection_ratios(x, r_max);
  std::cout << "Guard: " << result.n_sweeps << " sweeps, "
            << result.n_smoothed_points << " points smoothed, smallest ratio "
            << *std::min_element(before.begin(), before.end()) << " -> "
            << result.min_ratio << std::endl;
  // (E11) holds everywhere afterwards (strict inequality, no tolerance: the
  // loop stops only then).
  EXPECT_GT(*std::min_element(after.begin(), after.end()), eps_r);
  // Length preserved (E12 restores every edge length): 1e-10 relative as
  // required; the restoration is exact up to rounding (~1e-15).
  const ControlCurve guarded(x);
  EXPECT_NEAR(guarded.length(), CT.length(), 1e-10 * CT.length());
  for (unsigned int k = 1; k < n; ++k)
    EXPECT_NEAR(x[k].distance(x[k - 1]),
                CT.point(k).distance(CT.point(k - 1)),
                1e-14);
  // The first point stays, the smoothing is local: the first straight
  // segment (0.3 of 0.36 mm before the arc) is partly untouched.
  EXPECT_EQ(x[0].distance(CT.point(0)), 0.);
  EXPECT_EQ(x[10].distance(CT.point(10)), 0.);
}

TEST(SelfIntersectionGuardTest, GuardedMorphHasNoInvertedElement)
{
  // The slab map (E9) is rigid per slab: a node z off its point is placed
  // along the point's tangent, which on the inner side of a bend of
  // curvature radius r_kappa misplaces it axially by up to (ds/2) r/r_kappa
  // relative to the continuous bend. An element of axial size l stays valid
  // when l (1 - r/r_kappa) > ds r/r_kappa, i.e. l/ds > 1/(eps_r - 1) = 2 for
  // eps_r = 1.5. Here l = L/120 and ds = L/479: l/ds = 4. n_C four times
  // the node layers also checks that points with empty sets between the
  // layers are guarded (guard_radius()).
  const unsigned int n = 480;
  const ArcLineCurve c = tight_curve();
  Triangulation<3>   tube;
  make_tube_mesh(tube, c.length(), r_in, r_out, 24, 1, 120);
  const auto                  &X = tube.get_vertices();
  std::vector<Morpher::NodeId> ids(X.size());
  for (unsigned int i = 0; i < ids.size(); ++i)
    ids[i] = i;
  MorpherParameters prm;
  prm.self_intersection_tolerance = eps_r;
  prm.max_smoothing_sweeps        = 100000;
  Morpher morpher(prm,
                  straight(c.length(), n),
                  c.sample(n),
                  MorphingSchedule("xi", "0", "0"),
                  ids,
                  X);
  // Before morphing the mesh is valid (positive orientation).
  ASSERT_GT(min_corner_jacobian(tube, X), 0.);
  for (unsigned int step = 1; step <= 10; ++step)
    {
      morpher.advance_to(step / 10.);
      const auto f = self_intersection_ratios(morpher.curve().points(),
                                              morpher.guard_radius());
      EXPECT_GT(*std::min_element(f.begin(), f.end()), eps_r) << step;
      std::vector<Point<3>> x(X.size());
      for (const auto &[id, target] : morpher.target_positions())
        x[id] = target;
      // No inverted element at any pseudo-time: corner Jacobians > 0.
      EXPECT_GT(min_corner_jacobian(tube, x), 0.) << step;
    }
  // The guard acted on C_T at set-up (the default), the path then needs none.
  EXPECT_GT(morpher.target_guard_result().n_sweeps, 0u);
  EXPECT_EQ(morpher.guard_result().n_sweeps, 0u);
  {
    // deal.II's own (signed) cell measure of the final morphed mesh agrees:
    // every cell has positive volume (weaker than the corner Jacobians; it is
    // negative for the unguarded morph below, -6e-8 mm^3).
    Triangulation<3> morphed;
    morphed.copy_triangulation(tube);
    std::vector<bool> moved(X.size(), false);
    for (const auto &cell : morphed.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        if (!moved[cell->vertex_index(v)])
          {
            cell->vertex(v) = morpher.target_position(cell->vertex_index(v));
            moved[cell->vertex_index(v)] = true;
          }
    for (const auto &cell : morphed.active_cell_iterators())
      EXPECT_GT(cell->measure(), 0.) << cell->index();
  }
  EXPECT_NEAR(morpher.curve().length(),
              c.sample(n).length(),
              1e-10 * c.length());

  // Without the guard the same morph folds the inner side of the bend
  // (radius 0.04 < 0.045): the test would notice a missing guard.
  const ControlCurve CT     = c.sample(n);
  const auto         frames = rotation_minimising_frames(
    CT, transport_frame(morpher.frames()[0], curve_tangents(CT.points())[0]));
  std::vector<Point<3>> x(X.size());
  for (unsigned int i = 0; i < X.size(); ++i)
    {
      const auto &lc = morpher.local_coordinates(i);
      const auto &fr = frames[lc.curve_point];
      x[i]           = CT.point(lc.curve_point) +
             lc.r * (std::cos(lc.theta) * fr.normal +
                     std::sin(lc.theta) * fr.binormal) +
             lc.z * fr.tangent;
    }
  EXPECT_LT(min_corner_jacobian(tube, x), 0.);
}

TEST(SelfIntersectionGuardTest, GuardedMorphIsSmoothInPseudoTime)
{
  // Largest change of a node's per-step displacement between consecutive
  // pseudo-time steps ("jump"), relative to the largest step, over 100
  // steps: O(dxi) for a smooth path.
  const ArcLineCurve c = tight_curve();
  Triangulation<3>   tube;
  make_tube_mesh(tube, c.length(), r_in, r_out, 24, 1, 120);
  const auto                  &X = tube.get_vertices();
  std::vector<Morpher::NodeId> ids(X.size());
  for (unsigned int i = 0; i < ids.size(); ++i)
    ids[i] = i;
  auto relative_jump = [&](const bool guard_target_curve) {
    MorpherParameters prm;
    prm.self_intersection_tolerance = eps_r;
    prm.max_smoothing_sweeps        = 100000;
    prm.guard_target_curve          = guard_target_curve;
    const unsigned int        n     = 480;
    Morpher                   m(prm,
              straight(c.length(), n),
              c.sample(n),
              MorphingSchedule("xi", "0", "0"),
              ids,
              X);
    std::vector<Point<3>>     previous(X);
    std::vector<Tensor<1, 3>> previous_step(X.size());
    double                    max_step = 0., max_jump = 0.;
    for (unsigned int k = 1; k <= 100; ++k)
      {
        m.advance_to(k / 100.);
        for (const auto &[id, x] : m.target_positions())
          {
            const Tensor<1, 3> step = x - previous[id];
            max_step                = std::max(max_step, step.norm());
            if (k > 1)
              max_jump = std::max(max_jump, (step - previous_step[id]).norm());
            previous_step[id] = step;
            previous[id]      = x;
          }
      }
    return max_jump / max_step;
  };
  const double smooth = relative_jump(true), jumpy = relative_jump(false);
  std::cout << "Largest jump / largest step: C_T guarded at set-up " << smooth
            << ", guard at every pseudo-time only " << jumpy << std::endl;
  // Smooth: the second difference of a smooth path is O(dxi) of the step
  // (measured ~2e-3); 0.02 leaves room and still excludes any jump.
  EXPECT_LE(smooth, 0.02);
  // Why C_T is guarded at set-up: guarding each interpolated curve instead
  // moves nodes in jumps of a sizeable part of a step (measured 0.3 here,
  // ~1 with 400 steps: the jumps do not shrink with the step).
  EXPECT_GT(jumpy, 0.1);
}
