// Verification (issue 2, acceptance 2-4): finite-strain inflation of a thick
// cylinder (plane strain, compressible neo-Hooke (E15)) by a follower
// pressure on the lumen, against a 1D radial boundary value problem solved
// here by shooting with RK4; Newton's quadratic rate; 1 vs N ranks.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double A = 10., B = 15., c = 0.05, beta = 2.0, p = 0.03;

  // First Piola stresses of (E15) in principal stretches (lambda_z = 1).
  struct Radial
  {
    static double
    Jm(double lr, double lt)
    {
      return std::pow(lr * lt, -2. * beta);
    }
    static double
    Pr(double lr, double lt)
    {
      return 2. * c * (lr - Jm(lr, lt) / lr);
    }
    static double
    Pt(double lr, double lt)
    {
      return 2. * c * (lt - Jm(lr, lt) / lt);
    }
    static double
    dPr_dlr(double lr, double lt)
    {
      return 2. * c * (1. + (1. + 2. * beta) * Jm(lr, lt) / (lr * lr));
    }
    static double
    dPr_dlt(double lr, double lt)
    {
      return 4. * c * beta * Jm(lr, lt) / (lr * lt);
    }
  };

  // r'' from dP_r/dR + (P_r - P_t)/R = 0.
  std::array<double, 2>
  rhs(const double R, const std::array<double, 2> &y)
  {
    const double lr = y[1], lt = y[0] / R;
    const double r2 = ((Radial::Pt(lr, lt) - Radial::Pr(lr, lt)) / R -
                       Radial::dPr_dlt(lr, lt) * (y[1] / R - y[0] / (R * R))) /
                      Radial::dPr_dlr(lr, lt);
    return {y[1], r2};
  }

  // Integrate from A with r(A) = a and the follower-pressure traction
  // condition P_r(A) = -p r(A)/A; return P_r(B).
  double
  shoot(const double a, const unsigned int n, double *lr_at_A = nullptr)
  {
    const double lt = a / A;
    double       lr = 1.;
    for (int k = 0; k < 50; ++k)
      lr -= (Radial::Pr(lr, lt) + p * a / A) / Radial::dPr_dlr(lr, lt);
    if (lr_at_A)
      *lr_at_A = lr;
    std::array<double, 2> y = {a, lr};
    const double          h = (B - A) / n;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double R  = A + i * h;
        auto         k1 = rhs(R, y);
        auto k2 = rhs(R + h / 2, {y[0] + h / 2 * k1[0], y[1] + h / 2 * k1[1]});
        auto k3 = rhs(R + h / 2, {y[0] + h / 2 * k2[0], y[1] + h / 2 * k2[1]});
        auto k4 = rhs(R + h, {y[0] + h * k3[0], y[1] + h * k3[1]});
        for (unsigned int j = 0; j < 2; ++j)
          y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
      }
    return Radial::Pr(y[1], y[0] / B);
  }

  // Inner radius r(A) of the reference solution (secant on the shooting
  // residual).
  double
  reference_inner_radius(const unsigned int n)
  {
    double a0 = 1.1 * A, a1 = 1.3 * A, f0 = shoot(a0, n), f1 = shoot(a1, n);
    for (int k = 0; k < 60 && std::abs(f1) > 1e-15; ++k)
      {
        const double a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
        a0 = a1, f0 = f1, a1 = a2, f1 = shoot(a1, n);
      }
    return a1;
  }

  std::string
  case_text(const unsigned int nr,
            const unsigned int nt,
            const std::string &solver,
            const std::string &nonlinear_solver = "")
  {
    return "set Bodies = tube\nset Loads = lumen\nset Stages = inflate\n"
           "set Output interval = 0\nset Verbose = false\nset Output directory = cylinder_inflation_out\n"
           "subsection Mesh\n set Type = quarter cylinder\n set Inner radius = 10\n"
           " set Outer radius = 15\n set Length = 1\n set Radial cells = " +
           std::to_string(nr) +
           "\n set Circumferential cells = " + std::to_string(nt) +
           "\n set Axial cells = 1\nend\n"
           "subsection Body tube\n set Material law = neo-Hooke\n subsection neo-Hooke\n"
           "  set c = 0.05\n  set beta = 2.0\n end\nend\n"
           "subsection Load lumen\n set Type = follower pressure\n set Boundary ids = 0\n"
           " set Value = 0.03*t\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 2: x, 3: y, 4: z, 5: z\nend\n"
           "subsection Linear solver\n set Type = " +
           solver +
           "\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Relative increment tolerance = 1e-12\n set Absolute residual tolerance = 1e-13\n" +
           nonlinear_solver +
           "\nend\n"
           "subsection Stage inflate\n set End time = 1\n set Number of steps = 4\nend\n";
  }

  // Mean current radius of the nodes on the lumen.
  double
  fe_inner_radius(SolidSystem<3> &s)
  {
    double sum = 0., count = 0.;
    for (const auto &n : s.nodes)
      if (n.owned &&
          std::abs(n.mesh_position.norm_square() -
                   n.mesh_position[2] * n.mesh_position[2] - A * A) < 1e-8)
        {
          const Point<3> x = s.current_position(n);
          sum += std::hypot(x[0], x[1]);
          count += 1.;
        }
    return Utilities::MPI::sum(sum, s.mpi_communicator) /
           Utilities::MPI::sum(count, s.mpi_communicator);
  }
} // namespace

TEST(CylinderInflation, ReferenceSolutionIsConverged)
{
  // The RK4 reference must be far more accurate than the FE error checked
  // below.
  const double a1 = reference_inner_radius(2000),
               a2 = reference_inner_radius(4000);
  EXPECT_LT(std::abs(a1 - a2) / (a2 - A), 1e-10);
  EXPECT_GT(a2 / A, 1.2) << "the case must stretch the lumen by at least 20 %";
}

TEST(CylinderInflation, ConvergesToRadialSolution)
{
  const double        r_ref = reference_inner_radius(4000);
  const double        u_ref = r_ref - A;
  std::vector<double> errors;
  const std::vector<std::array<unsigned int, 2>> meshes = {{{2, 4}},
                                                           {{4, 8}},
                                                           {{8, 16}},
                                                           {{16, 32}}};
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  if (root)
    std::cout
      << "cells(r x theta)  dofs  u_r(A) FE  u_r(A) ref  rel. error  rate\n";
  std::vector<double> last_residuals;
  for (const auto &m : meshes)
    {
      Simulation sim(MPI_COMM_WORLD, case_text(m[0], m[1], "direct"), true);
      sim.run();
      const double u_fe = fe_inner_radius(sim.system()) - A;
      errors.push_back(std::abs(u_fe - u_ref) / u_ref);
      if (root)
        std::cout << std::setw(4) << m[0] << " x " << std::setw(3) << m[1]
                  << std::setw(8) << sim.system().dof_handler.n_dofs()
                  << std::setw(12) << u_fe << std::setw(12) << u_ref
                  << std::setw(12) << errors.back() << std::setw(8)
                  << (errors.size() > 1 ?
                        std::log2(errors[errors.size() - 2] / errors.back()) :
                        0.)
                  << '\n';
      last_residuals = sim.history().back().residual_history;
    }
  // 0.5 % on the finest mesh (issue 2, acceptance 2).
  EXPECT_LT(errors.back(), 5e-3);
  // Q1 with the lumen as a polygon: second order in h; 1.8 leaves room for
  // the pre-asymptotic coarse meshes.
  for (unsigned int k = 1; k < errors.size(); ++k)
    EXPECT_GT(std::log2(errors[k - 1] / errors[k]), 1.8) << "refinement " << k;

  if (root)
    {
      std::cout << "Newton residuals of the last step (finest mesh):";
      for (const double r : last_residuals)
        std::cout << ' ' << r;
      std::cout << "\nbest observed order: "
                << test_tools::best_newton_order(last_residuals) << '\n';
    }
  // Exact tangent + direct solver: quadratic (order 2; 1.8 for noise).
  EXPECT_GT(test_tools::best_newton_order(last_residuals), 1.8);
}

TEST(CylinderInflation, SameFieldOnOneAndManyRanks)
{
  // Every rank also solves the case alone (MPI_COMM_SELF); the distributed
  // field must match node by node. AMG-GMRES with tight tolerances: the
  // iterative solver is the one whose rank dependence matters.
  Simulation parallel(MPI_COMM_WORLD, case_text(6, 12, "AMG-GMRES"), true);
  parallel.run();
  Simulation serial(MPI_COMM_SELF, case_text(6, 12, "AMG-GMRES"), true);
  serial.run();
  const double diff = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "ranks: " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << "  max |u_N - u_1| / max |u_1| = " << diff << '\n';
  // Both converged to |R| <= 1e-12 |R|_ref with GMRES at 1e-10: fields agree
  // far below the 1e-8 the issue asks for.
  EXPECT_LT(diff, 1e-8);
}

// 'Correction estimate' (issue 14): a step whose residual has converged is
// accepted without the solve that would only confirm the increment test.
// The same steps with one Newton iteration fewer each, and the same field
// (both to the 1e-12 tolerances of the case).
TEST(CylinderInflation, CorrectionEstimateSavesTheConfirmingSolve)
{
  Simulation with(MPI_COMM_WORLD,
                  case_text(4, 8, "direct", " set Correction estimate = true"),
                  true);
  with.run();
  Simulation without(
    MPI_COMM_WORLD,
    case_text(4, 8, "direct", " set Correction estimate = false"),
    true);
  without.run();
  const auto &a = with.history(), &b = without.history();
  ASSERT_EQ(a.size(), b.size());
  unsigned int n_with = 0, n_without = 0;
  for (unsigned int k = 0; k < a.size(); ++k)
    {
      EXPECT_EQ(a[k].newton_iterations + 1, b[k].newton_iterations)
        << "step " << k;
      n_with += a[k].newton_iterations;
      n_without += b[k].newton_iterations;
    }
  const double diff = test_tools::relative_difference(with.system(),
                                                      without.system(),
                                                      MPI_COMM_WORLD);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "Newton iterations with / without the correction estimate: "
              << n_with << " / " << n_without
              << "; max |u_with - u_without| / max |u| = " << diff << '\n';
  EXPECT_LT(diff, 1e-10);
}
