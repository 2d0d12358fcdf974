// The linear solver's control by the Newton iteration and by the stages.
// Inexact Newton (Linear solver/Tolerance control = Eisenstat-Walker):
//  - the forcing terms are those of Eisenstat and Walker's choice 2 (gamma
//    0.9, alpha 2) with their safeguard, capped by 'Maximum forcing term',
//    floored by half the Newton tolerance over the residual (Kelley) and by
//    'Relative tolerance'; 'fixed' and the direct solver keep 'Relative
//    tolerance';
//  - a run with AMG-GMRES reaches the same state as with the fixed
//    tolerance (max |u| of every step to the Newton tolerance) with fewer
//    Krylov iterations.
// Stage <name>/Linear solver: each stage solves with its own choice (one
// 'iteration' per Newton iteration for MUMPS, more for AMG-GMRES), 'default'
// with 'Linear solver/Type'.
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <modules/solver/linear_solver.h>
#include <modules/solver/simulation.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../linear_solver_tools.h"

using namespace dealii;
using namespace evar;

namespace
{
  LinearSolver
  solver(const std::string &settings)
  {
    return test_tools::linear_solver(settings);
  }

  /** Column @p name of every row of a CSV file. */
  std::vector<double>
  column(const std::string &path, const std::string &name)
  {
    std::ifstream in(path);
    std::string   line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
      std::istringstream h(line);
      std::string        f;
      while (std::getline(h, f, ','))
        header.push_back(f);
    }
    const auto k =
      std::find(header.begin(), header.end(), name) - header.begin();
    EXPECT_LT(k, static_cast<long>(header.size())) << name;
    std::vector<double> values;
    while (std::getline(in, line))
      {
        std::istringstream r(line);
        std::string        f;
        for (long i = 0; std::getline(r, f, ','); ++i)
          if (i == k)
            values.push_back(std::stod(f));
      }
    return values;
  }

  /**
   * Runs a block (1 x 1 x 4 mm, 6 x 6 x 24 cells, neo-Hooke c = 0.5 MPa)
   * clamped at the bottom and pulled on top by the follower pressure 'top'
   * with the 'Linear solver' entries @p solver and the stages @p stages
   * (their 'Stage <name>' subsections included); output into @p out
   * (emptied first). Collective.
   */
  void
  run_pulled_block(const std::string &out,
                   const std::string &solver,
                   const std::string &stages,
                   const std::string &stage_subsections)
  {
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::filesystem::remove_all(out);
    MPI_Barrier(MPI_COMM_WORLD);
    const std::string prm =
      "set Bodies = block\nset Loads = top\nset Stages = " + stages +
      "\nset Step observers = history\nset Verbose = false\n"
      "set Output directory = " +
      out +
      "\n"
      "subsection Mesh\n set Type = block\n set Block size = 1, 1, 4\n"
      " set Block cells = 6, 6, 24\nend\n"
      "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n"
      "  set beta = 1\n end\nend\n"
      "subsection Load top\n set Type = follower pressure\n"
      " set Boundary ids = 5\n set Value = 0\n set Unit = MPa\nend\n"
      "subsection Dirichlet boundary conditions\n"
      " set Fixed components = 4: xyz\nend\n"
      "subsection Linear solver\n" +
      solver + "\nend\n" + stage_subsections;
    {
      Simulation sim(MPI_COMM_WORLD, prm, true);
      sim.run();
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
} // namespace

TEST(InexactNewton, ForcingTermsFollowEisenstatWalker)
{
  LinearSolver ew     = solver("set Tolerance control = Eisenstat-Walker\n"
                               "set Relative tolerance = 1e-10\n"
                               "set Maximum forcing term = 0.1");
  const double target = 1e-12;
  // The first iteration of a step: the largest forcing term.
  EXPECT_DOUBLE_EQ(ew.forcing(0, 1., 0., target), 0.1);
  // |R| fell by 10: 0.9 (1/10)^2 = 9e-3 (safeguard 0.9 0.1^2 = 9e-3 < 0.1).
  EXPECT_DOUBLE_EQ(ew.forcing(1, 0.1, 1., target), 9e-3);
  // By 100 more: 0.9e-4.
  EXPECT_NEAR(ew.forcing(2, 1e-3, 0.1, target), 9e-5, 1e-18);
  // A residual that grows: capped at the largest forcing term.
  EXPECT_DOUBLE_EQ(ew.forcing(3, 1e-2, 1e-3, target), 0.1);
  // Safeguard: after eta = 0.1 ... the capped value; with a larger cap the
  // safeguard 0.9 eta_{k-1}^2 keeps a forcing term that would drop at once.
  LinearSolver loose = solver("set Tolerance control = Eisenstat-Walker\n"
                              "set Maximum forcing term = 0.9");
  EXPECT_DOUBLE_EQ(loose.forcing(0, 1., 0., target), 0.9);
  EXPECT_DOUBLE_EQ(loose.forcing(1, 1e-3, 1., target), 0.9 * 0.81);
  // Near convergence: no tighter than half the Newton tolerance over |R|.
  EXPECT_DOUBLE_EQ(ew.forcing(4, 1e-6, 1e-2, 1e-8), 5e-3);
  // ... nor than the fixed relative tolerance.
  EXPECT_DOUBLE_EQ(ew.forcing(5, 1e-9, 1e-3, 0.), 1e-10);
  // 'fixed' and the direct solver: the fixed relative tolerance.
  LinearSolver fixed = solver("set Relative tolerance = 1e-8");
  EXPECT_DOUBLE_EQ(fixed.forcing(0, 1., 0., target), 1e-8);
  EXPECT_DOUBLE_EQ(fixed.forcing(2, 1e-3, 0.1, target), 1e-8);
  LinearSolver direct = solver("set Type = direct\n"
                               "set Tolerance control = Eisenstat-Walker");
  EXPECT_DOUBLE_EQ(direct.forcing(0, 1., 0., target), 1e-10);
}

TEST(InexactNewton, SameStateWithFewerKrylovIterations)
{
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  // Pulled by -0.4 MPa (stretch about 1.15): several Newton iterations per
  // step.
  const auto run = [&](const std::string &control) {
    const std::string out =
      "linear_solver_control_" + control + "." + std::to_string(n_ranks);
    run_pulled_block(out,
                     "set Type = AMG-GMRES\nset Tolerance control = " + control,
                     "press",
                     "subsection Stage press\n set End time = 1\n"
                     " set Number of steps = 4\n"
                     " set Load values = top: -0.4*xi\nend\n");
    return out;
  };
  const std::string fixed = run("fixed"), ew = run("Eisenstat-Walker");
  if (!root)
    return;
  const auto u_fixed = column(fixed + "/history.csv", "max_displacement");
  const auto u_ew    = column(ew + "/history.csv", "max_displacement");
  ASSERT_EQ(u_fixed.size(), 4u);
  ASSERT_EQ(u_ew.size(), u_fixed.size());
  EXPECT_GT(u_fixed.back(), 0.1); // a large deformation of the 4 mm block
  for (unsigned int i = 0; i < u_fixed.size(); ++i)
    EXPECT_NEAR(u_ew[i], u_fixed[i], 1e-6 * u_fixed[i]) << "step " << i + 1;
  double linear_fixed = 0., linear_ew = 0.;
  for (const double l : column(fixed + "/timing.csv", "linear_iterations"))
    linear_fixed += l;
  for (const double l : column(ew + "/timing.csv", "linear_iterations"))
    linear_ew += l;
  EXPECT_LT(linear_ew, 0.8 * linear_fixed)
    << "Krylov iterations: fixed " << linear_fixed << ", Eisenstat-Walker "
    << linear_ew;
}

TEST(LinearSolverControl, EachStageSolvesWithItsOwnChoice)
{
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const bool root       = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const std::string out = "linear_solver_stages." + std::to_string(n_ranks);
  // Without the reuse of old factors (whose GMRES iterations would count
  // as linear iterations), a MUMPS solve counts one.
  run_pulled_block(
    out,
    "set Type = AMG-GMRES\nset Reuse direct solver factorisation = false",
    "first, second, third",
    "subsection Stage first\n set End time = 1\n set Number of steps = 1\n"
    " set Linear solver = direct\n"
    " set Load values = top: -0.1*xi\nend\n"
    "subsection Stage second\n set End time = 2\n set Number of steps = 1\n"
    " set Load values = top: -0.1 - 0.1*xi\nend\n"
    "subsection Stage third\n set End time = 3\n set Number of steps = 1\n"
    " set Linear solver = direct\n"
    " set Load values = top: -0.2 - 0.1*xi\nend\n");
  if (!root)
    return;
  const auto newton = column(out + "/timing.csv", "newton_iterations");
  const auto linear = column(out + "/timing.csv", "linear_iterations");
  ASSERT_EQ(newton.size(), 4u); // set-up and one step per stage
  EXPECT_GE(newton[1], 2.);
  EXPECT_EQ(linear[1], newton[1]);      // MUMPS
  EXPECT_GT(linear[2], 2. * newton[2]); // ML-GMRES (default)
  EXPECT_EQ(linear[3], newton[3]);      // MUMPS again
}
