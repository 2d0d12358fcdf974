// Issue 7: patch test of the EAS kernel on a distorted mesh at finite
// strain. A 3x3x3 block with its 8 interior vertices moved off the grid;
// the boundary follows u = A X (a homogeneous deformation, 10 % strains).
// For a homogeneous body the exact solution is homogeneous, F = I + A, and
// alpha = 0 (the enhanced modes integrate to zero on every cell), so the
// interior nodes must reproduce u = A X and the stress must be uniform.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  const double A[3][3] = {{0.10, 0.05, -0.02},
                          {0.03, -0.08, 0.04},
                          {0.02, 0.06, 0.12}};

  struct PatchResult
  {
    double max_node_error = 0., max_stress_deviation = 0., stress_scale = 0.;
    unsigned int n_interior = 0;
  };

  PatchResult
  run_patch(const std::string &kernel)
  {
    std::string u_expr;
    for (unsigned int a = 0; a < 3; ++a)
      u_expr += (a ? "; " : "") + std::string("t*(") + std::to_string(A[a][0]) +
                "*x + " + std::to_string(A[a][1]) + "*y + " +
                std::to_string(A[a][2]) + "*z)";
    const std::string text =
      "set Bodies = cube\nset Stages = load\nset Output interval = 0\n"
      "set Verbose = false\nset Output directory = eas_patch_out\n"
      "subsection Mesh\n set Type = block\nend\n"
      "subsection Body cube\n set Element technology = " +
      kernel +
      "\n subsection neo-Hooke\n  set c = 1.0\n  set beta = 0.8\n end\nend\n"
      "subsection Dirichlet boundary conditions\n set Prescribed boundary ids = 0, 1, 2, 3, 4, 5\n"
      " set Prescribed displacement = " +
      u_expr +
      "\nend\n"
      "subsection Nonlinear solver\n set Relative residual tolerance = 1e-13\n"
      " set Relative increment tolerance = 1e-13\nend\n"
      "subsection Linear solver\n set Type = direct\nend\n"
      "subsection Stage load\n set Number of steps = 2\nend\n";
    Simulation sim(MPI_COMM_SELF, text, true);
    sim.mesh_builder = [](Triangulation<3> &tria) {
      GridGenerator::subdivided_hyper_rectangle(
        tria, {3, 3, 3}, Point<3>(), Point<3>(1., 1., 1.), true);
      // Move the interior vertices by up to 0.08 (cell size 1/3): every
      // cell becomes a general (non-parallelepiped) hexahedron.
      GridTools::transform(
        [](const Point<3> &p) {
          bool interior = true;
          for (unsigned int d = 0; d < 3; ++d)
            interior = interior && p[d] > 1e-9 && p[d] < 1. - 1e-9;
          if (!interior)
            return p;
          return Point<3>(p[0] + 0.08 * std::sin(11. * p[1] + 3. * p[2]),
                          p[1] + 0.07 * std::cos(7. * p[0] + 5. * p[2]),
                          p[2] - 0.06 * std::sin(9. * p[0] + 13. * p[1]));
        },
        tria);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(0);
    };
    sim.run();

    PatchResult r;
    const auto &s = sim.system();
    for (const auto &node : s.nodes)
      {
        const Point<3> &X        = node.mesh_position;
        bool            interior = true;
        for (unsigned int d = 0; d < 3; ++d)
          interior = interior && X[d] > 1e-9 && X[d] < 1. - 1e-9;
        if (!interior)
          continue;
        ++r.n_interior;
        for (unsigned int a = 0; a < 3; ++a)
          {
            const double exact =
              A[a][0] * X[0] + A[a][1] * X[1] + A[a][2] * X[2];
            r.max_node_error =
              std::max(r.max_node_error,
                       std::abs(s.solution[node.dofs[a]] - exact));
          }
      }
    // Uniform Cauchy stress of F = I + A at every quadrature point.
    SymmetricTensor<2, 3> first;
    bool                  have_first = false;
    test_tools::for_each_point(
      sim.system(), [&](const SymmetricTensor<2, 3> &sigma, const Point<3> &) {
        if (!have_first)
          first = sigma, have_first = true, r.stress_scale = sigma.norm();
        r.max_stress_deviation =
          std::max(r.max_stress_deviation, (sigma - first).norm());
      });
    return r;
  }
} // namespace

TEST(EASPatchTest, DistortedMeshReproducesHomogeneousDeformation)
{
  const auto r = run_patch("EAS");
  std::cout << "EAS patch test: " << r.n_interior
            << " interior nodes, max |u - A X| = " << r.max_node_error
            << " mm, max |sigma - sigma_0| / |sigma_0| = "
            << r.max_stress_deviation / r.stress_scale << '\n';
  ASSERT_EQ(r.n_interior, 8u);
  // Newton converged to a relative residual of 1e-13 on u ~ 0.1 mm with a
  // well-conditioned 3x3x3 system: the nodes are exact to round-off;
  // 1e-10 mm (the bound) leaves three orders of margin.
  EXPECT_LT(r.max_node_error, 1e-10);
  // Same reasoning for the stress (c = 1 MPa, |sigma| ~ 0.5 MPa).
  EXPECT_LT(r.max_stress_deviation / r.stress_scale, 1e-9);
}
