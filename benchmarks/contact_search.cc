// Benchmark (not a test): cost per Newton iteration of the mortar contact's
// search + exchange (MortarInterface::prepare: slave faces, bounding boxes,
// master faces to the ranks that need them, R-tree pairs) and of its
// evaluation (MortarContact::assemble: segments, AD residual and tangent,
// writing rows) against the number of slave faces: an upper block of n x n
// slave faces pressed (u_z = -1e-4 mm, all faces active) on a lower block of
// (3n/4) x (3n/4) master faces, n = 16, 32, 64; and for comparison the whole
// system assembly (cells + contact). Google Benchmark's table; the counter
// "slave_faces/s" is the number to compare across sizes.
//   build/benchmarks/contact_search            (or mpirun -np 2 ...)
#include <deal.II/base/mpi.h>

#include <benchmark/benchmark.h>
#include <contact/mortar_contact.h>
#include <modules/solver/simulation.h>

#include <map>
#include <memory>

#include "../tests/contact_test_tools.h"

using namespace dealii;
using namespace evar;

namespace
{
  struct Case
  {
    std::unique_ptr<Simulation> sim;
    AffineConstraints<double>   none;
  };

  // Cleared in main() before MPI ends (Trilinos objects must go first).
  std::map<unsigned int, Case> cases;

  Case &
  get_case(const unsigned int n)
  {
    auto it = cases.find(n);
    if (it != cases.end())
      return it->second;
    const std::string text =
      "set Bodies = lower, upper\nset Couplings = contact\nset Output interval = 0\nset Verbose = false\n"
      "set Output directory = contact_search_out\n"
      "subsection Body lower\n set Material id = 1\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 2\n"
      " end\nend\n"
      "subsection Body upper\n set Material id = 2\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 2\n"
      " end\nend\n"
      "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 2\n"
      " set Master surface = 1\nend\n";
    Case &c = cases[n];
    c.sim   = std::make_unique<Simulation>(MPI_COMM_WORLD, text, true);
    const unsigned int m = 3 * n / 4;
    c.sim->mesh_builder  = [n, m](Triangulation<3> &tria) {
      test_tools::make_blocks(
        tria,
        {{Point<3>(0, 0, 0), Point<3>(1, 1, 0.25), {m, m, 1}, 1},
         {Point<3>(0, 0, 0.25), Point<3>(1, 1, 0.5), {n, n, 1}, 2}});
      test_tools::set_boundary_ids(
        tria,
        [](const Point<3> &x, types::material_id mat) -> types::boundary_id {
          if (std::abs(x[2] - 0.25) < 1e-12)
            return mat == 1 ? 1 : 2;
          return 0;
        });
    };
    c.sim->setup();
    SolidSystem<3>               &s = c.sim->system();
    TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, s.mpi_communicator);
    for (const auto &node : s.nodes)
      if (node.owned && node.body == 2)
        u[node.dofs[2]] = -1e-4;
    u.compress(VectorOperation::insert);
    s.set_solution(u);
    c.none.reinit(s.locally_relevant_dofs);
    c.none.close();
    // One assembly so that the pattern holds the pairs of this state.
    s.assemble({}, {}, c.none, c.none, true);
    return c;
  }

  contact::MortarContact &
  coupling(Case &c)
  {
    return dynamic_cast<contact::MortarContact &>(
      *c.sim->system().couplings[0]);
  }

  void
  slave_faces_counter(benchmark::State &state, const unsigned int n)
  {
    state.counters["slave_faces"] = n * n;
    state.counters["slave_faces/s"] =
      benchmark::Counter(double(n * n) * state.iterations(),
                         benchmark::Counter::kIsRate);
  }

  void
  prepare(benchmark::State &state)
  {
    const unsigned int n = state.range(0);
    Case              &c = get_case(n);
    SolidSystem<3>    &s = c.sim->system();
    for (auto _ : state)
      benchmark::DoNotOptimize(coupling(c).prepare(s, c.none));
    slave_faces_counter(state, n);
  }

  void
  evaluate(benchmark::State &state)
  {
    const unsigned int n = state.range(0);
    Case              &c = get_case(n);
    SolidSystem<3>    &s = c.sim->system();
    coupling(c).prepare(s, c.none);
    for (auto _ : state)
      benchmark::DoNotOptimize(coupling(c).assemble(
        s, c.none, c.none, &s.system_matrix, s.system_rhs, s.residual));
    slave_faces_counter(state, n);
    state.counters["active_points"] = coupling(c).points().size();
  }

  void
  system_assembly(benchmark::State &state)
  {
    const unsigned int n = state.range(0);
    Case              &c = get_case(n);
    SolidSystem<3>    &s = c.sim->system();
    for (auto _ : state)
      benchmark::DoNotOptimize(s.assemble({}, {}, c.none, c.none, true));
    slave_faces_counter(state, n);
  }
} // namespace

BENCHMARK(prepare)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(evaluate)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(system_assembly)
  ->Arg(16)
  ->Arg(32)
  ->Arg(64)
  ->Unit(benchmark::kMillisecond);

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  cases.clear();
  return 0;
}
