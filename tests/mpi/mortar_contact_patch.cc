// Issue 6, acceptance 2, 4 (block friction) and 6: the frictionless contact
// patch test on non-matching meshes transmits a uniform pressure; a pressed
// block stays stuck below mu N and slides with a tangential force of mu N
// above it; 1 and 2 ranks agree.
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

  // Lower block [-m,1+m] x [0,1] x [0,H] (body 1), upper block [0,1]^2 x [H,2H]
  // (body 2), non-matching, touching at z = H with zero gap. Ids: x = 0: 1,
  // y = 0: 2, z = 0: 3, z = 2H: 4, lower top (master): 5, upper bottom
  // (slave): 6, upper x = 0 face: 7, x = 1: 8, y = 1: 9.
  void
  two_blocks(Triangulation<3> &tria,
             const double      H,
             const double      lower_margin = 0.)
  {
    test_tools::make_blocks(
      tria,
      {{Point<3>(-lower_margin, 0, 0),
        Point<3>(1 + lower_margin, 1, H),
        {3 + 4 * static_cast<unsigned int>(lower_margin > 0), 3, 2},
        1},
       {Point<3>(0, 0, H), Point<3>(1, 1, 2 * H), {4, 5, 2}, 2}});
    test_tools::set_boundary_ids(
      tria, [H](const Point<3> &c, types::material_id m) -> types::boundary_id {
        if (std::abs(c[0]) < 1e-12)
          return m == 1 ? 1 : 7;
        if (std::abs(c[1]) < 1e-12)
          return 2;
        if (std::abs(c[0] - 1.) < 1e-12)
          return 8;
        if (std::abs(c[1] - 1.) < 1e-12)
          return 9;
        if (std::abs(c[2]) < 1e-12)
          return 3;
        if (std::abs(c[2] - 2. * H) < 1e-12)
          return 4;
        if (std::abs(c[2] - H) < 1e-12)
          return m == 1 ? 5 : 6;
        return 0;
      });
  }
  void
  cube_blocks(Triangulation<3> &tria)
  {
    two_blocks(tria, 1.);
  }
  // Flat blocks for friction: the overturning moment of a shear load on the
  // top, and with it the variation of the contact pressure, stays small; the
  // lower block is longer (x in [-0.5, 1.5]) so the sliding block never
  // overhangs its edge.
  void
  flat_blocks(Triangulation<3> &tria)
  {
    two_blocks(tria, 0.25, 0.5);
  }
  // For the stick case: equal footprints, so that pressing (Poisson ratio
  // ~0) moves no interface point sideways and the block, held in x by
  // friction alone, starts from a state without slip.
  void
  flat_blocks_equal(Triangulation<3> &tria)
  {
    two_blocks(tria, 0.25, 0.);
  }

  std::string
  blocks_text(const std::string &loads,
              const std::string &coupling,
              const std::string &dirichlet,
              const std::string &solver,
              const std::string &stages,
              const std::string &lower_law,
              const std::string &upper_law)
  {
    return "set Bodies = lower, upper\nset Couplings = contact\nset Output interval = 0\n"
           "set Verbose = false\nset Output directory = contact_patch_out\n"
           "subsection Body lower\n set Material id = 1\n subsection neo-Hooke\n" +
           lower_law +
           " end\nend\n"
           "subsection Body upper\n set Material id = 2\n subsection neo-Hooke\n" +
           upper_law + " end\nend\n" + loads +
           "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 6\n"
           " set Master surface = 5\n" +
           coupling +
           "end\n"
           "subsection Dirichlet boundary conditions\n" +
           dirichlet +
           "end\n"
           "subsection Linear solver\n set Type = " +
           solver +
           "\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Relative increment tolerance = 1e-12\n set Absolute residual tolerance = 1e-14\n"
           " set Maximum iterations = 30\nend\n" +
           stages;
  }

  // Frictionless, different materials, rollers on the four sides (confined
  // compression) and a dead pressure on the top: the homogeneous uniaxial
  // strain state of each block, the upper shifted down by the uniform
  // penetration p / eps, is the exact solution.
  std::string
  patch_text(const std::string &solver)
  {
    return blocks_text(
      "set Loads = top\nsubsection Load top\n set Type = traction\n set Boundary ids = 4\n"
      " set Value = -0.05*t\n set Unit = MPa\n set Direction = 0, 0, 1\nend\n",
      "",
      " set Fixed components = 1: x, 7: x, 8: x, 2: y, 9: y, 3: z\n",
      solver,
      "set Stages = load\nsubsection Stage load\n set End time = 1\n"
      " set Number of steps = 2\nend\n",
      "  set c = 0.5\n  set beta = 2\n",
      "  set c = 0.3\n  set beta = 0.5\n");
  }

  // Friction: pressed by a dead pressure, then the upper block's x = 0 face
  // is pushed (prescribed u_x) or loaded by a dead shear traction on its top.
  std::string
  friction_text(const std::string &solver,
                const bool         push,
                const double       shear_ratio)
  {
    const double p0 = 0.05, mu = 0.3;
    std::string  loads =
      "set Loads = press" + std::string(push ? "" : ", shear") +
      "\nsubsection Load press\n set Type = traction\n set Boundary ids = 4\n"
      " set Value = -" +
      std::to_string(p0) +
      "*min(t, 1)\n set Unit = MPa\n set Direction = 0, 0, 1\nend\n";
    if (!push)
      loads +=
        "subsection Load shear\n set Type = traction\n set Boundary ids = 4\n set Value = " +
        std::to_string(shear_ratio * mu * p0) +
        "*max(t - 1, 0)\n set Unit = MPa\n set Direction = 1, 0, 0\nend\n";
    const std::string dirichlet =
      " set Fixed components = 3: xyz, 2: y\n" +
      std::string(
        push ?
          " set Prescribed boundary ids = 7\n set Prescribed components = x\n"
          " set Prescribed displacement = 0.1*max(t - 1, 0); 0; 0\n" :
          "");
    return blocks_text(
      loads,
      " set Friction coefficient = 0.3\n",
      dirichlet,
      solver,
      "set Stages = press, shear\nsubsection Stage press\n set End time = 1\n"
      " set Number of steps = 2\nend\nsubsection Stage shear\n set End time = 2\n"
      " set Number of steps = 10\nend\n",
      "  set c = 0.5\n  set beta = 1e-6\n",
      "  set c = 0.5\n  set beta = 1e-6\n");
  }
} // namespace

TEST(MortarContact, PatchTestTransmitsUniformPressure)
{
  Simulation sim(MPI_COMM_WORLD, patch_text("direct"), true);
  sim.mesh_builder = cube_blocks;
  sim.run();
  const auto &c   = test_tools::coupling(sim, "contact");
  double      sum = 0., n = 0.;
  for (const auto &p : c.points())
    {
      sum += p.pressure;
      n += 1.;
    }
  const double n_total = Utilities::MPI::sum(n, MPI_COMM_WORLD);
  const double mean    = Utilities::MPI::sum(sum, MPI_COMM_WORLD) / n_total;
  double       spread  = 0.;
  for (const auto &p : c.points())
    spread = std::max(spread, std::abs(p.pressure - mean));
  spread                   = Utilities::MPI::max(spread, MPI_COMM_WORLD) / mean;
  const double force       = c.normal_force({}, MPI_COMM_WORLD);
  const double penetration = c.max_penetration(MPI_COMM_WORLD);
  if (root())
    std::cout << "contact nodes " << n_total << ", mean pressure " << mean
              << " MPa, max |p - mean| / mean = " << spread << ", normal force "
              << force << " N, max penetration " << penetration << " mm"
              << '\n';
  EXPECT_LT(spread, 1e-6);
  // Dead load 0.05 MPa on the 1 mm^2 top: the contact carries it all.
  EXPECT_NEAR(force, 0.05, 1e-9);
}

TEST(MortarContact, BlockSticksBelowMuNAndSlidesAtMuN)
{
  // Shear traction of 0.3 mu N: every node sticks, the contact carries it.
  // (Both blocks have Poisson ratio ~0, so pressing alone makes no slip.)
  {
    Simulation sim(MPI_COMM_WORLD, friction_text("direct", false, 0.3), true);
    sim.mesh_builder = flat_blocks_equal;
    sim.run();
    const auto  &c        = test_tools::coupling(sim, "contact");
    unsigned int slipping = 0;
    for (const auto &p : c.points())
      {
        slipping += p.slip ? 1 : 0;
      }
    slipping             = Utilities::MPI::sum(slipping, MPI_COMM_WORLD);
    const Tensor<1, 3> f = c.total_force({}, MPI_COMM_WORLD);
    if (root())
      std::cout << "stick case: contact force on the block " << f
                << " N, slipping points " << slipping << '\n';
    EXPECT_EQ(slipping, 0u);
    EXPECT_NEAR(-f[0], 0.3 * 0.3 * 0.05, 1e-9);
    EXPECT_NEAR(-f[2], -0.05, 1e-9);
  }
  // Pushed by 0.1 mm (far beyond the elastic stick displacement): every
  // point slips and the tangential force is mu N.
  {
    Simulation sim(MPI_COMM_WORLD, friction_text("direct", true, 0.), true);
    sim.mesh_builder = flat_blocks;
    sim.run();
    const auto  &c        = test_tools::coupling(sim, "contact");
    unsigned int slipping = 0, n = 0;
    for (const auto &p : c.points())
      {
        slipping += p.slip ? 1 : 0;
        n += p.pressure > 0. ? 1 : 0;
      }
    slipping             = Utilities::MPI::sum(slipping, MPI_COMM_WORLD);
    n                    = Utilities::MPI::sum(n, MPI_COMM_WORLD);
    const Tensor<1, 3> f = c.total_force({}, MPI_COMM_WORLD);
    const double       N = c.normal_force({}, MPI_COMM_WORLD);
    if (root())
      std::cout << "slide case: contact force on the block " << f
                << " N, normal force " << N
                << " N, |F_x| / (mu F_z) = " << std::abs(f[0]) / (0.3 * f[2])
                << ", slipping " << slipping << " of " << n << " points"
                << '\n';
    EXPECT_EQ(slipping, n);
    // The tangential force on the block over its normal force: mu.
    EXPECT_NEAR(std::abs(f[0]) / (0.3 * f[2]), 1., 1e-2);
    EXPECT_LT(f[0], 0.); // friction on the block opposes the push
  }
}

TEST(MortarContact, SameResultOnOneAndTwoRanks)
{
  for (const bool push : {false, true})
    {
      Simulation parallel(MPI_COMM_WORLD,
                          friction_text("AMG-GMRES", push, 0.3),
                          true);
      parallel.mesh_builder = push ? flat_blocks : flat_blocks_equal;
      parallel.run();
      Simulation serial(MPI_COMM_SELF,
                        friction_text("AMG-GMRES", push, 0.3),
                        true);
      serial.mesh_builder = push ? flat_blocks : flat_blocks_equal;
      serial.run();
      const double diff = test_tools::relative_difference(parallel.system(),
                                                          serial.system(),
                                                          MPI_COMM_WORLD);
      if (root())
        std::cout << (push ? "slide" : "stick") << " case, ranks "
                  << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
                  << ": max |u_N - u_1| / max |u_1| = " << diff << '\n';
      EXPECT_LT(diff, 1e-8);
    }
}

namespace
{
  // Signorini (METHOD 4.3): the upper block (one cell thick, so every node is
  // on a prescribed face) is moved down as a rigid body; only the lower block
  // is unknown. Upper faces: bottom (slave) 6, all others 10.
  void
  signorini_blocks(Triangulation<3> &tria)
  {
    test_tools::make_blocks(
      tria,
      {{Point<3>(0, 0, 0), Point<3>(1, 1, 1), {3, 3, 2}, 1},
       {Point<3>(0, 0, 1), Point<3>(1, 1, 1.25), {4, 5, 1}, 2}});
    test_tools::set_boundary_ids(
      tria, [](const Point<3> &c, types::material_id m) -> types::boundary_id {
        if (m == 2)
          return std::abs(c[2] - 1.) < 1e-12 ? 6 : 10;
        if (std::abs(c[0]) < 1e-12)
          return 1;
        if (std::abs(c[1]) < 1e-12)
          return 2;
        if (std::abs(c[0] - 1.) < 1e-12)
          return 8;
        if (std::abs(c[1] - 1.) < 1e-12)
          return 9;
        if (std::abs(c[2]) < 1e-12)
          return 3;
        return 5; // lower top: master
      });
  }
} // namespace

TEST(MortarContact, SignoriniPrescribedSlaveLoadsOnlyTheMaster)
{
  const std::string text = blocks_text(
    "set Loads =\n",
    "",
    " set Fixed components = 1: x, 8: x, 2: y, 9: y, 3: z\n"
    " set Prescribed boundary ids = 6, 10\n set Prescribed components = xyz\n"
    " set Prescribed displacement = 0; 0; -0.01*t\n",
    "direct",
    "set Stages = load\nsubsection Stage load\n set End time = 1\n set Number of steps = 2\nend\n",
    "  set c = 0.5\n  set beta = 2\n",
    "  set c = 0.5\n  set beta = 2\n");
  Simulation sim(MPI_COMM_WORLD, text, true);
  sim.mesh_builder = signorini_blocks;
  sim.run();
  const auto &c     = test_tools::coupling(sim, "contact");
  double      p_sum = 0., n = 0.;
  for (const auto &p : c.points())
    {
      p_sum += p.pressure;
      n += 1.;
    }
  const double n_total = Utilities::MPI::sum(n, MPI_COMM_WORLD);
  const double p_mean  = Utilities::MPI::sum(p_sum, MPI_COMM_WORLD) / n_total;
  double       spread  = 0.;
  for (const auto &p : c.points())
    spread = std::max(spread, std::abs(p.pressure - p_mean));
  spread = Utilities::MPI::max(spread, MPI_COMM_WORLD) / p_mean;
  // The lower block carries the pressure as a homogeneous sigma_zz.
  double s_min = 1e300, s_max = -1e300;
  test_tools::for_each_point(sim.system(),
                             [&](const SymmetricTensor<2, 3> &sigma,
                                 const Point<3>              &X) {
                               if (X[2] < 1.)
                                 {
                                   s_min = std::min(s_min, sigma[2][2]);
                                   s_max = std::max(s_max, sigma[2][2]);
                                 }
                             });
  s_min              = Utilities::MPI::min(s_min, MPI_COMM_WORLD);
  s_max              = Utilities::MPI::max(s_max, MPI_COMM_WORLD);
  const double force = c.normal_force({}, MPI_COMM_WORLD);
  if (root())
    std::cout << "Signorini: " << n_total << " contact nodes, pressure "
              << p_mean << " MPa (max |p - mean| / mean " << spread
              << "), lower block sigma_zz in [" << s_min << ", " << s_max
              << "] MPa, normal force " << force << " N" << '\n';
  EXPECT_GT(p_mean, 1e-3);
  EXPECT_LT(spread, 1e-6);
  // Cauchy sigma_zz of the lower block against the contact pressure on the
  // (slightly compressed) interface: both are forces per current area.
  EXPECT_LT(std::abs(-s_min - p_mean) / p_mean, 1e-6);
  EXPECT_LT(std::abs(-s_max - p_mean) / p_mean, 1e-6);
}
