// Issue 7, acceptance 5 (and issue 6 tying with element technology): a thin
// tube of solid-shell hexes (the graft, slave) tied by mortar to an EAS ring
// inside it (the stent, master), the stent-graft in small. The ring's
// stress-free radius is enlarged by 2 % (stent predeformation, METHOD 4.2),
// the tube holds it back; the ring force (normal tie force) and the fields
// are the same on 1 and 2 ranks.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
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

  // Quarter model. Ring (body 1): r in [9.5, 10], EAS, 2 x 12 x 2 cells;
  // tube (body 2): r in [10, 10.1], solid-shell, 1 x 20 x 3 cells (one
  // through the thickness, non-matching with the ring). Ids: y = 0: 1,
  // x = 0: 2, z = 0: 3, z = 1: 4, ring outer (master): 5, tube inner
  // (slave): 6, others 0.
  void
  tube_and_ring(Triangulation<3> &tria)
  {
    const double q = numbers::PI / 2;
    test_tools::make_blocks(
      tria,
      {{Point<3>(9.5, 0, 0), Point<3>(10, q, 1), {2, 12, 2}, 1},
       {Point<3>(10, 0, 0), Point<3>(10.1, q, 1), {1, 20, 3}, 2}},
      [](const Point<3> &p, unsigned int) {
        return Point<3>(p[0] * std::cos(p[1]), p[0] * std::sin(p[1]), p[2]);
      });
    test_tools::set_boundary_ids(
      tria, [](const Point<3> &c, types::material_id m) -> types::boundary_id {
        const double r = std::hypot(c[0], c[1]);
        if (std::abs(c[1]) < 1e-9)
          return 1;
        if (std::abs(c[0]) < 1e-9)
          return 2;
        if (std::abs(c[2]) < 1e-9)
          return 3;
        if (std::abs(c[2] - 1.) < 1e-9)
          return 4;
        if (std::abs(r - 10.) < 0.05)
          return m == 1 ? 5 : 6;
        return 0;
      });
  }

  const std::string case_text =
    "set Bodies = ring, tube\nset Stages = settle\nset Couplings = tie\n"
    "set Output interval = 0\nset Verbose = false\nset Output directory = tied_tube_ring_out\n"
    "subsection Body ring\n set Material id = 1\n set Element technology = EAS\n"
    " subsection neo-Hooke\n  set c = 50\n  set beta = 0.75\n end\nend\n"
    "subsection Body tube\n set Material id = 2\n set Element technology = solid-shell\n"
    " subsection neo-Hooke\n  set c = 5\n  set beta = 2.625\n end\nend\n"
    "subsection Coupling tie\n set Type = mortar tying\n set Slave surface = 6\n"
    " set Master surface = 5\nend\n"
    "subsection Dirichlet boundary conditions\n set Fixed components = 1: y, 2: x, 3: z, 4: z\nend\n"
    "subsection Linear solver\n set Type = direct\nend\n"
    "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
    " set Relative increment tolerance = 1e-12\n set Absolute residual tolerance = 1e-14\nend\n"
    "subsection Stage settle\n set End time = 1\n set Number of steps = 1\nend\n";

  /** Ring force and the simulation, run on @p comm. */
  double
  run(Simulation &sim)
  {
    sim.mesh_builder = tube_and_ring;
    sim.setup();
    // Predeform the ring: its stress-free radius grows by 2 %.
    sim.system().change_reference_configuration(1, [](const Point<3> &X) {
      return Point<3>(1.02 * X[0], 1.02 * X[1], X[2]);
    });
    sim.run_stage(0);
    return test_tools::coupling<contact::MortarTying>(sim, "tie")
      .normal_force({}, sim.system().mpi_communicator);
  }
} // namespace

TEST(TiedTubeRing, SameRingForceOnOneAndTwoRanks)
{
  Simulation   parallel(MPI_COMM_WORLD, case_text, true);
  const double f_parallel = run(parallel);
  Simulation   serial(MPI_COMM_SELF, case_text, true);
  const double f_serial = run(serial);
  const double diff     = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  const double u_max    = parallel.system().max_displacement();
  if (root())
    std::cout << "ranks " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << ": ring force " << std::setprecision(12) << f_parallel
              << " N (1 rank " << f_serial << " N), relative difference "
              << std::abs(f_parallel - f_serial) / std::abs(f_serial)
              << ", max |u_N - u_1| / max |u_1| = " << diff << ", max |u| "
              << u_max << " mm" << '\n';
  // The ring pushes the tube outwards: the tie force on the tube (slave)
  // points away from the ring.
  EXPECT_GT(f_serial, 0.);
  EXPECT_LT(std::abs(f_parallel - f_serial), 1e-8 * std::abs(f_serial));
  EXPECT_LT(diff, 1e-8);
  // The tube is much softer (c 5 vs 50 MPa, 0.1 vs 0.5 mm): the ring keeps
  // most of its 2 % (0.2 mm): the tube moves out by a good part of it.
  EXPECT_GT(u_max, 0.05);
  EXPECT_LT(u_max, 0.2);
}
