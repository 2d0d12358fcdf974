// Issue 3, acceptance 4: Cook's membrane, nearly incompressible neo-Hooke
// (Poisson ratio 0.4999, plane strain): the F-bar Q1 tip displacement at
// 8, 16, 32 elements per edge converges to a fine Q2 reference computed
// here, while plain Q1 locks.
#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <iomanip>
#include <iostream>

using namespace dealii;
using namespace evar;

namespace
{
  // mu = 2c = 0.4 MPa... here c = 40.0, beta = 2499.5 gives nu = beta/(1+2
  // beta) = 0.4999.
  double
  tip_displacement(const unsigned int n,
                   const unsigned int degree,
                   const std::string &kernel)
  {
    const std::string text =
      "set Bodies = panel\nset Loads = shear\nset Stages = load\nset Output interval = 0\n"
      "set Verbose = false\nset Output directory = cook_out\nset Finite element degree = " +
      std::to_string(degree) +
      "\nsubsection Mesh\n set Type = cook membrane\n set Block size = 1, 1, 1\n"
      " set Block cells = " +
      std::to_string(n) + ", " + std::to_string(n) +
      ", 1\nend\n"
      "subsection Body panel\n set Element technology = " +
      kernel +
      "\n subsection neo-Hooke\n  set c = 40.0\n  set beta = 2499.5\n end\nend\n"
      "subsection Load shear\n set Type = traction\n set Boundary ids = 1\n"
      " set Direction = 0, 1, 0\n set Value = 0.0625*t\nend\n"
      "subsection Dirichlet boundary conditions\n set Fixed components = 0: xyz, 4: z, 5: z\nend\n"
      "subsection Linear solver\n set Type = direct\nend\n"
      "subsection Stage load\n set Number of steps = 2\nend\n";
    Simulation sim(MPI_COMM_SELF, text, true);
    sim.run();
    double sum   = 0.;
    int    count = 0;
    for (const auto &node : sim.system().nodes)
      if (std::abs(node.mesh_position[0] - 48.) < 1e-9 &&
          std::abs(node.mesh_position[1] - 60.) < 1e-9)
        sum += sim.system().solution[node.dofs[1]], ++count;
    return sum / count;
  }
} // namespace

TEST(CookMembrane, FBarConvergesPlainQ1Locks)
{
  const double reference = tip_displacement(32, 2, "displacement");
  std::cout
    << "Cook's membrane, nu = 0.4999, tip vertical displacement (mm); reference Q2 32x32: "
    << reference << "\n  n   F-bar Q1   rel.err    plain Q1   rel.err\n";
  std::vector<double> fbar_errors;
  double              q1_error_16 = 0.;
  for (const unsigned int n : {8u, 16u, 32u})
    {
      const double fbar = tip_displacement(n, 1, "F-bar");
      const double q1   = tip_displacement(n, 1, "displacement");
      fbar_errors.push_back(std::abs(fbar - reference) / std::abs(reference));
      if (n == 16)
        q1_error_16 = std::abs(q1 - reference) / std::abs(reference);
      std::cout << std::setw(3) << n << std::setw(11) << fbar << std::setw(11)
                << fbar_errors.back() << std::setw(11) << q1 << std::setw(11)
                << std::abs(q1 - reference) / std::abs(reference) << '\n';
    }
  // Issue 3: within 1 % of the reference at 32 elements per edge.
  EXPECT_LT(fbar_errors.back(), 0.01);
  EXPECT_LT(fbar_errors[2], fbar_errors[0]);
  // Plain Q1 locks: at least 10 % off at 16 elements per edge.
  EXPECT_GT(q1_error_16, 0.10);
}
