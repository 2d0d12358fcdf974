// The demo and paper presets reproduce the METHOD section 5 reference case:
// every number is measured on the generated mesh (modules/mesh_statistics.h).
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>
#include <modules/core/geometry_ids.h>

#include <set>

#include "mesh_test_utilities.h"

using namespace evar;

namespace
{
  const mesh_testing::MeasuredModel &
  measured(const std::string &name)
  {
    static std::map<std::string, mesh_testing::MeasuredModel> cache;
    if (!cache.count(name))
      cache[name] = mesh_testing::build_and_measure(mesh_testing::preset(name));
    return cache.at(name);
  }
} // namespace

class MeshPresetTest : public ::testing::TestWithParam<std::string>
{};

TEST_P(MeshPresetTest, VesselMatchesReferenceCase)
{
  const auto &s = measured(GetParam()).stats;
  // Angles: the lumen centroids of straight segments lie on the centreline up
  // to round-off; 1 deg is the required accuracy of the reference case.
  EXPECT_NEAR(s.get("neck_angle_deg"), 60., 1.);
  EXPECT_NEAR(s.get("iliac_angle_deg"), 15., 1.);
  // Lumen nodes lie on the circle; 0.2 mm is the required accuracy.
  EXPECT_NEAR(s.get("lumen_diameter_neck_mm"), 22.5, 0.2);
  EXPECT_NEAR(s.get("lumen_diameter_iliac_mm"), 22.5, 0.2);
  // The sac lumen stays wider than the SG at 30 % oversizing (29.25 mm, the
  // end of the continuation; the nominal 25 mm SG is the 10 % oversized one)
  // and narrows monotonically to the sac value, so its minimum is the 30 mm
  // 'Sac lumen diameter' (nodes on the circle: 0.2 mm as above).
  EXPECT_GT(s.get("lumen_diameter_sac_min_mm"), 1.3 * 22.5);
  EXPECT_NEAR(s.get("lumen_diameter_sac_min_mm"), 30., 0.2);
  // Extremes are nodes (circumferential elements a multiple of 4); 0.5 mm
  // required.
  EXPECT_NEAR(s.get("outer_diameter_max_mm"), 48., 0.5);
  // Node-to-faceted-surface distance: the facet sag of the coarse demo mesh
  // on the outer side of the neck bend costs up to ~0.045 mm; 0.05 required.
  EXPECT_NEAR(s.get("wall_thickness_mm"), 1.5, 0.05);
  EXPECT_NEAR(s.get("wall_thickness_min_mm"), 1.5, 0.05);
  EXPECT_NEAR(s.get("wall_thickness_max_mm"), 1.5, 0.05);
  // The thick side of the ILT is a radial node line in the frame; 0.5 mm
  // required.
  EXPECT_NEAR(s.get("ilt_thickness_max_mm"), 12., 0.5);
  // Spot radius sized with 4^3 Gauss points per cell, measured with 6^3: the
  // difference is the quadrature error of an indicator function, about 1 %
  // of the fraction; 10 % of the fraction is the required accuracy.
  EXPECT_NEAR(s.get("calc_volume_fraction"), 0.05, 0.005);
}

TEST_P(MeshPresetTest, StentGraftMatchesReferenceCase)
{
  const auto &s = measured(GetParam()).stats;
  // Graft luminal nodes are placed on the 12.5 mm circle and rings span
  // exactly the length: only round-off (1e-9 mm).
  EXPECT_NEAR(s.get("graft_diameter_mm"), 25., 1e-9);
  EXPECT_NEAR(s.get("graft_length_mm"), 102.5, 1e-9);
  // Counts are exact.
  EXPECT_EQ(s.get("stent_limbs"), 5.);
  EXPECT_EQ(s.get("stent_periods_per_limb"), 10.);
  EXPECT_EQ(s.get("stent_periods_per_limb_max"), 10.);
  // Radial wire size = volume / mean radial face area; the interior nodes are
  // offset radially, not along the facet normal (cos(pi/n) > 0.998): 1.5 %.
  EXPECT_NEAR(s.get("stent_wire_mm"), 0.33, 0.005);
  // Width = radial area / wire length (from the lateral area); chords at the
  // sharp crests shorten the edges: 5 % of the width.
  EXPECT_NEAR(s.get("stent_wire_width_mm"), 0.33, 0.0165);
  // Required mesh quality.
  EXPECT_GT(s.get("min_scaled_jacobian"), 0.2);
  // Stent exterior nodes lie on the planar graft facets: round-off only; 1e-6
  // required.
  EXPECT_LE(s.get("tie_gap_max_mm"), 1e-6);
}

TEST_P(MeshPresetTest, EveryFaceHasItsId)
{
  const auto      &geo = measured(GetParam()).geometry;
  Triangulation<3> tria;
  geo.create_triangulation(tria);
  std::map<types::material_id, std::set<types::boundary_id>> ids;
  unsigned int wall_ilt_interfaces = 0;
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      {
        if (cell->face(f)->at_boundary())
          ids[cell->material_id()].insert(cell->face(f)->boundary_id());
        else if (cell->material_id() != cell->neighbor(f)->material_id())
          {
            // The only bodies that touch are wall and ILT (stent and graft are
            // separate pieces).
            const std::set<types::material_id> pair = {
              cell->material_id(), cell->neighbor(f)->material_id()};
            EXPECT_EQ(pair,
                      (std::set<types::material_id>{BodyIds::wall,
                                                    BodyIds::ilt}));
            ++wall_ilt_interfaces;
          }
      }
  using namespace BoundaryIds;
  EXPECT_EQ(ids[BodyIds::wall],
            (std::set<types::boundary_id>{lumen, abluminal, inlet, outlet}));
  // The ILT has no boundary but the lumen: its abluminal side is shared with
  // the wall.
  EXPECT_EQ(ids[BodyIds::ilt], (std::set<types::boundary_id>{lumen}));
  EXPECT_GT(wall_ilt_interfaces, 0u);
  EXPECT_EQ(ids[BodyIds::stent],
            (std::set<types::boundary_id>{stent_exterior,
                                          stent_interior,
                                          stent_lateral}));
  std::set<types::boundary_id> graft = {graft_luminal, graft_outer, graft_end};
  for (unsigned int k = 0; k < 5; ++k)
    graft.insert(graft_outer_limb(k));
  EXPECT_EQ(ids[BodyIds::graft], graft);

  // Stent and graft share no vertex.
  std::vector<int> owner(tria.n_vertices(), -1);
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int v : cell->vertex_indices())
      {
        int &o = owner[cell->vertex_index(v)];
        if (o >= 0 && (o == int(BodyIds::stent) || o == int(BodyIds::graft)))
          EXPECT_EQ(o, int(cell->material_id()));
        o = cell->material_id();
      }
}

TEST_P(MeshPresetTest, LimbRegionsCoverTheLimbs)
{
  // Graft outer faces with id graft_outer_limb(k) lie within limb k's axial
  // extent.
  const auto      &geo = measured(GetParam()).geometry;
  Triangulation<3> tria;
  geo.create_triangulation(tria);
  const auto         &limbs = geo.stent_graft.limbs;
  std::vector<double> area(limbs.size(), 0.);
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        {
          const auto id = cell->face(f)->boundary_id();
          if (id >= BoundaryIds::graft_outer_limb_first &&
              id < BoundaryIds::graft_outer_limb_first + limbs.size())
            {
              const unsigned int k = id - BoundaryIds::graft_outer_limb_first;
              const double       z = cell->face(f)->center()[2];
              EXPECT_GE(z, limbs[k].z_min);
              EXPECT_LE(z, limbs[k].z_max);
              area[k] += cell->face(f)->measure();
            }
        }
  for (unsigned int k = 0; k < limbs.size(); ++k)
    // Outer circumference x limb height, up to one graft ring (0.5-2.5 mm) at
    // each limb edge and the polygon's area deficit: 20 %.
    EXPECT_NEAR(area[k], M_PI * 25.2 * 16., 0.2 * M_PI * 25.2 * 16.)
      << "limb " << k;
  // Most proximal limb first (C_I runs from z = 0 to z = -L).
  EXPECT_GT(limbs.front().z_max, limbs.back().z_max);
}

INSTANTIATE_TEST_SUITE_P(Presets,
                         MeshPresetTest,
                         ::testing::Values("demo", "paper"));

TEST(MeshPresets, DemoIsCoarse)
{
  const auto  &s     = measured("demo").stats;
  const double total = s.get("dofs_stent") + s.get("dofs_graft") +
                       s.get("dofs_wall") + s.get("dofs_ilt");
  EXPECT_LE(total, 60000.);
}

TEST(MeshPresets, PaperDofsMatchPublishedCounts)
{
  // METHOD 5 published DOFs; the structured meshes here differ in element
  // type (e.g. ILT hexes instead of tets), so within 25 % is required.
  const auto &s = measured("paper").stats;
  EXPECT_NEAR(s.get("dofs_stent"), 29700., 0.25 * 29700.);
  EXPECT_NEAR(s.get("dofs_graft"), 98784., 0.25 * 98784.);
  EXPECT_NEAR(s.get("dofs_wall"), 39312., 0.25 * 39312.);
  EXPECT_NEAR(s.get("dofs_ilt"), 17676., 0.25 * 17676.);
}
