// Issue 2, acceptance 3: the consistent tangents of the displacement kernel,
// the follower pressure and the Robin spring agree with central finite
// differences of the assembled residual on a distorted, deformed cell.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/core/solid_system.h>
#include <modules/solver/simulation.h>

#include <iostream>
#include <random>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  using Assembled = test_tools::DenseSystem;

  Assembled
  assemble(SolidSystem<3>                  &s,
           const std::vector<BoundaryLoad> &loads,
           const Vector<double>            &u)
  {
    TrilinosWrappers::MPI::Vector v(s.locally_owned_dofs, MPI_COMM_SELF);
    for (unsigned int i = 0; i < u.size(); ++i)
      v[i] = u[i];
    v.compress(VectorOperation::insert);
    s.set_solution(v);
    AffineConstraints<double> none(s.locally_relevant_dofs);
    none.close();
    std::vector<double> values;
    for (const auto &l : loads)
      values.push_back(l.value(0.5));
    EXPECT_TRUE(s.assemble(loads, values, none, none, true));
    return test_tools::dense_system(s);
  }

  // Largest |K_ij - dR_i/du_j| over the largest |K_ij| of the part that
  // @p loads add to the plain cell (loads = {} checks the cell kernel).
  double
  tangent_error(const std::vector<BoundaryLoad> &loads,
                const bool                       subtract_cell,
                const std::string               &kernel    = "displacement",
                const double                     thickness = 1.2)
  {
    SolidSystem<3>   s(MPI_COMM_SELF, 1);
    Triangulation<3> mesh;
    GridGenerator::subdivided_hyper_rectangle(
      mesh, {1, 1, 1}, Point<3>(), Point<3>(1., 0.8, thickness), true);
    // Distort the cell so no shape-function symmetry hides an error.
    GridTools::transform(
      [](const Point<3> &p) {
        return Point<3>(p[0] + 0.15 * p[1] * p[2],
                        p[1] + 0.1 * p[0] * p[0],
                        p[2] - 0.12 * p[0] * p[1]);
      },
      mesh);
    for (const auto &cell : mesh.active_cell_iterators())
      cell->set_material_id(0); // colorize also sets material ids
    s.create_triangulation(mesh);
    ParameterHandler prm;
    MaterialLawFactory<3>::declare_parameters(prm);
    prm.enter_subsection("neo-Hooke");
    prm.set("c", "1.0");
    prm.set("beta", "0.8");
    prm.leave_subsection();
    Body<3> b;
    b.name   = "cell";
    b.law    = MaterialLawFactory<3>::create("neo-Hooke", prm);
    b.law_ad = MaterialLawFactory<3>::create_ad("neo-Hooke", prm);
    b.kernel = CellKernelFactory<3>::create(kernel);
    s.add_body(std::move(b));
    s.setup();

    std::mt19937 gen(7);
    // Random displacements up to 0.15 (1/8 of the thickness of a thin cell).
    const double amplitude = std::min(0.15, 0.125 * thickness);
    std::uniform_real_distribution<double> dist(-amplitude, amplitude);
    const unsigned int                     n = s.dof_handler.n_dofs();
    Vector<double>                         u(n);
    for (auto &x : u)
      x = dist(gen);

    const auto         full  = assemble(s, loads, u);
    const auto         plain = assemble(s, {}, u);
    FullMatrix<double> K(n, n);
    K = full.K;
    if (subtract_cell)
      K.add(-1., plain.K);

    const double h     = 1e-6;
    double       error = 0.;
    for (unsigned int j = 0; j < n; ++j)
      {
        Vector<double> up(u), um(u);
        up[j] += h, um[j] -= h;
        auto rp = assemble(s, loads, up).R, rm = assemble(s, loads, um).R;
        if (subtract_cell)
          {
            rp.add(-1., assemble(s, {}, up).R);
            rm.add(-1., assemble(s, {}, um).R);
          }
        for (unsigned int i = 0; i < n; ++i)
          error =
            std::max(error, std::abs(K(i, j) - (rp[i] - rm[i]) / (2. * h)));
      }
    return error / K.linfty_norm() *
           n; // linfty_norm is a row sum: back to the entry scale
  }

  BoundaryLoad
  make_load(const std::string &type,
            const std::string &ids,
            const std::string &value,
            const std::string &unit)
  {
    ParameterHandler prm;
    BoundaryLoad::declare_parameters(prm);
    prm.set("Type", type);
    prm.set("Boundary ids", ids);
    prm.set("Value", value);
    prm.set("Unit", unit);
    BoundaryLoad l;
    l.parse_parameters(prm, type);
    return l;
  }
} // namespace

// Central differences with h = 1e-6: truncation ~h^2 |R'''| ~ 1e-12, round-off
// ~1e-16/h ~ 1e-10 relative; 1e-6 leaves margin but catches any wrong term.
TEST(TangentFiniteDifferences, DisplacementKernel)
{
  EXPECT_LT(tangent_error({}, false), 1e-6);
}

TEST(TangentFiniteDifferences, FBarKernel)
{
  EXPECT_LT(tangent_error({}, false, "F-bar"), 1e-6);
}

// EAS: the condensed residual R_u(u, alpha(u)) with alpha solved locally to
// round-off at every assemble; same tolerance as the other kernels.
TEST(TangentFiniteDifferences, EASKernel)
{
  const double error = tangent_error({}, false, "EAS");
  std::cout << "EAS condensed tangent vs central differences: " << error
            << '\n';
  EXPECT_LT(error, 1e-6);
}

// Solid-shell (ANS + 5 EAS modes, condensed) on a thin distorted cell
// (thickness 0.2 along z); same tolerance.
TEST(TangentFiniteDifferences, SolidShellKernel)
{
  const double error = tangent_error({}, false, "solid-shell", 0.2);
  std::cout << "solid-shell condensed tangent vs central differences: " << error
            << '\n';
  EXPECT_LT(error, 1e-6);
}

TEST(TangentFiniteDifferences, FollowerPressure)
{
  // Pressure on two faces (x = 0 and y = ly) so edge couplings are covered.
  EXPECT_LT(
    tangent_error({make_load("follower pressure", "0, 3", "0.4", "MPa")}, true),
    1e-6);
}

TEST(TangentFiniteDifferences, RobinSpring)
{
  EXPECT_LT(tangent_error({make_load("robin spring", "1, 4", "2.0", "MPa/mm")},
                          true),
            1e-6);
}
