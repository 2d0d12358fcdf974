// The generators fill a parallel::distributed::Triangulation like a serial
// one, and the mesh statistics do not depend on the number of ranks.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <gtest/gtest.h>
#include <modules/core/geometry_ids.h>

#include "../unit/mesh_test_utilities.h"

using namespace evar;

TEST(MeshParallel, DistributedStatisticsEqualSerial)
{
  const auto serial =
    mesh_testing::build_and_measure(mesh_testing::preset("demo"));

  const auto geometry =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  geometry.create_triangulation(tria);
  EXPECT_EQ(tria.n_global_active_cells(), geometry.coarse_mesh().cells.size());
  const MeshStatistics parallel =
    measure_mesh(tria, geometry.measurement_input());

  ASSERT_EQ(parallel.rows.size(), serial.stats.rows.size());
  for (unsigned int i = 0; i < parallel.rows.size(); ++i)
    {
      EXPECT_EQ(parallel.rows[i].first, serial.stats.rows[i].first);
      // Counts, minima and maxima are exact; sums differ by the order of
      // floating point additions over ranks: 1e-10 relative.
      EXPECT_NEAR(parallel.rows[i].second,
                  serial.stats.rows[i].second,
                  1e-10 * std::max(1., std::abs(serial.stats.rows[i].second)))
        << parallel.rows[i].first;
    }
}

TEST(MeshParallel, BodyIdsSurviveDistribution)
{
  const auto geometry =
    mesh_testing::make_builder(mesh_testing::preset("demo")).build();
  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  geometry.create_triangulation(tria);
  std::map<types::material_id, double> local;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
      local[cell->material_id()] += 1.;
  std::map<types::material_id, double> expected;
  for (const auto &c : geometry.coarse_mesh().cells)
    expected[c.material_id] += 1.;
  for (const auto &[body, n] : expected)
    EXPECT_EQ(Utilities::MPI::sum(local[body], MPI_COMM_WORLD), n)
      << body_name(body);
}
