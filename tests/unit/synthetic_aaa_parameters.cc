// Bad geometry parameters stop with a message naming the parameter; the
// calcification spots depend on the seed only, reproducibly.
#include <gtest/gtest.h>
#include <modules/geometry/hounsfield_field.h>

#include <cctype>
#include <cstdio>
#include <cstring>

#include "mesh_test_utilities.h"

using namespace evar;

namespace
{
  /** The message of the exception thrown by make_builder(), or "" if none. */
  std::string
  error_of(const std::map<std::string, std::string> &overrides)
  {
    try
      {
        mesh_testing::make_builder(mesh_testing::preset("demo"), overrides);
      }
    catch (const std::exception &e)
      {
        // deal.II wraps exception text; collapse whitespace.
        std::string out;
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            out += c;
          else if (!out.empty() && out.back() != ' ')
            out += ' ';
        return out;
      }
    return "";
  }
} // namespace

TEST(SyntheticAAAParameters, IltThickerThanTheSacAllows)
{
  const std::string msg =
    error_of({{"Synthetic AAA/Maximum ILT thickness", "16"}});
  EXPECT_NE(msg.find("'Maximum ILT thickness'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("thicker than the sac allows"), std::string::npos) << msg;
}

TEST(SyntheticAAAParameters, StentGraftLongerThanTheVessel)
{
  const std::string msg = error_of({{"Stent-graft/Length", "150"}});
  EXPECT_NE(msg.find("parameter 'Length'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("longer than the synthetic vessel"), std::string::npos)
    << msg;
}

TEST(SyntheticAAAParameters, NeckAngleThatFoldsTheWall)
{
  const std::string msg = error_of({{"Synthetic AAA/Neck angle", "120"}});
  EXPECT_NE(msg.find("'Neck angle'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("folds the wall"), std::string::npos) << msg;
}

TEST(SyntheticAAAParameters, StentCrestThatFolds)
{
  const std::string msg = error_of({{"Stent-graft/Periods per limb", "14"}});
  EXPECT_NE(msg.find("'Periods per limb'"), std::string::npos) << msg;
}

TEST(SyntheticAAAParameters, PresetsAreValid)
{
  EXPECT_EQ(error_of({}), "");
  EXPECT_NO_THROW(mesh_testing::make_builder(mesh_testing::preset("paper")));
}

TEST(SyntheticAAACalcification, SameSeedSameMeshBitForBit)
{
  const auto a =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  const auto b =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  ASSERT_EQ(a.vessel.mesh.vertices.size(), b.vessel.mesh.vertices.size());
  // Bitwise: memcmp, no tolerance.
  EXPECT_EQ(std::memcmp(a.vessel.mesh.vertices.data(),
                        b.vessel.mesh.vertices.data(),
                        a.vessel.mesh.vertices.size() * sizeof(Point<3>)),
            0);
  const auto &ha =
    dynamic_cast<const SpotHounsfieldField &>(*a.vessel.hounsfield);
  const auto &hb =
    dynamic_cast<const SpotHounsfieldField &>(*b.vessel.hounsfield);
  ASSERT_EQ(ha.get_centres().size(), 5u);
  EXPECT_EQ(std::memcmp(ha.get_centres().data(),
                        hb.get_centres().data(),
                        5 * sizeof(Point<3>)),
            0);
  EXPECT_EQ(ha.get_support_radius(), hb.get_support_radius());
  const auto mesh_a = a.coarse_mesh(), mesh_b = b.coarse_mesh();
  ASSERT_EQ(mesh_a.cells.size(), mesh_b.cells.size());
  for (unsigned int c = 0; c < mesh_a.cells.size(); ++c)
    {
      ASSERT_EQ(mesh_a.cells[c].vertices, mesh_b.cells[c].vertices);
      ASSERT_EQ(mesh_a.cells[c].material_id, mesh_b.cells[c].material_id);
    }
  for (const auto &x : mesh_a.vertices)
    ASSERT_EQ(ha.value(x), hb.value(x));
}

TEST(SyntheticAAACalcification, DifferentSeedMovesTheSpots)
{
  const auto a = mesh_testing::build_and_measure(mesh_testing::preset("demo"));
  const auto b =
    mesh_testing::build_and_measure(mesh_testing::preset("demo"),
                                    {{"Synthetic AAA/Random seed", "2"}});
  const auto &ca =
    dynamic_cast<const SpotHounsfieldField &>(*a.geometry.vessel.hounsfield)
      .get_centres();
  const auto &cb =
    dynamic_cast<const SpotHounsfieldField &>(*b.geometry.vessel.hounsfield)
      .get_centres();
  // Every spot of seed 2 is away from every spot of seed 1 by more than 1 mm
  // (an element size), i.e. the spots really moved.
  for (const auto &x : cb)
    for (const auto &y : ca)
      EXPECT_GT(x.distance(y), 1.) << x << " vs " << y;
  // The mesh itself does not depend on the seed.
  EXPECT_EQ(std::memcmp(a.geometry.vessel.mesh.vertices.data(),
                        b.geometry.vessel.mesh.vertices.data(),
                        a.geometry.vessel.mesh.vertices.size() *
                          sizeof(Point<3>)),
            0);
  // And the calcified fraction is met for the new seed too (tolerance as in
  // mesh_presets).
  EXPECT_NEAR(b.stats.get("calc_volume_fraction"), 0.05, 0.005);
}

TEST(SyntheticAAACalcification, PeakAboveThresholdAndSmooth)
{
  const auto g =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  const auto &h =
    dynamic_cast<const SpotHounsfieldField &>(*g.vessel.hounsfield);
  // At a centre the field is the peak (1000 HU by default), far away the
  // background (40 HU).
  EXPECT_DOUBLE_EQ(h.value(h.get_centres()[0]), 1000.);
  EXPECT_DOUBLE_EQ(h.value(Point<3>(1e3, 0, 0)), 40.);
  // C1 at the support boundary: the value just inside differs from the
  // background by O(eps^2) (cos^2 profile): below 1e-3 HU for eps = 1e-3 mm.
  Point<3> p = h.get_centres()[0];
  p[1] += h.get_support_radius() - 1e-3;
  bool isolated = true;
  for (unsigned int i = 1; i < h.get_centres().size(); ++i)
    isolated =
      isolated && p.distance(h.get_centres()[i]) > h.get_support_radius();
  if (isolated)
    EXPECT_NEAR(h.value(p), 40., 1e-3);
}

TEST(Centreline, CsvRoundTrip)
{
  const auto g =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  g.vessel.centreline.write_csv("centreline_roundtrip.csv");
  const Centreline c = Centreline::read_csv("centreline_roundtrip.csv");
  ASSERT_EQ(c.size(), g.vessel.centreline.size());
  for (unsigned int j = 0; j < c.size(); ++j)
    // Written with 17 significant digits: exact up to the last bit or so.
    EXPECT_LT(c.get_points()[j].distance(g.vessel.centreline.get_points()[j]),
              1e-12);
  std::remove("centreline_roundtrip.csv");
  try
    {
      Centreline::read_csv("no_such_centreline.csv");
      FAIL() << "missing file accepted";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("no_such_centreline.csv"),
                std::string::npos)
        << e.what();
    }
}

TEST(Centreline, TargetControlCurveStartsAtTheLanding)
{
  const auto g =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  const auto  c_t = g.target_control_curve();
  const auto &c_i = g.stent_graft.control_curve;
  ASSERT_EQ(c_t.size(), c_i.size());
  // Both start at the origin (the proximal landing position) and run along -z
  // through the straight landing zone: identical up to round-off there.
  EXPECT_LT(c_t.get_points()[0].distance(c_i.get_points()[0]), 1e-12);
  EXPECT_LT(c_t.get_points()[1].distance(c_i.get_points()[1]), 1e-9);
  // C_T is resampled on the vessel polyline: its chords in the bends are
  // shorter than the arc, by less than 0.1 % of the 102.5 mm.
  EXPECT_NEAR(c_t.length(), 102.5, 0.1);
  EXPECT_LE(c_t.length(), 102.5 + 1e-9);
}
