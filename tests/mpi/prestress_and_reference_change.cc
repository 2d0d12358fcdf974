// Issue 2, acceptance 5: MULF keeps the imaged geometry and builds the
// thick-walled (Lame) hoop stress; a change of the stress-free reference
// configuration leaves a free body stress-free and loads a constrained one
// with the analytically known stress.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/core/tensor_utilities.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <iostream>
#include <map>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  const std::string vessel_tube =
    "set Bodies = wall\nset Loads = lumen\nset Stages = prestress, check\n"
    "set Output interval = 0\nset Verbose = false\nset Output directory = mulf_out\n"
    "subsection Mesh\n set Type = quarter cylinder\n set Inner radius = 11.25\n"
    " set Outer radius = 12.75\n set Length = 1\n set Radial cells = 8\n"
    " set Circumferential cells = 24\n set Axial cells = 1\nend\n"
    "subsection Body wall\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 2\n end\nend\n"
    "subsection Load lumen\n set Type = follower pressure\n set Boundary ids = 0\n"
    " set Value = 80*min(t, 1)\n set Unit = mmHg\nend\n"
    "subsection Dirichlet boundary conditions\n set Fixed components = 2: x, 3: y, 4: z, 5: z\nend\n"
    "subsection Nonlinear solver\n set Relative residual tolerance = 1e-11\n"
    " set Relative increment tolerance = 1e-11\n set Absolute residual tolerance = 1e-14\nend\n"
    "subsection Stage prestress\n set Type = prestress\n set Prestressed bodies = wall\n"
    " set End time = 1\n set Number of steps = 4\n set Maximum hold steps = 40\n set Prestress displacement tolerance = 1e-11\nend\n"
    "subsection Stage check\n set End time = 2\n set Number of steps = 1\nend\n";
} // namespace

TEST(Prestress, MULFKeepsImagedGeometryAndBuildsLameHoopStress)
{
  Simulation sim(MPI_COMM_WORLD, vessel_tube, true);
  sim.setup();
  sim.run_stage(0);
  // After the prestress stage u = 0 by construction; the check stage solves
  // equilibrium at the same pressure without folding: the imaged geometry
  // must already be in equilibrium.
  sim.run_stage(1);
  const double u_max = sim.system().max_displacement();
  // The check step starts from the imaged geometry with F_p: its first
  // residual, relative to the first residual of the pressure ramp, says how
  // far from equilibrium the imaged geometry is.
  const double r_imaged = sim.history().back().residual_history.front();
  const double r_load   = sim.history().front().residual_history.front();
  if (root())
    std::cout
      << "max |u| after prestress + equilibrium check: " << u_max
      << " mm; residual of the imaged geometry / residual of the first load step: "
      << r_imaged / r_load << '\n';
  EXPECT_LE(u_max, 1e-8);
  EXPECT_LT(r_imaged / r_load, 1e-9);

  // Lame hoop stress of the imaged geometry at the pressure p_d.
  const double p = 80 * 1.33322e-4, a = 11.25, b = 12.75, r_mid = 12.0;
  double       worst = 0.;
  unsigned int count = 0;
  test_tools::for_each_point(
    sim.system(), [&](const SymmetricTensor<2, 3> &sigma, const Point<3> &X) {
      const double r = std::hypot(X[0], X[1]);
      if (std::abs(r - r_mid) > 0.2)
        return; // mid-wall points only
      const Tensor<1, 3> e_t({-X[1] / r, X[0] / r, 0.});
      const double       hoop = e_t * (sigma * e_t);
      const double lame = p * a * a / (b * b - a * a) * (1. + b * b / (r * r));
      worst             = std::max(worst, std::abs(hoop - lame) / lame);
      ++count;
    });
  worst = Utilities::MPI::max(worst, MPI_COMM_WORLD);
  count = Utilities::MPI::sum(count, MPI_COMM_WORLD);
  if (root())
    std::cout << "mid-wall hoop stress vs Lame: worst relative difference "
              << worst << " over " << count << " points\n";
  ASSERT_GT(count, 0u);
  // 2 % (issue). Measured: 1.0 % with 8 cells through the wall, 2.0 % with 4
  // (Q1 stresses converge at first order); the Lame distribution itself is the
  // small-strain one, the wall strain at 80 mmHg here is about 3 %.
  EXPECT_LT(worst, 0.02);
}

// The Aitken-accelerated MULF hold (the default) reaches the fixed point of
// the plain hold (u = 0 under the held load) in fewer hold steps, with the
// same prestressed state: the Cauchy stress at every quadrature point agrees
// to far below the discretisation error (measured: see the output).
TEST(Prestress, AitkenHoldReachesThePlainHoldsStateInFewerSteps)
{
  std::map<std::string, std::vector<SymmetricTensor<2, 3>>> stress;
  std::map<std::string, unsigned int>                       holds;
  for (const std::string acceleration : {"none", "Aitken"})
    {
      std::string text = vessel_tube;
      text.replace(text.find(" set Maximum hold steps = 40\n"),
                   std::string(" set Maximum hold steps = 40\n").size(),
                   " set Maximum hold steps = 40\n set Hold acceleration = " +
                     acceleration + "\n");
      Simulation sim(MPI_COMM_WORLD, text, true);
      sim.setup();
      sim.run_stage(0);
      unsigned int n = 0;
      for (const auto &r : sim.history())
        n += r.hold;
      holds[acceleration] = n;
      test_tools::for_each_point(sim.system(),
                                 [&](const SymmetricTensor<2, 3> &sigma,
                                     const Point<3> &) {
                                   stress[acceleration].push_back(sigma);
                                 });
      EXPECT_LE(sim.system().max_displacement(), 1e-11);
    }
  ASSERT_EQ(stress["none"].size(), stress["Aitken"].size());
  double difference = 0., scale = 0.;
  for (unsigned int q = 0; q < stress["none"].size(); ++q)
    {
      difference =
        std::max(difference, (stress["none"][q] - stress["Aitken"][q]).norm());
      scale = std::max(scale, stress["none"][q].norm());
    }
  difference = Utilities::MPI::max(difference, MPI_COMM_WORLD);
  scale      = Utilities::MPI::max(scale, MPI_COMM_WORLD);
  if (root())
    std::cout << "MULF hold steps: plain " << holds["none"] << ", Aitken "
              << holds["Aitken"]
              << "; largest stress difference / largest stress "
              << difference / scale << '\n';
  EXPECT_LT(holds["Aitken"], holds["none"]);
  EXPECT_LT(difference / scale, 1e-6);
}

TEST(Prestress, MULFWithTissueSpringsConverges)
{
  // A block resting on tissue springs (E2), pressed from the top: only the
  // springs can carry the load, so MULF must keep their share after u is
  // reset (else every hold step sinks the block by p/k again).
  const std::string text =
    "set Bodies = block\nset Loads = top, tissue\nset Stages = prestress, check\n"
    "set Output interval = 0\nset Verbose = false\nset Output directory = mulf_springs_out\n"
    "subsection Mesh\n set Type = block\n set Block cells = 2, 2, 2\nend\n"
    "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 1\n end\nend\n"
    "subsection Load top\n set Boundary ids = 5\n set Value = 80*min(t, 1)\n set Unit = mmHg\nend\n"
    "subsection Load tissue\n set Type = robin spring\n set Boundary ids = 4\n set Value = 1\n"
    " set Unit = MPa/mm\nend\n"
    "subsection Dirichlet boundary conditions\n set Fixed components = 0: x, 2: y\nend\n"
    "subsection Nonlinear solver\n set Relative residual tolerance = 1e-11\n"
    " set Absolute residual tolerance = 1e-14\nend\n"
    "subsection Stage prestress\n set Type = prestress\n set Prestressed bodies = block\n"
    " set End time = 1\n set Number of steps = 2\n set Prestress displacement tolerance = 1e-11\nend\n"
    "subsection Stage check\n set End time = 2\nend\n";
  Simulation sim(MPI_COMM_WORLD, text, true);
  sim.setup();
  EXPECT_NO_THROW(sim.run_stage(0));
  sim.run_stage(1);
  const double u_max = sim.system().max_displacement();
  if (root())
    std::cout << "block on tissue springs: MULF steps "
              << sim.history().size() - 1
              << ", max |u| after the equilibrium check " << u_max << " mm\n";
  EXPECT_LE(u_max, 1e-8);
}

namespace
{
  std::string
  block(const std::string &extra_dirichlet)
  {
    return "set Bodies = block\nset Stages = relax\nset Output interval = 0\nset Verbose = false\n"
           "set Output directory = reference_change_out\n"
           "subsection Mesh\n set Type = block\n set Block cells = 3, 3, 3\nend\n"
           "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 0.75\n end\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 0: x, 2: y, 4: z\n" +
           extra_dirichlet +
           "end\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Absolute residual tolerance = 1e-13\nend\n"
           "subsection Stage relax\n set End time = 1\nend\n";
  }
  constexpr double growth = 1.1;
} // namespace

TEST(ReferenceChange, FreeBodyEndsStressFree)
{
  Simulation sim(MPI_COMM_WORLD, block(""), true);
  sim.setup();
  // Grow the stress-free configuration uniformly; the current one stays
  // until equilibrium lets the body follow its new reference.
  sim.system().change_reference_configuration(0, [](const Point<3> &X) {
    return Point<3>(growth * X);
  });
  EXPECT_GT(sim.system().max_displacement(), 0.1); // the change moved u, not x
  sim.run();
  double vm = 0.;
  test_tools::for_each_point(sim.system(),
                             [&](const SymmetricTensor<2, 3> &s,
                                 const Point<3> &) {
                               vm = std::max(vm, von_mises(s));
                             });
  vm                 = Utilities::MPI::max(vm, MPI_COMM_WORLD);
  const double u_max = sim.system().max_displacement();
  if (root())
    std::cout << "free body after reference change: max von Mises " << vm
              << " MPa, max |u| " << u_max << " mm\n";
  // Stress-free up to the Newton tolerance, relative to c = 0.5 MPa.
  EXPECT_LT(vm, 1e-9);
  EXPECT_LT(u_max, 1e-10);
}

TEST(ReferenceChange, ConstrainedBodyGetsAnalyticStress)
{
  // The far faces keep their current position: u = x_old - X_new = -(g-1)/g
  // X_new.
  Simulation sim(MPI_COMM_WORLD,
                 block(" set Prescribed boundary ids = 1, 3, 5\n"
                       " set Prescribed displacement = -x/11; -y/11; -z/11\n"),
                 true);
  sim.setup();
  sim.system().change_reference_configuration(0, [](const Point<3> &X) {
    return Point<3>(growth * X);
  });
  sim.run();
  // Homogeneous F = I/g: S = 2c(I - J^{-2 beta} C^{-1}), sigma = F S F^T / J.
  const double c = 0.5, beta = 0.75, J = std::pow(growth, -3.);
  const double S = 2. * c * (1. - std::pow(J, -2. * beta) * growth * growth);
  const double sigma = S / (growth * growth) / J;
  double       worst = 0.;
  test_tools::for_each_point(
    sim.system(), [&](const SymmetricTensor<2, 3> &s, const Point<3> &) {
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          worst = std::max(worst,
                           std::abs(s[i][j] - (i == j ? sigma : 0.)) /
                             std::abs(sigma));
    });
  worst = Utilities::MPI::max(worst, MPI_COMM_WORLD);
  if (root())
    std::cout << "constrained body: analytic sigma = " << sigma
              << " MPa, worst relative difference " << worst << '\n';
  // The state is homogeneous and exactly representable by Q1: round-off only.
  EXPECT_LT(worst, 1e-8);
}
