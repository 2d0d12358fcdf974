// Issue 6, verification: NAFEMS CGS-4-type frictional contact on an inclined
// plane. A block under a vertical dead load G rests on a slope z = x tan(a),
// tan(a) = 0.1, and is pushed up the slope by a prescribed x-displacement of
// its left face until it slides (Coulomb, mu = 0.3). Once it slides, the
// equilibrium of the upper block (push P in +x, G in -z, normal N and
// friction mu N against the sliding direction (cos a, 0, sin a)) gives
//   P / G = (mu + tan a) / (1 - mu tan a) = 0.412371,
// and the contact force on the slave is F = (-P, 0, G): |F_x| / |F_z| = P / G.
// 1 and 2 ranks give the same displacement.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "../contact_test_tools.h"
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

  constexpr double tan_alpha = 0.1;
  constexpr double mu        = 0.3;
  constexpr double load = 0.005; // MPa, vertical dead traction on the upper top

  // Lower block (body 1): x in [0, 3], y in [0, 1], from z = -1 up to the
  // slope z = 0.1 x, 9 x 1 x 3 cells. Upper block (body 2): the box
  // [1, 2] x [0, 1] x [0, 1] sheared by z += 0.1 x (its bottom on the slope,
  // vertical sides), 5 x 1 x 3 cells: the meshes do not match along the
  // slope (0.2 mm against 0.33 mm). Ids: lower bottom 1 (fixed), lower top 2
  // (master), upper bottom 3 (slave), upper left face x = 1: 4 (pushed),
  // upper top 5 (dead load), y = 0 and y = 1: 6 (rollers), others 0.
  void
  slope_blocks(Triangulation<3> &tria)
  {
    test_tools::make_blocks(
      tria,
      {{Point<3>(0, 0, -1), Point<3>(3, 1, 0), {9, 1, 3}, 1},
       {Point<3>(1, 0, 0), Point<3>(2, 1, 1), {5, 1, 3}, 2}},
      [](const Point<3> &X, unsigned int b) {
        Point<3> p = X;
        p[2] += b == 0 ? tan_alpha * X[0] * (1. + X[2]) : tan_alpha * X[0];
        return p;
      });
    test_tools::set_boundary_ids(
      tria, [](const Point<3> &c, types::material_id m) -> types::boundary_id {
        const double slope = tan_alpha * c[0];
        if (std::abs(c[1]) < 1e-12 || std::abs(c[1] - 1.) < 1e-12)
          return 6;
        if (m == 1)
          {
            if (std::abs(c[2] + 1.) < 1e-12)
              return 1;
            if (std::abs(c[2] - slope) < 1e-9)
              return 2;
            return 0;
          }
        if (std::abs(c[2] - slope) < 1e-9)
          return 3;
        if (std::abs(c[0] - 1.) < 1e-12)
          return 4;
        if (std::abs(c[2] - 1. - slope) < 1e-9)
          return 5;
        return 0;
      });
  }

  // Stage press (t in [0, 1], 2 steps): the dead load. Stage push (t in
  // [1, 2], 10 steps): u_x of the left face to 0.1 mm, far beyond the
  // elastic deformation before sliding (P / (E A) ~ 1e-3 mm).
  // Both blocks of the same law (c = 0.5 MPa, beta = 2: E = 2.8 MPa, as in
  // CGS-4 where both bodies share one material) unless @p c_slope is given.
  std::string
  case_text(const std::string &solver, const double c_slope = 0.5)
  {
    return "set Bodies = slope, block\nset Loads = weight\nset Stages = press, push\n"
           "set Couplings = contact\nset Output interval = 0\nset Verbose = false\n"
           "set Output directory = contact_inclined_out\n"
           "subsection Body slope\n set Material id = 1\n subsection neo-Hooke\n  set c = " +
           std::to_string(c_slope) +
           "\n"
           "  set beta = 2\n end\nend\n"
           "subsection Body block\n set Material id = 2\n subsection neo-Hooke\n  set c = 0.5\n"
           "  set beta = 2\n end\nend\n"
           "subsection Load weight\n set Type = traction\n set Boundary ids = 5\n set Value = -" +
           std::to_string(load) +
           "*min(t, 1)\n set Unit = MPa\n set Direction = 0, 0, 1\nend\n"
           "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 3\n"
           " set Master surface = 2\n set Friction coefficient = " +
           std::to_string(mu) +
           "\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 1: xyz, 6: y\n"
           " set Prescribed boundary ids = 4\n set Prescribed components = x\n"
           " set Prescribed displacement = 0.1*max(t - 1, 0); 0; 0\nend\n"
           "subsection Linear solver\n set Type = " +
           solver +
           "\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Relative increment tolerance = 1e-12\n set Absolute residual tolerance = 1e-14\n"
           " set Maximum iterations = 40\nend\n"
           "subsection Stage press\n set End time = 1\n set Number of steps = 2\nend\n"
           "subsection Stage push\n set End time = 2\n set Number of steps = 10\nend\n";
  }

  struct StepForces
  {
    double       time;
    Tensor<1, 3> force;
    unsigned int active, slipping;
  };
} // namespace

namespace
{
  void
  check_push_ratio(const double c_slope)
  {
    const double exact = (mu + tan_alpha) / (1. - mu * tan_alpha);
    Simulation   sim(MPI_COMM_WORLD, case_text("direct", c_slope), true);
    sim.mesh_builder = slope_blocks;
    std::vector<StepForces> steps;
    sim.step_callbacks.push_back([&](const StepRecord &r) {
      const auto  &c      = test_tools::coupling(sim, "contact");
      unsigned int active = 0, slipping = 0;
      for (const auto &p : c.points())
        if (p.pressure > 0.)
          {
            ++active;
            slipping += p.slip ? 1 : 0;
          }
      steps.push_back({r.time,
                       c.total_force({}, MPI_COMM_WORLD),
                       Utilities::MPI::sum(active, MPI_COMM_WORLD),
                       Utilities::MPI::sum(slipping, MPI_COMM_WORLD)});
    });
    sim.run();

    // The dead load's vertical resultant: traction on the reference top
    // (area sqrt(1 + tan^2 a) mm^2).
    const double G = load * std::sqrt(1. + tan_alpha * tan_alpha);
    if (root())
      {
        std::cout << "CGS-4 inclined friction: tan a = " << tan_alpha
                  << ", mu = " << mu
                  << ", (mu + tan a) / (1 - mu tan a) = " << exact
                  << ", G = " << G << " N\n"
                  << std::setw(6) << "t" << std::setw(14) << "F_x (N)"
                  << std::setw(14) << "F_z (N)" << std::setw(12) << "|Fx|/|Fz|"
                  << std::setw(12) << "error" << std::setw(9) << "active"
                  << std::setw(9) << "slip" << '\n';
        for (const auto &s : steps)
          std::cout << std::setw(6) << s.time << std::setw(14) << s.force[0]
                    << std::setw(14) << s.force[2] << std::setw(12)
                    << std::abs(s.force[0]) / std::abs(s.force[2]) << ' '
                    << std::setw(12)
                    << std::abs(s.force[0]) / std::abs(s.force[2]) / exact - 1.
                    << std::setw(9) << s.active << std::setw(9) << s.slipping
                    << '\n';
      }
    ASSERT_EQ(steps.size(), 12u);
    // Pressed only: the contact carries the weight (the dead load is exact, the
    // penalty only shifts the block), to the Newton tolerance.
    EXPECT_NEAR(steps[1].force[2] / G, 1., 1e-8);
    // The last five push steps (u_x from 0.06 to 0.1 mm) slide: every active
    // point slips, the vertical force is the weight and the ratio is the
    // analytical one. 1 %: the acceptance of the benchmark; the remaining
    // error is the tilt of the deformed slope under the block (strains of
    // ~1e-3 in the lower block) and the penalty stick layer.
    for (unsigned int k = 7; k < steps.size(); ++k)
      {
        EXPECT_EQ(steps[k].slipping, steps[k].active)
          << "t = " << steps[k].time;
        EXPECT_GT(steps[k].active, 0u);
        EXPECT_NEAR(steps[k].force[2] / G, 1., 1e-8) << "t = " << steps[k].time;
        EXPECT_LT(steps[k].force[0], 0.)
          << "friction and the slope push the block back";
        EXPECT_NEAR(std::abs(steps[k].force[0]) / std::abs(steps[k].force[2]) /
                      exact,
                    1.,
                    1e-2)
          << "t = " << steps[k].time;
      }
  }
} // namespace

TEST(ContactInclinedFriction, PushForceRatioIsCoulombOnTheSlope)
{
  check_push_ratio(0.5);
}

// The slope 10 x stiffer than the block: pressing alone now makes the
// block's edge slip outwards against the stiffer slope (its lateral Poisson
// expansion is resisted), so the press stage has stick and slip zones; the
// sliding ratio is the same.
TEST(ContactInclinedFriction, PushForceRatioWithAStifferSlope)
{
  check_push_ratio(5.);
}

TEST(ContactInclinedFriction, SameResultOnOneAndTwoRanks)
{
  Simulation parallel(MPI_COMM_WORLD, case_text("direct"), true);
  parallel.mesh_builder = slope_blocks;
  parallel.run();
  Simulation serial(MPI_COMM_SELF, case_text("direct"), true);
  serial.mesh_builder = slope_blocks;
  serial.run();
  const double diff = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "ranks " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << ": max |u_N - u_1| / max |u_1| = " << diff << '\n';
  EXPECT_LT(diff, 1e-8);
}
