// Material field providers: vessel frame, fibre directions, diameter and
// blend weight from a centreline (straight and curved synthetic tubes with
// hand-computed values), and the CSV point-cloud provider.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <materials/cosine_ramp.h>
#include <materials/material_field_providers.h>
#include <materials/vessel_centreline.h>
#include <modules/core/point_csv.h>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace dealii;
using namespace evar;

namespace
{
  double
  deg(const double d)
  {
    return d * numbers::PI / 180.;
  }

  CentrelineFieldProvider::Settings
  settings(const double                                  gamma_deg,
           const double                                  d_AA,
           const CentrelineFieldProvider::DiameterSource source =
             CentrelineFieldProvider::DiameterSource::distance)
  {
    CentrelineFieldProvider::Settings s;
    s.fibre_angle      = deg(gamma_deg);
    s.healthy_diameter = d_AA;
    s.diameter_source  = source;
    return s;
  }

  // Straight centreline along z, points every 10 mm from z = 0 to 100.
  VesselCentreline
  straight(std::vector<double> diameters = {})
  {
    std::vector<Point<3>> p;
    for (unsigned int k = 0; k <= 10; ++k)
      p.emplace_back(0., 0., 10. * k);
    return VesselCentreline(p, diameters);
  }

  // Quarter circle of radius R in the x-y plane, points every dtheta.
  constexpr double R      = 50.;
  constexpr double dtheta = 2. * numbers::PI / 180.;
  VesselCentreline
  arc()
  {
    std::vector<Point<3>> p;
    for (unsigned int k = 0; k <= 45; ++k)
      p.emplace_back(R * std::cos(k * dtheta), R * std::sin(k * dtheta), 0.);
    return VesselCentreline(p);
  }

  std::string
  write_file(const std::string &name, const std::string &content)
  {
    const std::string path = "evar_test_" + name;
    std::ofstream(path) << content;
    return path;
  }

  std::string
  message_of(const std::function<void()> &f)
  {
    try
      {
        f();
      }
    catch (const ExceptionBase &e)
      {
        return e.what();
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(CentrelineFields, StraightTubeHandComputed)
{
  const double            gamma = 40., d_AA = 18.;
  CentrelineFieldProvider provider(straight(), settings(gamma, d_AA));
  const double            r = 12., phi = 0.7, z = 33.;
  const Point<3>          X(r * std::cos(phi), r * std::sin(phi), z);
  MaterialPointFields<3>  f;
  provider.fill(X, f);
  // By hand: t = e_z, e_r = (cos phi, sin phi, 0), e_theta = t x e_r =
  // (-sin phi, cos phi, 0), a = cos(g) e_theta +- sin(g) e_z, d = 2 r = 24 mm,
  // lambda = (1 - cos(pi (24 - 21.6)/(27 - 21.6)))/2.
  const Tensor<1, 3> e_t({-std::sin(phi), std::cos(phi), 0.}),
    e_z({0., 0., 1.});
  ASSERT_EQ(f.fibre_directions.size(), 2u);
  // Straight line: the frame is exact up to rounding (~1e-16).
  EXPECT_LT((f.fibre_directions[0] -
             (std::cos(deg(gamma)) * e_t + std::sin(deg(gamma)) * e_z))
              .norm(),
            1e-14);
  EXPECT_LT((f.fibre_directions[1] -
             (std::cos(deg(gamma)) * e_t - std::sin(deg(gamma)) * e_z))
              .norm(),
            1e-14);
  EXPECT_NEAR(f.vessel_diameter, 24., 1e-13);
  EXPECT_NEAR(f.blend_weight,
              (1. - std::cos(numbers::PI * 2.4 / 5.4)) / 2.,
              1e-14);
  // Unit fibres, tangent to the wall (orthogonal to e_r), at +-gamma from
  // e_theta.
  const Tensor<1, 3> e_r({std::cos(phi), std::sin(phi), 0.});
  for (const auto &a : f.fibre_directions)
    {
      EXPECT_NEAR(a.norm(), 1., 1e-15);
      EXPECT_NEAR(a * e_r, 0., 1e-15);
      EXPECT_NEAR(a * e_t, std::cos(deg(gamma)), 1e-15);
    }
  // A healthy-size point (d < 1.2 d_AA) and an aneurysmatic one (d > 1.5 d_AA).
  provider.fill(Point<3>(10., 0., 50.), f);
  EXPECT_EQ(f.blend_weight, 0.);
  provider.fill(Point<3>(0., -14., 50.), f);
  EXPECT_EQ(f.blend_weight, 1.);
}

TEST(CentrelineFields, StraightTubeSuppliedDiameters)
{
  // d(z) = 20 + 0.2 z at the points, linear in between: at z = 33, 26.6 mm.
  std::vector<double> d;
  for (unsigned int k = 0; k <= 10; ++k)
    d.push_back(20. + 2. * k);
  CentrelineFieldProvider provider(
    straight(d),
    settings(45., 20., CentrelineFieldProvider::DiameterSource::centreline));
  MaterialPointFields<3> f;
  provider.fill(Point<3>(3., 4., 33.), f);
  EXPECT_NEAR(f.vessel_diameter, 26.6, 1e-13);
  EXPECT_NEAR(f.blend_weight, diameter_blend_weight(26.6, 20.), 1e-15);
  // d_AA as the mean over the proximal 20 mm: mean of 20 + 0.2 z on [0, 20]
  // = 22.
  EXPECT_NEAR(provider.get_centreline().mean_proximal_diameter(20.),
              22.,
              1e-13);
  EXPECT_NEAR(provider.get_centreline().mean_proximal_diameter(15.),
              21.5,
              1e-13);
  // Centreline diameters requested but not supplied.
  EXPECT_THROW(
    CentrelineFieldProvider(
      straight(),
      settings(45., 20., CentrelineFieldProvider::DiameterSource::centreline)),
    ExceptionBase);
}

TEST(CentrelineFields, CurvedTubeAtVerticesExact)
{
  // Quarter torus, centreline radius R = 50 mm, tube radius r = 10 mm. At the
  // angle theta_j of a centreline vertex and on the outer half of the tube
  // (cos phi > 0) the nearest polyline point is the vertex itself, whose
  // central-difference tangent is the exact circle tangent (equal spacing):
  // the frame is exact up to rounding.
  CentrelineFieldProvider provider(arc(), settings(49.98, 22.5));
  const double            r = 10.;
  for (const unsigned int j : {1u, 10u, 23u, 44u})
    for (const double phi : {0., 0.6, -1.2, 1.5})
      {
        const double       theta = j * dtheta;
        const Tensor<1, 3> e_R({std::cos(theta), std::sin(theta), 0.}),
          e_z({0., 0., 1.});
        const Tensor<1, 3>     t({-std::sin(theta), std::cos(theta), 0.});
        const Tensor<1, 3>     e_r  = std::cos(phi) * e_R + std::sin(phi) * e_z;
        const Tensor<1, 3>     e_th = cross_product_3d(t, e_r);
        const Point<3>         X    = Point<3>(R * e_R) + r * e_r;
        MaterialPointFields<3> f;
        provider.fill(X, f);
        const double g = deg(49.98);
        EXPECT_NEAR(f.vessel_diameter, 2. * r, 1e-12)
          << "j " << j << " phi " << phi;
        EXPECT_LT((f.fibre_directions[0] -
                   (std::cos(g) * e_th + std::sin(g) * t))
                    .norm(),
                  1e-12);
        EXPECT_LT((f.fibre_directions[1] -
                   (std::cos(g) * e_th - std::sin(g) * t))
                    .norm(),
                  1e-12);
      }
}

TEST(CentrelineFields, CurvedTubeBetweenVerticesWithinChordError)
{
  // Mid-segment and on the inner side the polyline (chords) is up to the
  // sagitta s = R (1 - cos(dtheta/2)) = 7.6e-3 mm away from the circle, so
  // the distance, and d/2, are off by at most s and the radial direction by
  // at most s/r (r = 10 mm) in angle; the tangent at mid-segment is exact by
  // symmetry of the interpolated vertex tangents. Tolerances: 1.01 x these.
  CentrelineFieldProvider provider(arc(), settings(30., 22.5));
  const double            r = 10., sagitta = R * (1. - std::cos(dtheta / 2.));
  double                  worst_d = 0.;
  for (const double theta :
       {0.5 * dtheta, 10.5 * dtheta, 30.25 * dtheta, 40. * dtheta})
    for (const double phi : {0., 2.0, numbers::PI, -2.5})
      {
        const Tensor<1, 3> e_R({std::cos(theta), std::sin(theta), 0.}),
          e_z({0., 0., 1.});
        const Tensor<1, 3>     t({-std::sin(theta), std::cos(theta), 0.});
        const Tensor<1, 3>     e_r  = std::cos(phi) * e_R + std::sin(phi) * e_z;
        const Tensor<1, 3>     e_th = cross_product_3d(t, e_r);
        MaterialPointFields<3> f;
        provider.fill(Point<3>(R * e_R) + r * e_r, f);
        EXPECT_NEAR(f.vessel_diameter, 2. * r, 2. * 1.01 * sagitta)
          << theta << " " << phi;
        worst_d = std::max(worst_d, std::abs(f.vessel_diameter - 2. * r));
        const double g = deg(30.);
        // Tangent error <= dtheta/4 at quarter-segment positions (linear
        // interpolation of unit vectors), radial error <= s/r.
        const double angle_tol = 1.01 * (sagitta / r + dtheta / 4.);
        EXPECT_LT((f.fibre_directions[0] -
                   (std::cos(g) * e_th + std::sin(g) * t))
                    .norm(),
                  angle_tol);
        EXPECT_LT((f.fibre_directions[1] -
                   (std::cos(g) * e_th - std::sin(g) * t))
                    .norm(),
                  angle_tol);
      }
  std::cout << "[ measured ] curved tube: max |d - 2r| " << worst_d
            << " mm (sagitta " << sagitta << " mm)" << std::endl;
}

TEST(CentrelineFields, FrameContinuousAcrossAVertex)
{
  // Linear interpolation of the vertex tangents: moving across vertex 20 by
  // +-1e-6 rad changes the fibres by O(1e-6), not by the polyline's kink angle
  // dtheta = 0.035 (what a per-segment tangent would give).
  CentrelineFieldProvider provider(arc(), settings(49.98, 22.5));
  MaterialPointFields<3>  f1, f2;
  const double            theta = 20. * dtheta;
  const auto              X     = [&](double th) {
    return Point<3>((R + 10.) * std::cos(th), (R + 10.) * std::sin(th), 3.);
  };
  provider.fill(X(theta - 1e-6), f1);
  provider.fill(X(theta + 1e-6), f2);
  EXPECT_LT((f1.fibre_directions[0] - f2.fibre_directions[0]).norm(), 1e-4);
  EXPECT_LT((f1.fibre_directions[1] - f2.fibre_directions[1]).norm(), 1e-4);
}

TEST(CentrelineFields, PointOnTheCentrelineIsAnError)
{
  CentrelineFieldProvider provider(straight(), settings(45., 20.));
  MaterialPointFields<3>  f;
  EXPECT_NE(message_of([&] {
              provider.fill(Point<3>(0., 0., 5.), f);
            }).find("lies on the vessel centreline"),
            std::string::npos);
  EXPECT_THROW(VesselCentreline({Point<3>(0., 0., 0.)}), ExceptionBase);
  EXPECT_THROW(VesselCentreline({Point<3>(0., 0., 0.), Point<3>(0., 0., 0.)}),
               ExceptionBase);
}

TEST(CentrelineFields, ReadCentrelineCsv)
{
  const std::string path =
    write_file("centreline.csv",
               "x,y,z,diameter\n0,0,0,20\n0,0,10,22\n# comment\n0,0,20,24\n");
  const auto c = VesselCentreline::read_csv(path);
  EXPECT_EQ(c.get_points().size(), 3u);
  EXPECT_TRUE(c.has_diameters());
  EXPECT_NEAR(c.diameter(c.frame(Point<3>(5., 0., 15.))), 23., 1e-13);
  std::remove(path.c_str());
}

TEST(CsvFieldProvider, NearestPointLookup)
{
  const std::string      path = write_file("hu.csv",
                                      "# x, y, z, HU\n"
                                           "x,y,z,value\n"
                                           "0, 0, 0, 10\n"
                                           "10, 0, 0, 200\n"
                                           "0, 10, 0, 500\n"
                                           "\n"
                                           "0, 0, 10, -3.5e1\n");
  CsvFieldProvider       hu(path, CsvFieldProvider::parse_target("Hounsfield"));
  MaterialPointFields<3> f;
  hu.fill(Point<3>(1., 1., 1.), f);
  EXPECT_EQ(f.hounsfield, 10.); // values are copied, no arithmetic
  hu.fill(Point<3>(7., 1., 0.), f);
  EXPECT_EQ(f.hounsfield, 200.);
  hu.fill(Point<3>(0., 9., 2.), f);
  EXPECT_EQ(f.hounsfield, 500.);
  hu.fill(Point<3>(0., 0., 100.), f);
  EXPECT_EQ(f.hounsfield, -35.);
  // Other targets, and the other fields are left alone.
  f.ilt_relative_depth = 0.25;
  CsvFieldProvider d(path, CsvFieldProvider::Target::vessel_diameter);
  d.fill(Point<3>(9., 0., 0.), f);
  EXPECT_EQ(f.vessel_diameter, 200.);
  EXPECT_EQ(f.ilt_relative_depth, 0.25);
  // A file that does not cover the point within the allowed distance.
  CsvFieldProvider strict(path, CsvFieldProvider::Target::hounsfield, 5.);
  EXPECT_NE(message_of([&] {
              strict.fill(Point<3>(50., 50., 50.), f);
            }).find("Does the file cover"),
            std::string::npos);
  std::remove(path.c_str());
}

TEST(CsvFieldProvider, ClearErrorsForMissingOrIllFormedFiles)
{
  EXPECT_NE(message_of([] {
              PointCloudField("evar_no_such_file.csv");
            }).find("Cannot open the CSV file 'evar_no_such_file.csv'"),
            std::string::npos);
  const auto expect_error = [](const std::string &content,
                               const std::string &needle) {
    const std::string path = write_file("bad.csv", content);
    const std::string msg  = message_of([&] { PointCloudField f(path); });
    EXPECT_NE(msg.find(needle), std::string::npos)
      << "content: " << content << "\nmessage: " << msg;
    std::remove(path.c_str());
  };
  expect_error("0,0,0,1\n0,0,1\n", "line 2: 3 columns");
  expect_error("0,0,0,1\n0,0,1,2,3\n", "line 2: 5 columns");
  expect_error("0,0,0,1\n0,abc,1,2\n", "line 2: 'abc' is not a number");
  expect_error("0,0,0,1\n0,0,1,2,\n", "line 2: trailing comma");
  expect_error("0,0,0,nan\n", "line 1: 'nan' is not a number");
  expect_error("# only a comment\n", "holds no data lines");
  EXPECT_THROW(CsvFieldProvider::parse_target("temperature"), ExceptionBase);
}

TEST(CompositeFieldProvider, AppliesProvidersInOrder)
{
  const std::string         path = write_file("depth.csv", "0,0,0,0.75\n");
  CompositeFieldProvider<3> all;
  all.add(
    std::make_shared<CentrelineFieldProvider>(straight(), settings(45., 20.)));
  all.add(std::make_shared<CsvFieldProvider>(
    path, CsvFieldProvider::Target::ilt_relative_depth));
  MaterialPointFields<3> f;
  all.fill(Point<3>(11., 0., 40.), f);
  EXPECT_NEAR(f.vessel_diameter, 22., 1e-13);
  EXPECT_EQ(f.ilt_relative_depth, 0.75);
  EXPECT_EQ(f.fibre_directions.size(), 2u);
  std::remove(path.c_str());
}

TEST(CentrelineFieldProvider, ParametersParseAndValidate)
{
  ParameterHandler prm;
  CentrelineFieldProvider::declare_parameters(prm);
  // Defaults: 49.98 deg, 22.5 mm, distance to centreline.
  auto s = CentrelineFieldProvider::parse_settings(prm);
  EXPECT_NEAR(s.fibre_angle, deg(49.98), 1e-15);
  EXPECT_EQ(s.healthy_diameter, 22.5);
  EXPECT_TRUE(s.diameter_source ==
              CentrelineFieldProvider::DiameterSource::distance);
  prm.set("Fibre angle", "30");
  prm.set("Diameter source", "centreline diameters");
  s = CentrelineFieldProvider::parse_settings(prm);
  EXPECT_NEAR(s.fibre_angle, deg(30.), 1e-15);
  EXPECT_TRUE(s.diameter_source ==
              CentrelineFieldProvider::DiameterSource::centreline);
  // Out-of-range values are rejected by the patterns.
  EXPECT_ANY_THROW(prm.set("Fibre angle", "95"));
  EXPECT_ANY_THROW(prm.set("Diameter source", "guess"));
}
