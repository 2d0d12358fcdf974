// Morpher (E9, E10, E13, release of the sets): the body follows the curve,
// assignment is independent of the node subset, radius change, release from
// the proximal end, the EVAR stage schedules of METHOD section 4, stage
// continuation and step cutting.
#include <gtest/gtest.h>
#include <morphing/arc_line_curve.h>
#include <morphing/morpher.h>
#include <morphing/tube_mesh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace dealii;
using namespace evar;

namespace
{
  ControlCurve
  straight(const double length, const unsigned int n)
  {
    std::vector<Point<3>> x(n);
    for (unsigned int j = 0; j < n; ++j)
      x[j] = Point<3>(0., 0., length * j / (n - 1.));
    return ControlCurve(x);
  }

  struct Body
  {
    Triangulation<3>             tria;
    std::vector<Morpher::NodeId> ids;
    std::vector<Point<3>>        x;
  };

  void
  make_body(Body &b, const double length, const unsigned int n_axial)
  {
    make_tube_mesh(b.tria, length, 0.045, 0.05, 16, 1, n_axial);
    b.x = b.tria.get_vertices();
    b.ids.resize(b.x.size());
    for (unsigned int i = 0; i < b.x.size(); ++i)
      b.ids[i] = 1000 + 7 * i; // any unique ids, not 0..n-1
  }

  /** A quarter circle of radius @p radius from the origin, tangent z, bent
   * towards x. */
  ArcLineCurve
  quarter_circle(const double radius)
  {
    ArcLineCurve arc(Point<3>(),
                     Tensor<1, 3>({0., 0., 1.}),
                     Tensor<1, 3>({1., 0., 0.}));
    arc.add_arc(radius * numbers::PI / 2., numbers::PI / 2., 0.);
    return arc;
  }

  double
  node_radius(const Point<3> &p)
  {
    return std::hypot(p[0], p[1]);
  }
} // namespace

TEST(MorpherTest, TubeOnStraightCurveMorphedOntoAnArcKeepsItsRadius)
{
  // Arc of radius R = 0.3 mm, 120 degrees, in an oblique plane.
  const double R = 0.3, angle = 2. * numbers::PI / 3., L = R * angle;
  Tensor<1, 3> d, nh;
  d[0] = 0.3, d[1] = -1., d[2] = 0.5;
  nh[2] = 1.;
  ArcLineCurve arc(Point<3>(1., 2., 3.), d, nh);
  arc.add_arc(L, angle, 0.4);
  // Centre and plane normal of the arc from three of its points.
  const Point<3> p0 = arc.value(0.), p1 = arc.value(L / 2.), p2 = arc.value(L);
  Tensor<1, 3>   w = cross_product_3d(p1 - p0, p2 - p0);
  w /= w.norm();
  const Tensor<1, 3> bend   = cross_product_3d(w, arc.tangent(0.));
  const Point<3>     centre = p0 + R * bend;
  ASSERT_NEAR(centre.distance(p1), R, 1e-14);
  auto distance_to_arc = [&](const Point<3> &p) {
    const Tensor<1, 3> q   = p - centre;
    const double       h   = q * w;
    const double       rho = (q - h * w).norm();
    return std::hypot(rho - R, h);
  };

  const unsigned int n = 101;
  for (const unsigned int n_axial : {100u, 73u})
    {
      Body b;
      make_body(b, L, n_axial);
      Morpher morpher(MorpherParameters(),
                      straight(L, n),
                      arc.sample(n),
                      MorphingSchedule("xi", "0", "0"),
                      b.ids,
                      b.x);
      morpher.advance_to(1.);
      const double ds        = L / (n - 1.);
      double       max_error = 0., max_end_error = 0.;
      for (unsigned int i = 0; i < b.x.size(); ++i)
        {
          const double r = node_radius(b.x[i]);
          const double e =
            std::abs(distance_to_arc(morpher.target_position(b.ids[i])) - r);
          const unsigned int j =
            morpher.local_coordinates(b.ids[i]).curve_point;
          (j == 0 || j == n - 1 ? max_end_error : max_error) =
            std::max(j == 0 || j == n - 1 ? max_end_error : max_error, e);
        }
      if (n_axial == n - 1)
        {
          // Node layers on the curve points (z = 0): inside, the distance is
          // r exactly, up to rounding (coordinates ~3 mm: 1e-13).
          EXPECT_LE(max_error, 1e-13);
          // At the two end points the one-sided tangent (E6) is the chord,
          // off the arc's tangent by delta = ds/(2R), so the cross-section
          // is tilted by delta: its in-plane radius shrinks by
          // r (1 - cos delta) ~ r delta^2/2 (plus O(r^2 delta^2/R)); bound
          // r delta^2.
          const double delta = ds / (2. * R);
          EXPECT_LE(max_end_error, 0.05 * delta * delta);
        }
      else
        // Nodes up to |z| <= ds/2 off their point are placed along the point's
        // tangent: distance r + cos(alpha) z^2/(2(R + r cos alpha)) inside,
        // and the one-sided end tangents (off by ds/(2R)) add ds^2/(4R) at
        // the ends; ds^2/(R - r) bounds both.
        EXPECT_LE(std::max(max_error, max_end_error), ds * ds / (R - 0.05));
      EXPECT_GT(max_end_error, 0.) << "not vacuous";
    }
}

TEST(MorpherTest, NodesBeyondTheEndsGoToTheEndPoints)
{
  const double                 L   = 1.;
  std::vector<Morpher::NodeId> ids = {1, 2, 3};
  std::vector<Point<3>>        x   = {Point<3>(0.05, 0, -0.1),
                                      Point<3>(0, 0.05, 1.2),
                                      Point<3>(0, -0.05, 0.5)};
  Morpher                      m(MorpherParameters(),
            straight(L, 11),
            straight(L, 11),
            MorphingSchedule(),
            ids,
            x);
  EXPECT_EQ(m.local_coordinates(1).curve_point, 0u);
  EXPECT_EQ(m.local_coordinates(2).curve_point, 10u);
  EXPECT_EQ(m.local_coordinates(3).curve_point, 5u);
  // Exact up to rounding of coordinates of size 1.
  EXPECT_NEAR(m.local_coordinates(1).z, -0.1, 1e-15);
  EXPECT_NEAR(m.local_coordinates(2).z, 0.2, 1e-15);
  EXPECT_NEAR(m.local_coordinates(3).r, 0.05, 1e-15);
}

TEST(MorpherTest, ResultsDoNotDependOnWhichNodesARankHolds)
{
  Body b;
  make_body(b, 1., 60);
  ArcLineCurve target(Point<3>(),
                      Tensor<1, 3>({0.2, 0.3, 1.}),
                      Tensor<1, 3>({1., 0., 0.}));
  target.add_line(0.3);
  target.add_arc(0.4, 1.2, 0.5);
  target.add_line(0.3);
  const unsigned int n = 200;
  MorphingSchedule   schedule("min(2*xi, 1)",
                            "-0.01*xi",
                            "xi > 0.5 ? 2*xi - 1 : 0");
  Morpher            all(MorpherParameters(),
              straight(1., n),
              target.sample(n),
              schedule,
              b.ids,
              b.x);

  // A "rank" holding every third node, shuffled.
  std::vector<unsigned int> pick;
  for (unsigned int i = 0; i < b.x.size(); i += 3)
    pick.push_back(i);
  std::shuffle(pick.begin(), pick.end(), std::mt19937(7));
  std::vector<Morpher::NodeId> sub_ids;
  std::vector<Point<3>>        sub_x;
  for (const unsigned int i : pick)
    sub_ids.push_back(b.ids[i]), sub_x.push_back(b.x[i]);
  Morpher part(MorpherParameters(),
               straight(1., n),
               target.sample(n),
               schedule,
               sub_ids,
               sub_x);

  for (const double xi : {0., 0.2, 0.5, 0.7, 1.})
    {
      all.advance_to(xi);
      part.advance_to(xi);
      for (const auto id : sub_ids)
        {
          ASSERT_EQ(all.is_constrained(id), part.is_constrained(id));
          if (all.is_constrained(id))
            {
              // Bitwise identical: the same floating-point operations on the
              // same data (assignment and frames use only the curves and the
              // node's own position). Tolerance 0 on purpose.
              EXPECT_EQ(
                all.target_position(id).distance(part.target_position(id)), 0.);
            }
        }
    }
}

TEST(MorpherTest, RadiusChangeMovesEveryNodeRadially)
{
  Body b;
  make_body(b, 1., 20);
  Morpher m(MorpherParameters(),
            straight(1., 41),
            straight(1., 41),
            MorphingSchedule("0", "0.01*xi", "0"),
            b.ids,
            b.x);
  m.advance_to(1.);
  for (unsigned int i = 0; i < b.x.size(); ++i)
    {
      const Point<3> y = m.target_position(b.ids[i]);
      // (E13) r = r_I + dr on a straight curve: rounding only (1e-15 mm).
      EXPECT_NEAR(node_radius(y), node_radius(b.x[i]) + 0.01, 1e-15);
      EXPECT_NEAR(y[2], b.x[i][2], 1e-15);
    }
  // A radius change that turns a radius negative is an error.
  m = Morpher(MorpherParameters(),
              straight(1., 41),
              straight(1., 41),
              MorphingSchedule("0", "-0.1*xi", "0"),
              b.ids,
              b.x);
  m.advance_to(1.);
  EXPECT_ANY_THROW(m.target_positions());
}

TEST(MorpherTest, SetsAreReleasedFromTheProximalEnd)
{
  Body b;
  make_body(b, 1., 50);
  const unsigned int n = 51;
  Morpher            m(MorpherParameters(),
            straight(1., n),
            straight(1., n),
            MorphingSchedule("0", "0", "xi"),
            b.ids,
            b.x);
  for (unsigned int k = 0; k <= n; k += 5)
    {
      // At xi = k/n_C exactly the sets A^1..A^k (1-based) are empty.
      m.advance_to(std::min(1., k / double(n)));
      unsigned int expected = 0;
      for (const auto id : b.ids)
        {
          const bool free = m.local_coordinates(id).curve_point + 1 <= k;
          expected += free ? 0 : 1;
          EXPECT_EQ(m.is_constrained(id), !free);
        }
      EXPECT_EQ(m.target_positions().size(), expected);
    }
  m.advance_to(1.);
  EXPECT_TRUE(m.target_positions().empty());
  EXPECT_ANY_THROW(m.target_position(b.ids[0]));
}

TEST(MorpherTest, TheFourEvarStagesAreFourScheduleSubsections)
{
  // METHOD section 4 with the reference SG (D = 25, D_Pre = 28.75 mm), a
  // crimped diameter D0 = 20 mm and continuation to D_PC^S = 33.35 mm.
  ParameterHandler prm;
  for (const std::string s :
       {"Predeformation", "Placement", "Deployment", "Continuation"})
    {
      prm.enter_subsection(s);
      MorphingSchedule::declare_parameters(prm);
      prm.leave_subsection();
    }
  prm.parse_input_from_string(R"(
subsection Predeformation
  set Radius change = xi*(DPre - D)/2
  set Constants     = D=25, DPre=28.75
end
subsection Placement
  set Curve parameter = min(2*xi, 1)
  set Radius change   = xi < 0.5 ? -xi*(D - D0) : (xi - 1)*(D - D0)
  set Constants       = D=25, D0=20
end
subsection Deployment
  set Curve parameter   = 1
  set Released fraction = xi
end
subsection Continuation
  set Radius change = xi*(DPCS - DPre)/2
  set Constants     = DPre=28.75, DPCS=33.35
end
)");
  MorphingSchedule stage[4];
  const char      *names[4] = {"Predeformation",
                               "Placement",
                               "Deployment",
                               "Continuation"};
  for (unsigned int k = 0; k < 4; ++k)
    {
      prm.enter_subsection(names[k]);
      stage[k].parse_parameters(prm);
      prm.leave_subsection();
    }
  // Values of the expressions: exact decimal arithmetic up to rounding
  // (1e-12 mm on diameters of ~25 mm).
  EXPECT_NEAR(stage[0].radius_change(1.), 1.875, 1e-12);
  EXPECT_EQ(stage[0].curve_parameter(0.7), 0.);
  EXPECT_NEAR(stage[1].curve_parameter(0.25), 0.5, 1e-15);
  EXPECT_NEAR(stage[1].curve_parameter(0.75), 1., 1e-15);
  EXPECT_NEAR(stage[1].radius_change(0.5), -2.5, 1e-12);
  EXPECT_NEAR(stage[1].radius_change(0.75), -1.25, 1e-12);
  EXPECT_NEAR(stage[1].radius_change(1.), 0., 1e-12);
  EXPECT_TRUE(stage[2].is_released(4, 10, 0.5));  // A^5 at xi = 5/10
  EXPECT_FALSE(stage[2].is_released(5, 10, 0.5)); // A^6 not yet
  EXPECT_NEAR(stage[3].radius_change(1.), 2.3, 1e-12);
  // Values out of range are reported.
  EXPECT_ANY_THROW(MorphingSchedule("2*xi", "0", "0"));
  EXPECT_ANY_THROW(MorphingSchedule("0", "0", "xi - 0.5"));
  // Release from the distal end: A^{n_C} first.
  const MorphingSchedule distal(
    "0", "0", "xi", "", MorphingSchedule::ReleaseFrom::distal);
  EXPECT_TRUE(distal.is_released(9, 10, 0.1));
  EXPECT_FALSE(distal.is_released(8, 10, 0.1));
  EXPECT_TRUE(distal.is_released(0, 10, 1.));
  EXPECT_ANY_THROW(MorphingSchedule("xi +", "0", "0"));
}

TEST(MorpherTest, NextStageContinuesWithoutJumpAndStepsCanBeUndone)
{
  Body b;
  make_body(b, 1., 40);
  ArcLineCurve target(Point<3>(),
                      Tensor<1, 3>({1., 0., 1.}),
                      Tensor<1, 3>({0., 1., 0.}));
  target.add_line(0.3);
  target.add_arc(0.4, 1., 0.3);
  target.add_line(0.3);
  const unsigned int n = 81;
  Morpher            m(MorpherParameters(),
            straight(1., n),
            target.sample(n),
            MorphingSchedule("xi", "0", "0"),
            b.ids,
            b.x);
  for (unsigned int k = 1; k <= 20; ++k)
    m.advance_to(k / 20.);
  const auto placed = m.target_positions();

  // Step cutting: a trial step and back gives the same targets exactly.
  const auto saved = m.state();
  m.set_schedule(MorphingSchedule("1", "0", "xi"));
  const auto deployment_start = m.target_positions();
  ASSERT_EQ(deployment_start.size(), placed.size());
  for (unsigned int i = 0; i < placed.size(); ++i)
    // Same curve, first frame re-transported onto the same tangent
    // (a projection of an already orthogonal frame): rounding, 1e-14 mm.
    EXPECT_NEAR(placed[i].second.distance(deployment_start[i].second),
                0.,
                1e-14);
  const auto s0 = m.state();
  m.advance_to(0.3);
  const auto at_03 = m.target_positions();
  m.advance_to(0.6);
  m.restore(s0);
  m.advance_to(0.3);
  const auto again = m.target_positions();
  ASSERT_EQ(again.size(), at_03.size());
  for (unsigned int i = 0; i < again.size(); ++i)
    // Restoring a state replays the same operations: bitwise equal.
    EXPECT_EQ(again[i].second.distance(at_03[i].second), 0.);
  (void)saved;
}

TEST(MorpherTest, RejectsABodyGivenAlongACurveViolatingTheGuard)
{
  // The nodes' configuration (xi = 0) must satisfy (E11): here C(s(0)) = C_T,
  // a quarter circle of radius 0.06 < 1.5 x 0.05.
  Body b;
  make_body(b, 0.06 * numbers::PI / 2., 20);
  const ArcLineCurve arc = quarter_circle(0.06);
  EXPECT_ANY_THROW(Morpher(MorpherParameters(),
                           straight(arc.length(), 41),
                           arc.sample(41),
                           MorphingSchedule("1", "0", "0"),
                           b.ids,
                           b.x));
}

// The slab-positions constructor (a 'Bend-free body' of placement): nodes
// assigned to the slabs of one set of positions, their local coordinates
// taken from another, so that both move with the same rigid slab motion:
// each node's pair keeps its distance exactly, even for nodes whose two
// positions lie in different slabs of a strongly bent target curve.
TEST(MorpherTest, SlabPositionsGiveEveryNodeOneRigidMotion)
{
  Body b;
  make_body(b, 1., 20);
  // Second positions: each node 0.6 slab lengths further along z and 5 %
  // further out, so that many of them lie in the next slab.
  const unsigned int    n_C = 41;
  std::vector<Point<3>> other(b.x.size());
  for (unsigned int i = 0; i < b.x.size(); ++i)
    other[i] =
      Point<3>(1.05 * b.x[i][0], 1.05 * b.x[i][1], b.x[i][2] + 0.6 / (n_C - 1));
  const ControlCurve c_i = straight(1., n_C);
  Tensor<1, 3>       d, nh;
  d[2]  = 1.;
  nh[0] = 1.;
  ArcLineCurve quarter(Point<3>(), d, nh);
  quarter.add_arc(1., numbers::PI / 2., 0.);
  const ControlCurve c_t = quarter.sample(n_C);
  Morpher            together(MorpherParameters(),
                   c_i,
                   c_t,
                   MorphingSchedule("xi", "0", "0"),
                   b.ids,
                   other,
                   b.x,
                   MPI_COMM_SELF);
  Morpher            alone(MorpherParameters(),
                c_i,
                c_t,
                MorphingSchedule("xi", "0", "0"),
                b.ids,
                b.x);
  together.advance_to(1.);
  alone.advance_to(1.);
  unsigned int split = 0; // nodes whose two positions lie in different slabs
  for (unsigned int i = 0; i < b.x.size(); ++i)
    {
      const Point<3> x = alone.target_position(b.ids[i]),
                     y = together.target_position(b.ids[i]);
      EXPECT_NEAR(x.distance(y), b.x[i].distance(other[i]), 1e-12);
      const double slab       = std::round(b.x[i][2] * (n_C - 1)),
                   slab_other = std::round(other[i][2] * (n_C - 1));
      split += (slab != slab_other);
    }
  EXPECT_GT(split, b.x.size() / 5);
}

// A map whose curve does not move, about a bent curve (the continuation of
// a 'Bend-free body', MorpherParameters::smooth_curve = false): a tube of
// radius 0.05 given along a quarter circle of radius 0.06 violates the guard
// (E11, eps_r = 1.5) but does not fold. Without smoothing the curve stays as
// it is and every node moves radially by dr in its slab's frame; a radius
// change that reaches the curvature radius (0.05 + 0.015 > 0.06) throws.
TEST(MorpherTest, FixedCurveIsNotSmoothedAndRefusesToFold)
{
  Body b;
  make_body(b, 0.06 * numbers::PI / 2., 20);
  const ArcLineCurve arc = quarter_circle(0.06);
  const unsigned int n_C = 81;
  const ControlCurve c_t = arc.sample(n_C);
  MorpherParameters  fixed;
  fixed.smooth_curve = false;
  // The tube bent onto the arc (no smoothing on the way either).
  Morpher bend(fixed,
               straight(arc.length(), n_C),
               c_t,
               MorphingSchedule("xi", "0", "0"),
               b.ids,
               b.x);
  bend.advance_to(1.);
  std::vector<Point<3>> bent(b.x.size());
  for (unsigned int i = 0; i < b.x.size(); ++i)
    bent[i] = bend.target_position(b.ids[i]);

  // The guard refuses a body given along this curve ...
  EXPECT_ANY_THROW(Morpher(MorpherParameters(),
                           c_t,
                           c_t,
                           MorphingSchedule("0", "xi*0.005", "0"),
                           b.ids,
                           bent));
  // ... a fixed curve takes it and grows it radially.
  const double dr = 0.005;
  Morpher      grow(
    fixed, c_t, c_t, MorphingSchedule("0", "xi*0.005", "0"), b.ids, bent);
  grow.advance_to(1.);
  for (unsigned int j = 0; j < n_C; ++j)
    EXPECT_EQ(grow.curve().point(j).distance(c_t.point(j)), 0.);
  for (unsigned int i = 0; i < b.x.size(); ++i)
    {
      const auto        &c = grow.local_coordinates(b.ids[i]);
      const Point<3>     x = grow.target_position(b.ids[i]);
      const auto        &f = grow.frames()[c.curve_point];
      const Tensor<1, 3> q = x - grow.curve().point(c.curve_point);
      EXPECT_NEAR(q * f.tangent, c.z, 1e-12);
      EXPECT_NEAR(std::hypot(q * f.normal, q * f.binormal), c.r + dr, 1e-12);
      EXPECT_NEAR(x.distance(bent[i]), dr, 1e-12);
    }
  Morpher fold(
    fixed, c_t, c_t, MorphingSchedule("0", "xi*0.015", "0"), b.ids, bent);
  EXPECT_NO_THROW(fold.advance_to(0.2));
  EXPECT_ANY_THROW(fold.advance_to(1.));
}

// Slab interpolation (MorpherParameters::interpolate_slabs): a straight tube
// of radius 0.05 morphed onto a quarter circle of radius 1 (dphi = ds/R
// between neighbouring frames). Two points of the tube a distance eps apart
// on either side of a slab boundary go to targets that differ by the jump
// of the map there: for the rigid slabs of (E9) that is r dphi to first
// order at the points in the plane of the bend (the rotation between the
// two frames; the largest jump is bounded below by half of it),
// for the interpolated map it is the map's gradient times eps (bounded by
// 10 eps). Both maps are the identity at xi = 0 and, with dr, agree on a
// straight target curve (frames parallel: the blend of two equal rigid
// motions), and the interpolated one keeps the distance to the arc within
// the rigid map's bound.
TEST(MorpherTest, InterpolatedSlabsAreContinuousWhereRigidSlabsJump)
{
  const unsigned int n_C = 41;
  const double       L = numbers::PI / 2., ds = L / (n_C - 1.), r = 0.05;
  const double       eps = 1e-9;
  const ControlCurve c_i = straight(L, n_C);
  const ArcLineCurve arc = quarter_circle(1.);
  // Points at radius r, 8 angles, either side of the boundaries between
  // slabs j and j + 1 (at z = (j + 1/2) ds).
  std::vector<Morpher::NodeId> ids;
  std::vector<Point<3>>        x;
  for (unsigned int j = 5; j < 35; j += 3)
    for (unsigned int a = 0; a < 8; ++a)
      for (const double side : {-1., 1.})
        {
          const double phi = a * numbers::PI / 4.;
          ids.push_back(ids.size());
          x.emplace_back(r * std::cos(phi),
                         r * std::sin(phi),
                         (j + 0.5) * ds + side * eps / 2.);
        }
  MorpherParameters linear, rigid;
  linear.interpolate_slabs = true;
  rigid.interpolate_slabs  = false;
  const MorphingSchedule schedule("xi", "0.01*xi", "0");
  Morpher m_linear(linear, c_i, arc.sample(n_C), schedule, ids, x);
  Morpher m_rigid(rigid, c_i, arc.sample(n_C), schedule, ids, x);
  for (unsigned int i = 0; i < ids.size(); ++i)
    {
      EXPECT_LE(m_linear.target_position(ids[i]).distance(x[i]), 1e-14);
      EXPECT_LE(m_rigid.target_position(ids[i]).distance(x[i]), 1e-14);
    }
  m_linear.advance_to(1.);
  m_rigid.advance_to(1.);
  double max_rigid_jump = 0., max_linear_jump = 0.;
  for (unsigned int i = 0; i < ids.size(); i += 2)
    {
      // The two points must lie in neighbouring slabs.
      ASSERT_EQ(m_linear.local_coordinates(ids[i]).curve_point + 1,
                m_linear.local_coordinates(ids[i + 1]).curve_point);
      const double rigid_jump = m_rigid.target_position(ids[i]).distance(
                     m_rigid.target_position(ids[i + 1])),
                   linear_jump = m_linear.target_position(ids[i]).distance(
                     m_linear.target_position(ids[i + 1]));
      max_rigid_jump  = std::max(max_rigid_jump, rigid_jump);
      max_linear_jump = std::max(max_linear_jump, linear_jump);
      // Radius change 0.01: each target lies at r + 0.01 from the arc up to
      // the tangent-line error of the slabs, ds^2/(R - r).
      const Point<3>     c(1., 0., 0.); // the arc's centre, in the x-z plane
      const Tensor<1, 3> q = m_linear.target_position(ids[i]) - c;
      EXPECT_NEAR(std::hypot(std::hypot(q[0], q[2]) - 1., q[1]),
                  r + 0.01,
                  ds * ds / (1. - r));
    }
  EXPECT_GE(max_rigid_jump, 0.5 * r * ds) << "the rigid map jumps";
  EXPECT_LE(max_linear_jump, 10. * eps) << "the interpolated map does not";

  // A straight target curve (moved and tilted, same point spacing): both
  // maps agree.
  const Tensor<1, 3>    e({0.2 / std::sqrt(1.04), 0., 1. / std::sqrt(1.04)});
  std::vector<Point<3>> tilted(n_C);
  for (unsigned int j = 0; j < n_C; ++j)
    tilted[j] = Point<3>(0.3, -0.1, 0.5) + j * ds * e;
  Morpher s_linear(linear, c_i, ControlCurve(tilted), schedule, ids, x);
  Morpher s_rigid(rigid, c_i, ControlCurve(tilted), schedule, ids, x);
  s_linear.advance_to(1.);
  s_rigid.advance_to(1.);
  for (const auto id : ids)
    EXPECT_LE(s_linear.target_position(id).distance(
                s_rigid.target_position(id)),
              1e-13);
}
