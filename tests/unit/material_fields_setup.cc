// Issue 3: material fields chosen per body in the parameters are computed at
// set-up at every quadrature point and written to the output.
#include <gtest/gtest.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/output_writer.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>

using namespace dealii;
using namespace evar;

namespace
{
  /** f(cell, X, fields) at every quadrature point of every (locally owned)
   * cell, X in the reference configuration. */
  void
  for_each_quadrature_point(
    SolidSystem<3>                                            &s,
    const std::function<void(const DoFHandler<3>::active_cell_iterator &,
                             const Point<3> &,
                             const MaterialPointFields<3> &)> &f)
  {
    FEValues<3> fe_values(s.reference_mapping(),
                          s.fe,
                          s.quadrature,
                          update_quadrature_points);
    for (const auto &cell : s.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          const auto states = s.quadrature_point_states.get_data(cell);
          for (unsigned int q = 0; q < states.size(); ++q)
            f(cell, fe_values.quadrature_point(q), states[q]->fields);
        }
  }
} // namespace

TEST(MaterialFieldsSetup, CentrelineProviderFillsEveryQuadraturePoint)
{
  {
    std::ofstream c("fields_centreline.csv");
    for (int k = -2; k <= 6; ++k)
      c << "1, 1, " << k << '\n';
  }
  const std::string text =
    "set Bodies = wall\nset Stages = none\nset Verbose = false\nset Output directory = fields_out\n"
    "subsection Mesh\n set Type = block\n set Block size = 2, 2, 4\n set Block cells = 4, 4, 2\nend\n"
    "subsection Body wall\n set Field providers = centreline\n"
    " subsection Field provider centreline\n  set Centreline file = fields_centreline.csv\n"
    "  set Healthy diameter = 1.0\n  set Fibre angle = 30\n end\nend\n";
  Simulation sim(MPI_COMM_SELF, text, true);
  sim.setup();
  SolidSystem<3> &s       = sim.system();
  unsigned int    checked = 0, blended = 0;
  for_each_quadrature_point(
    s, [&](const auto &, const Point<3> &X, const MaterialPointFields<3> &f) {
      // By hand: d = 2 x distance to the line x = y = 1; lambda of (E19) with
      // d_AA = 1.
      const double d  = 2. * std::hypot(X[0] - 1., X[1] - 1.);
      const double d0 = 1.2, d1 = 1.5;
      const double lambda =
        d < d0 ?
          0. :
          (d > d1 ? 1. : 0.5 * (1. - std::cos(M_PI * (d - d0) / (d1 - d0))));
      EXPECT_NEAR(f.vessel_diameter, d, 1e-12);
      EXPECT_NEAR(f.blend_weight, lambda, 1e-12);
      ASSERT_EQ(f.fibre_directions.size(), 2u);
      const Tensor<1, 3> e_r(
        {(X[0] - 1.) / (d / 2), (X[1] - 1.) / (d / 2), 0.});
      for (const auto &a : f.fibre_directions)
        {
          EXPECT_NEAR(a.norm(), 1., 1e-12);
          EXPECT_NEAR(a * e_r, 0., 1e-12); // tangent to the wall
          EXPECT_NEAR(std::abs(a[2]),
                      std::sin(M_PI / 6),
                      1e-12); // +-30 deg from circumferential
        }
      ++checked;
      blended += (lambda > 0. && lambda < 1.);
    });
  EXPECT_EQ(checked, s.triangulation.n_active_cells() * 8);
  EXPECT_GT(blended, 0u); // the ramp itself was sampled, not only 0 and 1

  OutputWriter      writer("fields_out");
  const std::string pvtu = writer.write(s, 0.);
  std::ifstream     in("fields_out/" + pvtu);
  const std::string content((std::istreambuf_iterator<char>(in)),
                            std::istreambuf_iterator<char>());
  EXPECT_NE(content.find("blend_weight"), std::string::npos);
  EXPECT_NE(content.find("fibre_1_x"), std::string::npos);
}

// Issue 12 item 8: the synthetic AAA's own fields reach the laws through the
// 'EVAR model' provider: diameter blend (E19) from the model's outer
// diameter, ILT depth (E20) from its ILT geometry, Hounsfield (E21) from its
// spots. Checked against the mesh the generator built (vertices on the lumen
// lie at depth 0, ILT-wall interface vertices at depth 1, inner ILT layer
// vertices at 1/2) and against the model's own functions at the quadrature
// points.
TEST(MaterialFieldsSetup, EvarModelProviderWiresTheSyntheticFields)
{
  const std::string text =
    "set Bodies = wall, ilt\nset Stages = none\nset Verbose = false\nset Output directory = fields_evar\n"
    "subsection Mesh\n set Type = EVAR model\nend\n"
    "subsection Geometry\n set Vessel source = synthetic\n set Stent-graft = false\nend\n"
    "subsection Synthetic AAA\n set Axial element size = 5\n set Circumferential elements = 16\n"
    " set Wall layers = 1\n set ILT layers = 2\nend\n"
    "subsection Body wall\n set Material id = 1\n set Field providers = EVAR model\nend\n"
    "subsection Body ilt\n set Material id = 2\n set Field providers = EVAR model\nend\n";
  Simulation sim(MPI_COMM_SELF, text, true);
  sim.setup();
  SolidSystem<3> &s   = sim.system();
  const auto      geo = sim.model_geometry();
  ASSERT_TRUE(geo);
  const VesselGeometry &v = geo->vessel;
  ASSERT_TRUE(v.ilt_relative_depth);

  // Depth at the ILT vertices against the generator's layer fractions.
  std::map<unsigned int, std::set<double>>
                         expected; // vertex index -> depth(s) assigned
  std::set<unsigned int> wall_vertices;
  for (const auto &cell : s.triangulation.active_cell_iterators())
    if (cell->material_id() == BodyIds::wall)
      for (const auto k : cell->vertex_indices())
        wall_vertices.insert(cell->vertex_index(k));
  unsigned int n_lumen = 0, n_interface = 0;
  for (const auto &cell : s.triangulation.active_cell_iterators())
    if (cell->material_id() == BodyIds::ilt)
      for (const auto f : cell->face_indices())
        {
          // The lumen face of an inner-layer ILT cell: depth 0. Its
          // opposite face: 1/2. A face shared with a wall cell: 1. (The
          // axial end faces of the ILT, the small step at its two end rings,
          // are lumen faces too: they touch the wall and are left out.)
          bool lumen = cell->face(f)->at_boundary() &&
                       cell->face(f)->boundary_id() == BoundaryIds::lumen;
          for (const auto k : cell->face(f)->vertex_indices())
            if (lumen && wall_vertices.count(cell->face(f)->vertex_index(k)))
              lumen = false;
          const bool to_wall =
            !cell->face(f)->at_boundary() &&
            cell->neighbor(f)->material_id() == BodyIds::wall;
          if (lumen || to_wall)
            for (const auto k : cell->face(f)->vertex_indices())
              expected[cell->face(f)->vertex_index(k)].insert(lumen ? 0. : 1.);
          if (lumen)
            {
              ++n_lumen;
              const auto opp = cell->face(f ^ 1);
              for (const auto k : opp->vertex_indices())
                expected[opp->vertex_index(k)].insert(0.5);
            }
          n_interface += to_wall;
        }
  ASSERT_GT(n_lumen, 0u);
  ASSERT_GT(n_interface, 0u);
  // A vertex given two depths lies on the axial end face of an ILT end ring
  // (the face-based guess above is ambiguous there): left out.
  double       err     = 0.;
  unsigned int checked = 0;
  for (const auto &e : expected)
    if (e.second.size() == 1)
      {
        const Point<3> &X = s.triangulation.get_vertices()[e.first];
        err               = std::max(err,
                       std::abs(v.ilt_relative_depth->value(X) -
                                *e.second.begin()));
        ++checked;
      }
  EXPECT_GT(checked, 100u);
  EXPECT_LT(err, 1e-9) << "ILT depth at the generator's vertices";

  // At the quadrature points: the model's functions, and the blend weight
  // 0 in the neck and 1 in the sac (outer diameter 48 mm against d_AA =
  // 25.5 mm, d1 = 1.5 d_AA = 38.25 mm).
  unsigned int in_neck = 0, in_sac = 0, calcified = 0;
  double       depth_min = 1., depth_max = 0.;
  for_each_quadrature_point(
    s,
    [&](const auto &cell, const Point<3> &X, const MaterialPointFields<3> &f) {
      EXPECT_EQ(f.hounsfield, v.hounsfield->value(X));
      EXPECT_EQ(f.ilt_relative_depth, v.ilt_relative_depth->value(X));
      ASSERT_EQ(f.fibre_directions.size(), 2u);
      calcified += f.hounsfield >= 130.;
      if (cell->material_id() == BodyIds::ilt)
        {
          depth_min = std::min(depth_min, f.ilt_relative_depth);
          depth_max = std::max(depth_max, f.ilt_relative_depth);
        }
      const double s_arc = v.centreline.polyline().project(X).arc_length;
      if (v.regions.proximal_landing.contains(s_arc))
        {
          EXPECT_EQ(f.blend_weight, 0.) << "neck, s = " << s_arc;
          EXPECT_NEAR(f.vessel_diameter, 25.5, 1e-9);
          ++in_neck;
        }
      // The first 10 mm of the straight sac lie on the outer-diameter plateau.
      const auto &sac = v.regions.sac_straight;
      if (s_arc >= sac.begin && s_arc <= sac.begin + 10. &&
          cell->material_id() == BodyIds::wall)
        {
          EXPECT_EQ(f.blend_weight, 1.) << "sac, s = " << s_arc;
          ++in_sac;
        }
    });
  EXPECT_GT(in_neck, 0u);
  EXPECT_GT(in_sac, 0u);
  EXPECT_GT(calcified, 0u) << "no quadrature point in a calcification spot";
  // Gauss points of the two ILT layers sample the depth from near 0 to near 1.
  EXPECT_LT(depth_min, 0.15);
  EXPECT_GT(depth_max, 0.85);
}
