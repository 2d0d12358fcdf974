// Issue 14: the analytic residual, condensed tangent and local Jacobian of
// the enhanced parameters of the solid-shell and the EAS kernels, and the
// analytic F-bar tangent ('Tangent = analytic', the default) against the
// Sacado reference of the same kernel ('Tangent = AD': AD of the residual
// over the 24 dofs and the 5 or 9 modes)
// on thin cells with a MULF prestress (F_p != I), at a large non-affine
// deformation; the solid-shell with and without its membrane modes. The two
// paths share only the geometry and the law's stress: the strain operator,
// the geometric part, the material tangent (the law's own against AD of its
// stress) and the condensation are computed independently.
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <iostream>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  using Assembled = test_tools::DenseSystem;

  // u = a (x^2 y, y z, z^2 x) + rotation-like shear: non-affine, through the
  // thickness too.
  void
  set_displacement(SolidSystem<3> &s, const double a)
  {
    TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, MPI_COMM_SELF);
    for (const auto &node : s.nodes)
      {
        const Point<3> X    = s.reference_position(node);
        const double   v[3] = {a * (X[0] * X[0] * X[1] - 0.5 * X[2]),
                               a * (X[1] * X[2] + 0.3 * X[0] * X[0]),
                               a * (X[2] * X[2] * X[0] + 0.4 * X[0] * X[1])};
        for (unsigned int d = 0; d < 3; ++d)
          u[node.dofs[d]] = v[d];
      }
    u.compress(VectorOperation::insert);
    s.set_solution(u);
  }

  Assembled
  assemble(const std::string &technology,
           const std::string &tangent,
           const bool         membrane_modes)
  {
    const std::string text =
      "set Bodies = sheet\nset Stages = none\nset Verbose = false\n"
      "set Output directory = analytic_kernel_tangents_out\n"
      "subsection Mesh\n set Type = block\n set Block size = 3, 2, 0.25\n"
      " set Block cells = 3, 2, 1\nend\n"
      "subsection Body sheet\n set Element technology = " +
      technology +
      "\n"
      " subsection neo-Hooke\n  set c = 2.5\n  set beta = 1.5\n end\n"
      " subsection solid-shell\n  set Tangent = " +
      tangent + "\n  set Membrane enhanced modes = " +
      (membrane_modes ? "true" : "false") +
      "\n end\n subsection EAS\n  set Tangent = " + tangent +
      "\n end\n subsection F-bar\n  set Tangent = " + tangent + "\n end\nend\n";
    Simulation sim(MPI_COMM_SELF, text, true);
    sim.setup();
    SolidSystem<3> &s = sim.system();
    // Distort the cells in plane and warp them through the thickness.
    // (Done on the reference by a prestress: fold a first deformation into
    // F_p, then deform again.)
    set_displacement(s, 0.02);
    s.fold_prestress({types::material_id(0)});
    EXPECT_EQ(s.max_displacement(), 0.); // folded: F_p != I from here on
    set_displacement(s, -0.03);

    AffineConstraints<double> none(s.locally_relevant_dofs);
    none.close();
    EXPECT_TRUE(s.assemble({}, {}, none, none, true));
    return test_tools::dense_system(s);
  }

  void
  compare(const std::string &technology, const bool membrane_modes)
  {
    const Assembled analytic = assemble(technology, "analytic", membrane_modes);
    const Assembled ad       = assemble(technology, "AD", membrane_modes);
    double          k_max = 0., k_err = 0., r_max = 0., r_err = 0.;
    for (unsigned int i = 0; i < ad.R.size(); ++i)
      {
        r_max = std::max(r_max, std::abs(ad.R[i]));
        r_err = std::max(r_err, std::abs(analytic.R[i] - ad.R[i]));
        for (unsigned int j = 0; j < ad.R.size(); ++j)
          {
            k_max = std::max(k_max, std::abs(ad.K(i, j)));
            k_err = std::max(k_err, std::abs(analytic.K(i, j) - ad.K(i, j)));
          }
      }
    std::cout << technology << ", membrane modes " << membrane_modes
              << ": max |R| " << r_max << " N, analytic - AD " << r_err
              << "; max |K| " << k_max << " N/mm, analytic - AD " << k_err
              << '\n';
    // The state is far from equilibrium (a residual of order the stiffness
    // times the displacement), so both are far from zero.
    EXPECT_GT(r_max, 1e-3 * k_max * 0.03);
    EXPECT_LT(r_err, 1e-11 * r_max);
    EXPECT_LT(k_err, 1e-10 * k_max);
  }
} // namespace

TEST(AnalyticKernelTangents, SolidShellEqualsSacadoWithMembraneModes)
{
  compare("solid-shell", true);
}

TEST(AnalyticKernelTangents, SolidShellEqualsSacadoWithThicknessModeOnly)
{
  compare("solid-shell", false);
}

TEST(AnalyticKernelTangents, EASEqualsSacado)
{
  compare("EAS", true);
}

TEST(AnalyticKernelTangents, FBarEqualsSacado)
{
  compare("F-bar", true);
}
