// Issue 4, acceptance 6: the morphing maps on a tube meshed in the core.
// m reproduces the purely geometric morph node by node on any number of
// ranks; releasing every set leaves no constrained node; M applied to the
// reference of a free tube (radius change) leaves it stress-free.
#include <deal.II/base/mpi.h>

#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>
#include <modules/core/tensor_utilities.h>
#include <modules/solver/simulation.h>
#include <morphing/morphing_operator.h>
#include <morphing/tube_mesh.h>

#include <cmath>
#include <iostream>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double length = 10., r_in = 1., r_out = 1.2, bend_radius = 8.;

  void
  tube(Triangulation<3> &tria)
  {
    make_tube_mesh(tria, length, r_in, r_out, 16, 1, 20);
  }

  ControlCurve
  straight(const unsigned int n)
  {
    std::vector<Point<3>> p;
    for (unsigned int j = 0; j < n; ++j)
      p.emplace_back(0., 0., length * j / (n - 1));
    return ControlCurve(p);
  }

  // An arc of the same length in the x-z plane, leaving the origin along z.
  ControlCurve
  arc(const unsigned int n)
  {
    std::vector<Point<3>> p;
    for (unsigned int j = 0; j < n; ++j)
      {
        const double phi = length * j / (n - 1) / bend_radius;
        p.emplace_back(bend_radius * (1. - std::cos(phi)),
                       0.,
                       bend_radius * std::sin(phi));
      }
    return ControlCurve(p);
  }

  std::string
  case_text(const std::string &loads)
  {
    return "set Bodies = tube\nset Loads = " + loads +
           "\nset Stages = morph\nset Output interval = 0\nset Verbose = false\n"
           "set Output directory = morphing_operator_out\n"
           "subsection Body tube\n subsection neo-Hooke\n  set c = 1\n  set beta = 1\n end\nend\n" +
           (loads.empty() ?
              std::string() :
              "subsection Load springs\n set Type = robin spring\n set Boundary ids = 0\n"
              " set Value = 1e-3\n set Unit = MPa/mm\nend\n") +
           "subsection Linear solver\n set Type = direct\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Absolute residual tolerance = 1e-13\nend\n"
           "subsection Stage morph\n set End time = 1\n set Number of steps = 4\nend\n";
  }
} // namespace

TEST(MorphingOperator, MapOnCurrentConfigurationReproducesGeometricMorph)
{
  Simulation sim(MPI_COMM_WORLD, case_text(""), true);
  sim.mesh_builder = tube;
  sim.setup();
  const MorphingSchedule schedule("xi", "0", "0");
  MorphingOperator       op(
    sim.system(), 0, MorpherParameters(), straight(41), arc(41), schedule);
  sim.constraint_provider =
    [&](const double t, std::map<types::global_dof_index, double> &targets) {
      op.add_dirichlet_targets(t, targets);
    };
  sim.run();

  // Independent purely geometric morph of every mesh vertex, serially.
  Triangulation<3> serial;
  tube(serial);
  std::vector<Morpher::NodeId> ids;
  for (unsigned int v = 0; v < serial.n_vertices(); ++v)
    ids.push_back(v);
  Morpher geometric(MorpherParameters(),
                    straight(41),
                    arc(41),
                    schedule,
                    ids,
                    serial.get_vertices());
  for (unsigned int k = 1; k <= 4; ++k)
    geometric.advance_to(0.25 * k); // the same pseudo-time path as the FE run
  std::map<std::tuple<long, long, long>, Point<3>> expected;
  for (unsigned int v = 0; v < serial.n_vertices(); ++v)
    {
      const Point<3> &X                   = serial.get_vertices()[v];
      expected[{std::lround(X[0] * 1e9),
                std::lround(X[1] * 1e9),
                std::lround(X[2] * 1e9)}] = geometric.target_position(v);
    }

  double worst = 0.;
  for (const auto &n : sim.system().nodes)
    if (n.owned)
      {
        const Point<3> &X  = n.mesh_position;
        const auto      it = expected.find({std::lround(X[0] * 1e9),
                                            std::lround(X[1] * 1e9),
                                            std::lround(X[2] * 1e9)});
        ASSERT_TRUE(it != expected.end());
        worst = std::max(worst,
                         sim.system().current_position(n).distance(it->second));
      }
  worst = Utilities::MPI::max(worst, MPI_COMM_WORLD);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "ranks " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << ": max |x_FE - x_morph| = " << worst << " mm\n";
  // Prescribed exactly (one Newton correction of a diagonal system): round-off.
  EXPECT_LT(worst, 1e-12);
}

TEST(MorphingOperator, ReleasingAllSetsLeavesNoConstrainedNode)
{
  Simulation sim(MPI_COMM_WORLD, case_text(""), true);
  sim.mesh_builder = tube;
  sim.setup();
  MorphingOperator                          op(sim.system(),
                      0,
                      MorpherParameters(),
                      straight(41),
                      straight(41),
                      MorphingSchedule("0", "0", "xi"));
  std::map<types::global_dof_index, double> half, all;
  op.add_dirichlet_targets(0.5, half);
  op.add_dirichlet_targets(1.0, all);
  const unsigned int n_half =
    Utilities::MPI::sum(static_cast<unsigned int>(half.size()), MPI_COMM_WORLD);
  const unsigned int n_all =
    Utilities::MPI::sum(static_cast<unsigned int>(all.size()), MPI_COMM_WORLD);
  EXPECT_GT(n_half, 0u);
  EXPECT_EQ(n_all, 0u);
}

TEST(MorphingOperator, MapOnReferenceLeavesFreeTubeStressFree)
{
  // Soft springs only remove the rigid-body modes; at the stress-free
  // solution u = 0 they carry nothing.
  Simulation sim(MPI_COMM_WORLD, case_text("springs"), true);
  sim.mesh_builder = tube;
  sim.setup();
  MorphingOperator op(sim.system(),
                      0,
                      MorpherParameters(),
                      straight(41),
                      straight(41),
                      MorphingSchedule("0", "0.2*xi", "0"));
  op.apply_to_reference(1.0);
  EXPECT_GT(sim.system().max_displacement(),
            0.19); // the reference moved, x did not
  sim.run();
  double vm = 0.;
  test_tools::for_each_point(sim.system(),
                             [&](const SymmetricTensor<2, 3> &s,
                                 const Point<3> &) {
                               vm = std::max(vm, von_mises(s));
                             });
  vm                 = Utilities::MPI::max(vm, MPI_COMM_WORLD);
  const double u_max = sim.system().max_displacement();
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "free tube after M (dr = 0.2 mm): max von Mises " << vm
              << " MPa, max |u| " << u_max << " mm\n";
  // c = 1 MPa: stress-free to the Newton tolerance.
  EXPECT_LT(vm, 1e-8);
  EXPECT_LT(u_max, 1e-8);
}
