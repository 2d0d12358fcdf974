// Issue 3: material fields chosen per body in the parameters are computed at
// set-up at every quadrature point and written to the output.
#include <modules/core/output_writer.h>
#include <modules/solver/simulation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace dealii;
using namespace evar;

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
  SolidSystem<3> &s = sim.system();
  FEValues<3>     fe_values(s.reference_mapping(), s.fe, s.quadrature, update_quadrature_points);
  unsigned int    checked = 0, blended = 0;
  for (const auto &cell : s.dof_handler.active_cell_iterators())
    {
      fe_values.reinit(cell);
      const auto states = s.quadrature_point_states.get_data(cell);
      for (unsigned int q = 0; q < states.size(); ++q)
        {
          const Point<3> X = fe_values.quadrature_point(q);
          const auto &   f = states[q]->fields;
          // By hand: d = 2 x distance to the line x = y = 1; lambda of (E19) with d_AA = 1.
          const double d  = 2. * std::hypot(X[0] - 1., X[1] - 1.);
          const double d0 = 1.2, d1 = 1.5;
          const double lambda =
            d < d0 ? 0. : (d > d1 ? 1. : 0.5 * (1. - std::cos(M_PI * (d - d0) / (d1 - d0))));
          EXPECT_NEAR(f.vessel_diameter, d, 1e-12);
          EXPECT_NEAR(f.blend_weight, lambda, 1e-12);
          ASSERT_EQ(f.fibre_directions.size(), 2u);
          const Tensor<1, 3> e_r({(X[0] - 1.) / (d / 2), (X[1] - 1.) / (d / 2), 0.});
          for (const auto &a : f.fibre_directions)
            {
              EXPECT_NEAR(a.norm(), 1., 1e-12);
              EXPECT_NEAR(a * e_r, 0., 1e-12);                 // tangent to the wall
              EXPECT_NEAR(std::abs(a[2]), std::sin(M_PI / 6), 1e-12); // +-30 deg from circumferential
            }
          ++checked;
          blended += (lambda > 0. && lambda < 1.);
        }
    }
  EXPECT_EQ(checked, s.triangulation.n_active_cells() * 8);
  EXPECT_GT(blended, 0u); // the ramp itself was sampled, not only 0 and 1

  OutputWriter writer("fields_out");
  const std::string pvtu = writer.write(s, 0.);
  std::ifstream     in("fields_out/" + pvtu);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(content.find("blend_weight"), std::string::npos);
  EXPECT_NE(content.find("fibre_1_x"), std::string::npos);
}
