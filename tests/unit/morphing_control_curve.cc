// ControlCurve: CSV input with any spacing, arc-length resampling,
// sub-curves, and the error messages for bad input (METHOD section 2).
#include <gtest/gtest.h>
#include <morphing/control_curve.h>

#include <cctype>
#include <cmath>
#include <fstream>

using namespace dealii;
using namespace evar;

namespace
{
  std::string
  write_file(const std::string &name, const std::string &text)
  {
    std::ofstream out(name);
    out << text;
    return name;
  }

  // Expects @p f to throw an exception whose message contains @p fragment.
  template <typename F>
  void
  expect_error_containing(F &&f, const std::string &fragment)
  {
    try
      {
        f();
        ADD_FAILURE() << "no exception; expected one mentioning <" << fragment
                      << ">";
      }
    catch (const std::exception &e)
      {
        // deal.II wraps the message over lines: compare with white space
        // collapsed.
        std::string message;
        for (const char ch : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(ch)))
            message += ch;
          else if (!message.empty() && message.back() != ' ')
            message += ' ';
        EXPECT_NE(message.find(fragment), std::string::npos) << e.what();
      }
  }
} // namespace

TEST(ControlCurveTest, ReadsCsvWithAnySpacingAndResamplesEquallyInArcLength)
{
  // An L-shaped polyline of length 3 with unequal spacing, comma/space/
  // semicolon separators, a header, a comment and an empty line.
  const auto         file = write_file("curve_l_shape.csv",
                               "x,y,z\n"
                                       "# a comment\n"
                                       "0, 0, 0\n"
                                       "0.5 0 0\n"
                                       "\n"
                                       "2;0;0\n"
                                       "2,1,0\n");
  const ControlCurve c    = ControlCurve::read_csv(file, 7);
  ASSERT_EQ(c.n_points(), 7u);
  // The resampled points lie on the input polyline at s = k/2 (the corner
  // at s = 2 is a sample, so the length is exactly 3 up to rounding: 1e-14
  // is a few ulps of the sums involved).
  EXPECT_NEAR(c.length(), 3., 1e-14);
  for (unsigned int k = 0; k < 7; ++k)
    {
      const double   s = 0.5 * k;
      const Point<3> expected =
        s <= 2 ? Point<3>(s, 0, 0) : Point<3>(2, s - 2, 0);
      EXPECT_NEAR(c.point(k).distance(expected), 0., 1e-14) << k;
      EXPECT_NEAR(c.arc_length(k), s, 1e-14) << k;
    }
  // value() interpolates linearly in arc length (exact on a straight edge).
  EXPECT_NEAR(c.value(2.75).distance(Point<3>(2, 0.75, 0)), 0., 1e-14);
}

TEST(ControlCurveTest, SubCurveHasRequestedLengthAndStart)
{
  std::vector<Point<3>> x;
  for (unsigned int k = 0; k <= 10; ++k)
    x.emplace_back(0.1 * k * k, 0, 0); // straight, unequal spacing, length 10
  const ControlCurve c(x);
  const ControlCurve sub = c.sub_curve(2.5, 4., 9);
  ASSERT_EQ(sub.n_points(), 9u);
  // Straight curve: start, end, length and spacing exact to rounding
  // (1e-13 ~ ulps of coordinates of size 10).
  EXPECT_NEAR(sub.point(0)[0], 2.5, 1e-13);
  EXPECT_NEAR(sub.point(8)[0], 6.5, 1e-13);
  EXPECT_NEAR(sub.length(), 4., 1e-13);
  for (unsigned int k = 1; k < 9; ++k)
    EXPECT_NEAR(sub.point(k).distance(sub.point(k - 1)), 0.5, 1e-13);
  expect_error_containing([&] { c.sub_curve(8., 4., 5); }, "does not fit");
}

TEST(ControlCurveTest, ClearErrorsForBadInput)
{
  expect_error_containing(
    [] { ControlCurve::read_csv("no_such_curve_file.csv", 10); },
    "cannot be opened");
  const auto bad = write_file("curve_bad.csv", "0,0,0\n1,0\n");
  expect_error_containing([&] { ControlCurve::read_csv(bad, 10); }, "line 2");
  const auto word = write_file("curve_word.csv", "0,0,0\n1,zero,0\n");
  expect_error_containing([&] { ControlCurve::read_csv(word, 10); }, "line 2");
  const auto dup = write_file("curve_dup.csv", "0,0,0\n1,0,0\n1,0,0\n2,0,0\n");
  expect_error_containing([&] { ControlCurve::read_csv(dup, 10); },
                          "identical");
  const auto one = write_file("curve_one.csv", "0,0,0\n");
  expect_error_containing([&] { ControlCurve::read_csv(one, 10); },
                          "at least two");
  expect_error_containing(
    [] {
      ControlCurve(std::vector<Point<3>>{Point<3>(0, 0, 0),
                                         Point<3>(0, 0, 0),
                                         Point<3>(1, 0, 0)});
    },
    "identical");
}

TEST(ControlCurveTest, InterpolationIsLinearInTheParameter)
{
  const ControlCurve a(std::vector<Point<3>>{Point<3>(0, 0, 0),
                                             Point<3>(1, 0, 0),
                                             Point<3>(2, 0, 0)});
  const ControlCurve b(std::vector<Point<3>>{Point<3>(0, 0, 0),
                                             Point<3>(0, 1, 0),
                                             Point<3>(0, 2, 0)});
  const ControlCurve c = interpolate(a, b, 0.25);
  // (E10) exactly: 0.75 a + 0.25 b (values representable, rounding only).
  EXPECT_NEAR(c.point(2).distance(Point<3>(1.5, 0.5, 0)), 0., 1e-15);
  // Curves running against each other collapse at s = 1/2: a clear error.
  const ControlCurve back(std::vector<Point<3>>{Point<3>(0, 0, 0),
                                                Point<3>(-1, 0, 0),
                                                Point<3>(-2, 0, 0)});
  expect_error_containing([&] { interpolate(a, back, 0.5); },
                          "run against each other");
}

// curvature_scaled (the curve a 'Bend-free body' reference follows,
// PlacementStage): a quarter circle of radius R whose turning angles are
// scaled by a is, point by point, the circular arc of radius R / a with the
// same start, start direction, plane and arc length (closed form).
TEST(ControlCurveTest, CurvatureScaledArcIsTheArcOfScaledRadius)
{
  const double       R = 30., a = 0.8;
  const unsigned int n     = 201;
  const double       Theta = numbers::PI / 2.;
  // Points on the circle (chords of equal length), in the x-z plane.
  const auto arc = [&](const double radius, const double angle_per_chord) {
    std::vector<Point<3>> p(n);
    for (unsigned int j = 0; j < n; ++j)
      {
        const double phi = angle_per_chord * j;
        p[j] =
          Point<3>(radius * (1. - std::cos(phi)), 0., radius * std::sin(phi));
      }
    return p;
  };
  const ControlCurve circle(arc(R, Theta / (n - 1)));
  const ControlCurve scaled =
    curvature_scaled(circle, std::vector<double>(n, a));
  // Chord length of the original: 2 R sin(dphi/2); the scaled curve has the
  // same chords turned by a dphi: a circle through them has radius
  // chord / (2 sin(a dphi / 2)).
  const double dphi  = Theta / (n - 1);
  const double chord = 2. * R * std::sin(dphi / 2.);
  const double R_a   = chord / (2. * std::sin(a * dphi / 2.));
  // The chords of the scaled circle subtend a dphi at its centre, starting
  // tangent to the original's first chord: rotate the arc of R_a so that
  // its first chord has the direction of the original's.
  const double          tilt = (dphi - a * dphi) / 2.;
  std::vector<Point<3>> expected(n);
  for (unsigned int j = 0; j < n; ++j)
    {
      const double phi = a * dphi * j;
      const double x = R_a * (1. - std::cos(phi)), z = R_a * std::sin(phi);
      // Rotate (x, z) about the origin by the tilt (towards +x).
      expected[j] = Point<3>(x * std::cos(tilt) + z * std::sin(tilt),
                             0.,
                             -x * std::sin(tilt) + z * std::cos(tilt));
    }
  double largest = 0.;
  for (unsigned int j = 0; j < n; ++j)
    largest = std::max(largest, scaled.point(j).distance(expected[j]));
  EXPECT_LT(largest, 1e-10 * R);
  EXPECT_NEAR(scaled.length(), circle.length(), 1e-10 * R);
  for (unsigned int j = 0; j < n; ++j)
    EXPECT_NEAR(scaled.point(j)[1], 0., 1e-12) << "stays in its plane";
  // A factor 1 returns the curve.
  const ControlCurve same =
    curvature_scaled(circle, std::vector<double>(n, 1.));
  for (unsigned int j = 0; j < n; ++j)
    EXPECT_LT(same.point(j).distance(circle.point(j)), 1e-12 * R);
}
