// Issue 7: patch test of the solid-shell kernel at finite strain, its
// thickness-direction and degree checks, and its consistent tangent.
//
// Patch: a plate 1 x 1 x 0.1 mm of 4 x 4 x 2 cells (0.25 x 0.25 x 0.05,
// two layers so that nine nodes are interior), the interior vertex lines
// moved in-plane off the grid (every cell a general quadrilateral prism,
// no two alike). The whole boundary follows u = A X (10 % strains); the
// exact solution is homogeneous, F = I + A, with alpha = 0 (the enhanced
// modes integrate to zero on every cell) and the ANS interpolation exact
// (on prismatic cells the covariant components of a constant strain are
// the interpolated ones: G_3 constant, G_1, G_2 independent of r_3).
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/elements/solid_shell_kernel.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  const double     A[3][3]   = {{0.10, 0.05, -0.02},
                                {0.03, -0.08, 0.04},
                                {0.02, 0.06, 0.12}};
  constexpr double thickness = 0.1;

  struct PatchResult
  {
    double max_node_error = 0., max_stress_deviation = 0., stress_scale = 0.;
    double max_stress_error = 0.; // against the Cauchy stress of F = I + A
    std::vector<std::vector<double>> residuals; // Newton |R| per load step
    unsigned int                     n_interior = 0;
  };

  bool
  interior(const Point<3> &X)
  {
    return X[0] > 1e-9 && X[0] < 1. - 1e-9 && X[1] > 1e-9 && X[1] < 1. - 1e-9 &&
           X[2] > 1e-9 && X[2] < thickness - 1e-9;
  }

  // warp = 0: in-plane distortion of whole vertex lines (prismatic cells);
  // warp > 0: in addition the mid-layer vertices move by up to warp x
  // (0.03, 0.02, 0.01) mm, in-plane differently from the faces and in z
  // (cells warped through the thickness; warp = 1 tilts thickness edges by
  // up to 31 deg).
  PatchResult
  run_patch(const std::string &kernel, const double warp)
  {
    std::string u_expr;
    for (unsigned int a = 0; a < 3; ++a)
      u_expr += (a ? "; " : "") + std::string("t*(") + std::to_string(A[a][0]) +
                "*x + " + std::to_string(A[a][1]) + "*y + " +
                std::to_string(A[a][2]) + "*z)";
    const std::string text =
      "set Bodies = plate\nset Stages = load\nset Output interval = 0\n"
      "set Verbose = false\nset Output directory = solid_shell_patch_out\n"
      "subsection Body plate\n set Element technology = " +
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
    sim.mesh_builder = [warp](Triangulation<3> &tria) {
      GridGenerator::subdivided_hyper_rectangle(
        tria, {4, 4, 2}, Point<3>(), Point<3>(1., 1., thickness), true);
      GridTools::transform(
        [warp](const Point<3> &p) {
          const bool in_plane_interior =
            p[0] > 1e-9 && p[0] < 1. - 1e-9 && p[1] > 1e-9 && p[1] < 1. - 1e-9;
          if (!in_plane_interior)
            return p;
          Point<3> q(p[0] + 0.07 * std::sin(11. * p[1] + 3. * p[0]),
                     p[1] + 0.06 * std::cos(7. * p[0] + 5. * p[1]),
                     p[2]);
          if (p[2] > 1e-9 && p[2] < thickness - 1e-9)
            q += warp * Point<3>(0.03 * std::cos(5. * p[1]),
                                 -0.02 * std::sin(3. * p[0]),
                                 0.01 * std::sin(9. * p[0] + 13. * p[1]));
          return q;
        },
        tria);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(0);
    };
    sim.run();

    PatchResult r;
    for (const auto &step : sim.history())
      r.residuals.push_back(step.residual_history);
    const auto &s = sim.system();
    for (const auto &node : s.nodes)
      {
        const Point<3> &X = node.mesh_position;
        if (!interior(X))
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
    Tensor<2, 3> F;
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        F[a][b] = (a == b ? 1. : 0.) + A[a][b];
    const SymmetricTensor<2, 3> exact =
      point_result(*sim.system().body(0).law, F, MaterialPointFields<3>())
        .cauchy_stress;
    SymmetricTensor<2, 3> first;
    bool                  have_first = false;
    test_tools::for_each_point(
      sim.system(), [&](const SymmetricTensor<2, 3> &sigma, const Point<3> &) {
        if (!have_first)
          first = sigma, have_first = true, r.stress_scale = sigma.norm();
        r.max_stress_deviation =
          std::max(r.max_stress_deviation, (sigma - first).norm());
        r.max_stress_error =
          std::max(r.max_stress_error, (sigma - exact).norm() / exact.norm());
      });
    return r;
  }
} // namespace

TEST(SolidShellPatchTest,
     DistortedPrismaticMeshReproducesHomogeneousDeformation)
{
  const auto r = run_patch("solid-shell", 0.);
  std::cout << "solid-shell patch test (in-plane distorted prisms): "
            << r.n_interior
            << " interior nodes, max |u - A X| = " << r.max_node_error
            << " mm, max |sigma - sigma_0| / |sigma_0| = "
            << r.max_stress_deviation / r.stress_scale
            << ", max |sigma - sigma(I + A)| / |sigma(I + A)| = "
            << r.max_stress_error << '\n';
  ASSERT_EQ(r.n_interior, 9u);
  // Newton to a relative residual of 1e-13 on u ~ 0.1 mm: round-off; the
  // issue's bound 1e-10 mm leaves orders of margin. A wrong ANS sampling
  // point, basis or EAS mode with nonzero mean gives errors ~1e-3.
  EXPECT_LT(r.max_node_error, 1e-10);
  // Uniform stress (c = 1 MPa, |sigma| ~ 0.5 MPa), and the right one:
  // point_results() reports sigma of F* = R U* (assumed C), which must be
  // the Cauchy stress of F = I + A here.
  EXPECT_LT(r.max_stress_deviation / r.stress_scale, 1e-9);
  EXPECT_LT(r.max_stress_error, 1e-9);
}

// Cells warped through the thickness: ANS interpolates covariant
// components, so the solid-shell is not exact there (documented limit).
// What must hold: the error vanishes with the warp (consistency), at least
// linearly; the plain Q1 element on the same meshes is exact.
TEST(SolidShellPatchTest, WarpedCellsConvergeWithTheWarp)
{
  std::cout
    << "patch with cells warped through the thickness: max |u - A X| (mm)\n"
       "  warp    displacement   solid-shell\n";
  std::vector<double> errors;
  for (const double warp : {1., 0.5, 0.25})
    {
      const auto ss = run_patch("solid-shell", warp);
      const auto q1 = run_patch("displacement", warp);
      std::cout << std::setw(6) << warp << std::setw(15) << q1.max_node_error
                << std::setw(14) << ss.max_node_error << '\n';
      EXPECT_LT(q1.max_node_error, 1e-10); // the set-up is right
      errors.push_back(ss.max_node_error);
      if (warp == 1.)
        // A thick, well-conditioned finite-strain problem (10 % strains on
        // distorted, warped cells): the condensed AD tangent must give
        // Newton's quadratic rate (2; 1.8 for noise).
        for (unsigned int s = 0; s < ss.residuals.size(); ++s)
          {
            std::cout << "  solid-shell Newton, step " << s + 1 << " |R|:";
            for (const double x : ss.residuals[s])
              std::cout << ' ' << x;
            const double order = test_tools::best_newton_order(ss.residuals[s]);
            std::cout << "   observed order " << order << '\n';
            EXPECT_GT(order, 1.8) << "step " << s + 1;
          }
    }
  // Halving the warp at least halves the error (up to 20 %: 0.6); a
  // kernel inconsistent on warped cells would stall at a finite error.
  EXPECT_LT(errors[1], 0.6 * errors[0]);
  EXPECT_LT(errors[2], 0.6 * errors[1]);
}

// The thickness direction is decided per cell; a cube has none.
TEST(SolidShellKernel, ThickCellIsRejectedWithClearMessage)
{
  std::array<Point<3>, 8> cube, plate;
  for (unsigned int v = 0; v < 8; ++v)
    {
      cube[v]  = Point<3>(v & 1 ? 1. : 0., v & 2 ? 1. : 0., v & 4 ? 1. : 0.);
      plate[v] = Point<3>(v & 1 ? 1. : 0.,
                          v & 2 ? 0.1 : 0.,
                          v & 4 ? 1.2 : 0.); // thin in y
    }
  EXPECT_EQ(solid_shell_thickness_axis(plate), 1u);
  try
    {
      solid_shell_thickness_axis(cube);
      FAIL() << "a cube must be rejected";
    }
  catch (const std::exception &e)
    {
      const std::string what = e.what();
      std::cout << "message for a cube cell:\n" << what << '\n';
      EXPECT_NE(what.find("(0.5 0.5 0.5)"), std::string::npos)
        << "names the cell centre";
      EXPECT_NE(what.find("thin cell"), std::string::npos);
    }
}

TEST(SolidShellKernel, OnlyQ1)
{
  SolidSystem<3>   s(MPI_COMM_SELF, 2);
  Triangulation<3> mesh;
  GridGenerator::subdivided_hyper_rectangle(mesh,
                                            {1, 1, 1},
                                            Point<3>(),
                                            Point<3>(1., 1., 0.1));
  s.create_triangulation(mesh);
  ParameterHandler prm;
  MaterialLawFactory<3>::declare_parameters(prm);
  Body<3> b;
  b.law    = MaterialLawFactory<3>::create("neo-Hooke", prm);
  b.law_ad = MaterialLawFactory<3>::create_ad("neo-Hooke", prm);
  b.kernel = CellKernelFactory<3>::create("solid-shell");
  s.add_body(std::move(b));
  try
    {
      s.setup();
      FAIL() << "degree 2 must be rejected";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("Finite element degree = 1"),
                std::string::npos)
        << e.what();
    }
}

// The kernel works on the stress-free reference configuration X_ref (the
// mesh moved by the reference shift), not on the mesh: after an affine
// change of X_ref (stretch and transverse shear, cells stay parallelepipeds
// so ANS and EAS are exact for homogeneous states), the residual of the
// homogeneous deformation x = (I + A) X_ref equals that of the displacement
// element node by node. Using the mesh vertices instead would change it at
// O(1).
TEST(SolidShellKernel, UsesTheStressFreeReferenceConfiguration)
{
  std::map<std::string, std::vector<double>> residuals;
  for (const std::string kernel : {"displacement", "solid-shell"})
    {
      SolidSystem<3>   s(MPI_COMM_SELF, 1);
      Triangulation<3> mesh;
      GridGenerator::subdivided_hyper_rectangle(mesh,
                                                {3, 2, 1},
                                                Point<3>(),
                                                Point<3>(1., 1., 0.1));
      s.create_triangulation(mesh);
      ParameterHandler prm;
      MaterialLawFactory<3>::declare_parameters(prm);
      prm.enter_subsection("neo-Hooke");
      prm.set("c", "1.0");
      prm.set("beta", "0.8");
      prm.leave_subsection();
      Body<3> b;
      b.law    = MaterialLawFactory<3>::create("neo-Hooke", prm);
      b.law_ad = MaterialLawFactory<3>::create_ad("neo-Hooke", prm);
      b.kernel = CellKernelFactory<3>::create(kernel);
      s.add_body(std::move(b));
      s.setup();
      s.change_reference_configuration(0, [](const Point<3> &X) {
        return Point<3>(1.2 * X[0] + 0.3 * X[2],
                        0.9 * X[1] - 0.2 * X[2],
                        1.1 * X[2]);
      });
      TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, MPI_COMM_SELF);
      for (const auto &node : s.nodes)
        {
          const Point<3> X = s.reference_position(node);
          for (unsigned int a = 0; a < 3; ++a)
            u[node.dofs[a]] = A[a][0] * X[0] + A[a][1] * X[1] + A[a][2] * X[2];
        }
      u.compress(VectorOperation::insert);
      s.set_solution(u);
      AffineConstraints<double> none(s.locally_relevant_dofs);
      none.close();
      ASSERT_TRUE(s.assemble({}, {}, none, none, false));
      for (unsigned int i = 0; i < s.dof_handler.n_dofs(); ++i)
        residuals[kernel].push_back(s.residual[i]);
    }
  double diff = 0., scale = 0.;
  for (unsigned int i = 0; i < residuals["displacement"].size(); ++i)
    {
      diff  = std::max(diff,
                      std::abs(residuals["solid-shell"][i] -
                               residuals["displacement"][i]));
      scale = std::max(scale, std::abs(residuals["displacement"][i]));
    }
  std::cout
    << "changed reference configuration, homogeneous state: max |R_ss - R_Q1| / max |R_Q1| = "
    << diff / scale << '\n';
  // Same stress, same nodal forces up to round-off (1e-16 x a few hundred
  // operations).
  EXPECT_LT(diff / scale, 1e-12);
}

// 'Membrane enhanced modes = false' (thickness mode only, the unused modes
// held at zero by R_alpha = alpha): still passes the patch test exactly.
TEST(SolidShellPatchTest, ThicknessModeOnlyReproducesHomogeneousDeformation)
{
  const auto r = run_patch(
    "solid-shell\n subsection solid-shell\n  set Membrane enhanced modes = false\n end",
    0.);
  std::cout << "solid-shell, thickness EAS mode only: max |u - A X| = "
            << r.max_node_error
            << " mm, max |sigma - sigma(I + A)| / |sigma(I + A)| = "
            << r.max_stress_error << '\n';
  ASSERT_EQ(r.n_interior, 9u);
  EXPECT_LT(r.max_node_error, 1e-10);
  EXPECT_LT(r.max_stress_error, 1e-9);
}
