// The Morpher gives every rank the same targets for the nodes it holds as a
// serial run with all nodes, also when the guard (E11) acts (it needs the
// largest node radius per set over all ranks). Run on 1 and 2 ranks.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <morphing/arc_line_curve.h>
#include <morphing/morpher.h>
#include <morphing/tube_mesh.h>

#include <cmath>

using namespace dealii;
using namespace evar;

TEST(MorpherRanksTest, TargetsIndependentOfTheNumberOfRanks)
{
  const MPI_Comm     comm   = MPI_COMM_WORLD;
  const unsigned int rank   = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n_rank = Utilities::MPI::n_mpi_processes(comm);

  // A bend tighter than eps_r times the tube radius: the guard acts.
  ArcLineCurve c(Point<3>(),
                 Tensor<1, 3>({1., 0.5, 0.8}),
                 Tensor<1, 3>({0., 0., 1.}));
  c.add_line(0.3);
  c.add_arc(0.05 * numbers::PI / 2., numbers::PI / 2., 0.3);
  c.add_line(0.3);
  Triangulation<3> tube;
  make_tube_mesh(tube, c.length(), 0.045, 0.05, 16, 1, 80);
  const auto           &X = tube.get_vertices();
  const unsigned int    n = 240;
  std::vector<Point<3>> xi(n);
  for (unsigned int j = 0; j < n; ++j)
    xi[j] = Point<3>(0, 0, c.length() * j / (n - 1.));
  const ControlCurve     C_I(xi), C_T = c.sample(n);
  const MorphingSchedule schedule("xi", "0.002*xi", "0");

  // Serial reference with all nodes.
  std::vector<Morpher::NodeId> all_ids(X.size());
  for (unsigned int i = 0; i < X.size(); ++i)
    all_ids[i] = i;
  Morpher serial(
    MorpherParameters(), C_I, C_T, schedule, all_ids, X, MPI_COMM_SELF);

  // This rank's nodes: the inner-wall nodes of the axial layers k with
  // k mod n_ranks = rank and the outer-wall nodes of the layers with
  // (k + 1) mod n_ranks = rank. On 2 ranks every set's outermost node (which
  // the guard needs) lives on the other rank than its inner nodes, and each
  // rank has empty sets where the other has nodes; the union is all nodes.
  std::vector<Morpher::NodeId> ids;
  std::vector<Point<3>>        x;
  const double                 layer = c.length() / 80.;
  for (unsigned int i = 0; i < X.size(); ++i)
    {
      const unsigned int k     = std::lround(X[i][2] / layer);
      const bool         outer = std::hypot(X[i][0], X[i][1]) > 0.0475;
      if ((outer ? k + 1 : k) % n_rank == rank)
        {
          ids.push_back(i);
          x.push_back(X[i]);
        }
    }
  Morpher parallel(MorpherParameters(), C_I, C_T, schedule, ids, x, comm);

  // The guard acts on C_T at set-up (default) and, with that switched off,
  // at the pseudo-times: both need the radii of all ranks.
  MorpherParameters per_step;
  per_step.guard_target_curve = false;
  Morpher serial_per_step(
    per_step, C_I, C_T, schedule, all_ids, X, MPI_COMM_SELF);
  Morpher parallel_per_step(per_step, C_I, C_T, schedule, ids, x, comm);
  EXPECT_GT(serial.target_guard_result().n_sweeps, 0u);

  unsigned int max_sweeps = 0;
  for (unsigned int step = 1; step <= 10; ++step)
    {
      serial.advance_to(step / 10.);
      parallel.advance_to(step / 10.);
      serial_per_step.advance_to(step / 10.);
      parallel_per_step.advance_to(step / 10.);
      max_sweeps =
        std::max(max_sweeps, serial_per_step.guard_result().n_sweeps);
      // Bitwise equal: the same operations on the same data once the
      // per-set radii are reduced over the ranks. Tolerance 0 on purpose.
      for (const auto &[id, target] : parallel.target_positions())
        EXPECT_EQ(target.distance(serial.target_position(id)), 0.) << id;
      for (const auto &[id, target] : parallel_per_step.target_positions())
        EXPECT_EQ(target.distance(serial_per_step.target_position(id)), 0.)
          << id;
    }
  EXPECT_GT(max_sweeps, 0u)
    << "the guard must act for this test to mean something";
}
