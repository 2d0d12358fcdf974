// Issue 7: the EAS kernel (and the solid-shell, the same way) keeps its
// enhanced parameters per locally owned cell; a run distributed over the
// ranks must give the serial result. A cantilever (L = 10, b = 1,
// h = 0.2 mm, 20 x 1 x 1 cells so both ranks own cells along the bending
// beam) under a large dead tip load (P L^2 / EI = 1, 4 steps), in
// parallel and serially on every rank.
#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <iomanip>
#include <iostream>
#include <sstream>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  std::string
  cantilever(const std::string &kernel = "EAS")
  {
    const double c = 50., E = 4. * c, h = 0.2, I = h * h * h / 12.,
                 P = E * I / 100.;
    std::ostringstream text;
    text
      << std::setprecision(17)
      << "set Bodies = beam\nset Loads = shear\nset Stages = load\nset Output interval = 0\n"
         "set Verbose = false\nset Output directory = eas_parallel_out\n"
         "subsection Mesh\n set Type = block\n set Block size = 10, 1, "
      << h
      << "\n set Block cells = 20, 1, 1\nend\n"
         "subsection Body beam\n set Element technology = "
      << kernel
      << "\n subsection neo-Hooke\n"
         "  set c = "
      << c
      << "\n  set beta = 1e-6\n end\nend\n"
         "subsection Load shear\n set Type = traction\n set Boundary ids = 1\n"
         " set Direction = 0, 0, 1\n set Value = "
      << P / h
      << "*t\nend\n"
         "subsection Dirichlet boundary conditions\n set Fixed components = 0: xyz\nend\n"
         "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\nend\n"
         "subsection Linear solver\n set Type = direct\nend\n"
         "subsection Stage load\n set Number of steps = 4\nend\n";
    return text.str();
  }
} // namespace

TEST(EASParallel, DistributedRunMatchesSerial)
{
  Simulation parallel(MPI_COMM_WORLD, cantilever(), true);
  parallel.run();
  Simulation serial(MPI_COMM_SELF, cantilever(), true);
  serial.run();
  const double diff = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "ranks: " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << "  EAS cantilever max |u_N - u_1| / max |u_1| = " << diff
              << '\n';
  // Both runs converge to |R| <= 1e-12 |R|_ref with a direct solver; a
  // rank-dependent alpha (e.g. a ghost cell's alpha used, or alpha lost)
  // changes the tip displacement at the 1e-2 level. 1e-8 separates them.
  EXPECT_LT(diff, 1e-8);
}

// The solid-shell keeps its 5 EAS parameters per cell the same way (cells
// 0.5 x 1 x 0.2: thickness direction z).
TEST(SolidShellParallel, DistributedRunMatchesSerial)
{
  Simulation parallel(MPI_COMM_WORLD, cantilever("solid-shell"), true);
  parallel.run();
  Simulation serial(MPI_COMM_SELF, cantilever("solid-shell"), true);
  serial.run();
  const double diff = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "ranks: " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << "  solid-shell cantilever max |u_N - u_1| / max |u_1| = "
              << diff << '\n';
  // As above.
  EXPECT_LT(diff, 1e-8);
}
