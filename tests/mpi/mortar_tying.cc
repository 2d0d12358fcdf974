// Issue 6, acceptance 1 and 6: mortar tying of two blocks with non-matching
// meshes passes the patch test (constant stress on both sides to 1e-8), stays
// tied when one block's reference configuration changes (stent
// predeformation, METHOD 4.2), and gives the same result on 1 and 2 ranks.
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

  // Lower block [0,1]^2 x [0,1] (3 x 3 x 3 cells, body 1), upper block
  // [0,1]^2 x [1,2] (4 x 5 x 2 cells, body 2), interior nodes moved so the
  // cells are distorted. Boundary ids: x = 0: 1, y = 0: 2, z = 0: 3,
  // z = 2: 4, lower top (master): 5, upper bottom (slave): 6, others 0.
  // Rollers on x = 0, y = 0 (both blocks) and z = 0 and a dead traction on
  // z = 2 admit the homogeneous uniaxial state; with a penalty tie the upper
  // block is that state shifted by the constant jump P_zz / eps, which Q1
  // represents exactly, so any non-constant stress is an error of the
  // mortar integrals.
  void
  two_blocks(Triangulation<3> &tria)
  {
    test_tools::make_blocks(
      tria,
      {{Point<3>(0, 0, 0), Point<3>(1, 1, 1), {3, 3, 3}, 1},
       {Point<3>(0, 0, 1), Point<3>(1, 1, 2), {4, 5, 2}, 2}},
      [](const Point<3> &X, unsigned int) {
        // Distort in the plane of the interface only where it keeps every
        // face plane: shift x and y as functions of z, z as a function of x, y
        // away from the block faces.
        Point<3>     p  = X;
        const double bx = X[0] * (1 - X[0]), by = X[1] * (1 - X[1]);
        const double zloc = X[2] < 1. + 1e-12 ? X[2] : X[2] - 1.;
        const double bz   = zloc * (1 - zloc);
        p[0] += 0.3 * bx * bz * (1 + X[1]);
        p[1] += 0.25 * by * bz * (2 - X[0]);
        p[2] += 0.2 * bx * by * bz * 4.;
        return p;
      });
    test_tools::set_boundary_ids(
      tria, [](const Point<3> &c, types::material_id m) -> types::boundary_id {
        if (std::abs(c[0]) < 1e-12)
          return 1;
        if (std::abs(c[1]) < 1e-12)
          return 2;
        if (std::abs(c[2]) < 1e-12)
          return 3;
        if (std::abs(c[2] - 2.) < 1e-12)
          return 4;
        if (std::abs(c[2] - 1.) < 1e-12)
          return m == 1 ? 5 : 6;
        return 0;
      });
  }

  std::string
  case_text(const std::string &solver, const bool second_stage = false)
  {
    return std::string(
             "set Bodies = lower, upper\nset Loads = top\nset Couplings = tie\n") +
           (second_stage ?
              "set Stages = load, after predeformation\n"
              "subsection Stage after predeformation\n set End time = 1.5\n set Number of steps = 2\nend\n" :
              "set Stages = load\n") +
           "set Output interval = 0\nset Verbose = false\nset Output directory = tying_out\n"
           "subsection Body lower\n set Material id = 1\n subsection neo-Hooke\n  set c = 0.5\n"
           "  set beta = 2\n end\nend\n"
           "subsection Body upper\n set Material id = 2\n subsection neo-Hooke\n  set c = 0.5\n"
           "  set beta = 2\n end\nend\n"
           "subsection Load top\n set Type = traction\n set Boundary ids = 4\n set Value = 0.2*t\n"
           " set Unit = MPa\n set Direction = 0, 0, 1\nend\n"
           "subsection Coupling tie\n set Type = mortar tying\n set Slave surface = 6\n"
           " set Master surface = 5\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 1: x, 2: y, 3: z\nend\n"
           "subsection Linear solver\n set Type = " +
           solver +
           "\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-13\n"
           " set Relative increment tolerance = 1e-13\n set Absolute residual tolerance = 1e-15\nend\n"
           "subsection Stage load\n set End time = 1\n set Number of steps = 2\nend\n";
  }

  /** max |sigma - sigma_mean| / |sigma_mean| per body over all ranks, and the
   * mean. */
  std::map<int, std::pair<double, SymmetricTensor<2, 3>>>
  stress_spread(Simulation &sim)
  {
    std::map<int, std::vector<SymmetricTensor<2, 3>>> by_body;
    SolidSystem<3>                                   &s = sim.system();
    FEValues<3> fe_values(s.reference_mapping(),
                          s.fe,
                          s.quadrature,
                          update_quadrature_points);
    // for_each_point does not say the body: find it by position (blocks are z <
    // 1 and z > 1).
    test_tools::for_each_point(s,
                               [&](const SymmetricTensor<2, 3> &sigma,
                                   const Point<3>              &X) {
                                 by_body[X[2] < 1. ? 1 : 2].push_back(sigma);
                               });
    std::map<int, std::pair<double, SymmetricTensor<2, 3>>> out;
    for (int b = 1; b <= 2; ++b)
      {
        SymmetricTensor<2, 3> sum;
        for (const auto &t : by_body[b])
          sum += t;
        const double n =
          Utilities::MPI::sum(static_cast<double>(by_body[b].size()),
                              MPI_COMM_WORLD);
        SymmetricTensor<2, 3> mean;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            mean[i][j] = Utilities::MPI::sum(sum[i][j], MPI_COMM_WORLD) / n;
        double spread = 0.;
        for (const auto &t : by_body[b])
          spread = std::max(spread, (t - mean).norm());
        out[b] = {Utilities::MPI::max(spread, MPI_COMM_WORLD) / mean.norm(),
                  mean};
      }
    return out;
  }

  /** Largest distance between coincident slave and master interface nodes (by
   * mesh position). */
  double
  interface_jump(Simulation &sim)
  {
    SolidSystem<3> &s = sim.system();
    // Nodes of both blocks on z = 1 at the same mesh position (the blocks'
    // common edge and corner lines x, y in {0, 1} and coincident grid points).
    std::map<std::pair<long, long>, std::map<int, Point<3>>> at;
    for (const auto &n : s.nodes)
      if (n.owned && std::abs(n.mesh_position[2] - 1.) < 1e-12)
        at[{std::lround(n.mesh_position[0] * 1e9),
            std::lround(n.mesh_position[1] * 1e9)}][n.body] =
          s.current_position(n);
    // Gather per key across ranks: send both bodies' points of common keys.
    double              jump = 0.;
    std::vector<double> mine;
    for (const auto &e : at)
      for (const auto &b : e.second)
        {
          mine.push_back(e.first.first);
          mine.push_back(e.first.second);
          mine.push_back(b.first);
          for (unsigned int d = 0; d < 3; ++d)
            mine.push_back(b.second[d]);
        }
    const auto all = Utilities::MPI::all_gather(MPI_COMM_WORLD, mine);
    std::map<std::pair<long, long>, std::map<int, Point<3>>> merged;
    for (const auto &v : all)
      for (std::size_t k = 0; k + 6 <= v.size(); k += 6)
        merged[{std::lround(v[k]), std::lround(v[k + 1])}]
              [static_cast<int>(v[k + 2])] =
                Point<3>(v[k + 3], v[k + 4], v[k + 5]);
    for (const auto &e : merged)
      if (e.second.size() == 2)
        jump = std::max(jump, e.second.at(1).distance(e.second.at(2)));
    return jump;
  }
} // namespace

TEST(MortarTying, NonMatchingPatchTestGivesConstantStress)
{
  Simulation sim(MPI_COMM_WORLD, case_text("direct"), true);
  sim.mesh_builder = two_blocks;
  sim.run();
  const auto   spread = stress_spread(sim);
  const double jump   = interface_jump(sim);
  if (root())
    for (const auto &b : spread)
      std::cout << "body " << b.first
                << ": max |sigma - mean| / |mean| = " << b.second.first
                << "  sigma_zz = " << b.second.second[2][2] << " MPa" << '\n';
  if (root())
    std::cout << "largest jump between coincident interface nodes: " << jump
              << " mm" << '\n';
  for (const auto &b : spread)
    EXPECT_LT(b.second.first, 1e-8);
  // Both blocks carry the same stress (same law, same traction).
  EXPECT_LT((spread.at(1).second - spread.at(2).second).norm() /
              spread.at(1).second.norm(),
            1e-8);
  // The penalty jump is t / eps = 0.2 MPa x h / (100 E): far below the element
  // size.
  EXPECT_LT(jump, 1e-3);
  EXPECT_GT(sim.history().back().max_displacement, 1e-2);
}

TEST(MortarTying, TiedCurrentPositionsStayTiedAfterAReferenceChange)
{
  Simulation sim(MPI_COMM_WORLD, case_text("direct", true), true);
  sim.mesh_builder = two_blocks;
  sim.run_stage(0);
  const double jump_before = interface_jump(sim);
  // Predeform the upper block: its stress-free reference grows by 5 % in x
  // and y (about the roller planes); the current configuration stays, then
  // equilibrium.
  sim.system().change_reference_configuration(2, [](const Point<3> &X) {
    return Point<3>(1.05 * X[0], 1.05 * X[1], X[2]);
  });
  sim.run_stage(1);
  const double jump_after = interface_jump(sim);
  const auto   spread     = stress_spread(sim);
  if (root())
    std::cout << "jump before " << jump_before
              << " mm, after the reference change " << jump_after
              << " mm; stress spread in the upper block " << spread.at(2).first
              << '\n';
  // The blocks stay tied: the jump stays at the penalty level, far below the
  // 5 % mismatch (0.05 mm at x = 1) the predeformation would open if untied.
  EXPECT_LT(jump_after, 2e-3);
  // The predeformed block is no longer homogeneous (it is restrained by the
  // lower one).
  EXPECT_GT(spread.at(2).first, 1e-3);
}

TEST(MortarTying, SameResultOnOneAndTwoRanks)
{
  Simulation parallel(MPI_COMM_WORLD, case_text("AMG-GMRES"), true);
  parallel.mesh_builder = two_blocks;
  parallel.run();
  Simulation serial(MPI_COMM_SELF, case_text("AMG-GMRES"), true);
  serial.mesh_builder = two_blocks;
  serial.run();
  const double diff = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "ranks: " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << "  max |u_N - u_1| / max |u_1| = " << diff << '\n';
  EXPECT_LT(diff, 1e-8);
}
