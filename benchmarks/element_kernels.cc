// Benchmark (not a test): residual + tangent assembly cost per element for
// each element technology (displacement Q1, F-bar, EAS) on a deformed 8x8x8
// unit block, neo-Hooke, one core; the solid-shell (which needs thin cells)
// and, for comparison, Q1 on the same block flattened to 1 x 1 x 0.1. F-bar,
// EAS and solid-shell twice: 'Tangent = analytic' (the default) and 'AD' (the
// Sacado reference). Prints Google Benchmark's table; the counter
// "elements/s" is the number to compare.
#include <deal.II/base/mpi.h>

#include <deal.II/grid/grid_generator.h>

#include <benchmark/benchmark.h>
#include <modules/core/solid_system.h>

#include <memory>

using namespace dealii;
using namespace evar;

namespace
{
  std::unique_ptr<SolidSystem<3>>
  make_system(const std::string &kernel,
              const double       thickness,
              const std::string &tangent)
  {
    auto             s = std::make_unique<SolidSystem<3>>(MPI_COMM_SELF, 1);
    Triangulation<3> mesh;
    GridGenerator::subdivided_hyper_rectangle(mesh,
                                              {8, 8, 8},
                                              Point<3>(),
                                              Point<3>(1, 1, thickness));
    s->create_triangulation(mesh);
    ParameterHandler prm;
    MaterialLawFactory<3>::declare_parameters(prm);
    Body<3> b;
    b.law    = MaterialLawFactory<3>::create("neo-Hooke", prm);
    b.law_ad = MaterialLawFactory<3>::create_ad("neo-Hooke", prm);
    if (tangent.empty())
      b.kernel = CellKernelFactory<3>::create(kernel);
    else
      {
        ParameterHandler kernel_prm;
        CellKernelFactory<3>::declare_parameters(kernel_prm);
        kernel_prm.enter_subsection(kernel);
        kernel_prm.set("Tangent", tangent);
        kernel_prm.leave_subsection();
        b.kernel = CellKernelFactory<3>::create(kernel, kernel_prm);
      }
    s->add_body(std::move(b));
    s->setup();
    TrilinosWrappers::MPI::Vector u(s->locally_owned_dofs, MPI_COMM_SELF);
    for (const auto &n : s->nodes)
      for (unsigned int d = 0; d < 3; ++d)
        u[n.dofs[d]] = 0.05 * n.mesh_position[(d + 1) % 3] * n.mesh_position[d];
    u.compress(VectorOperation::insert);
    s->set_solution(u);
    return s;
  }

  void
  assemble(benchmark::State  &state,
           const std::string &kernel,
           const double       thickness = 1.,
           const std::string &tangent   = "")
  {
    auto                      s = make_system(kernel, thickness, tangent);
    AffineConstraints<double> none(s->locally_relevant_dofs);
    none.close();
    for (auto _ : state)
      benchmark::DoNotOptimize(s->assemble({}, {}, none, none, true));
    state.counters["elements/s"] =
      benchmark::Counter(double(s->triangulation.n_active_cells()) *
                           state.iterations(),
                         benchmark::Counter::kIsRate);
  }
} // namespace

BENCHMARK_CAPTURE(assemble, displacement, std::string("displacement"))
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble, F_bar, std::string("F-bar"))
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble,
                  F_bar_AD,
                  std::string("F-bar"),
                  1.,
                  std::string("AD"))
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble, EAS, std::string("EAS"))
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble, EAS_AD, std::string("EAS"), 1., std::string("AD"))
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble, displacement_thin, std::string("displacement"), 0.1)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble, solid_shell_thin, std::string("solid-shell"), 0.1)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(assemble,
                  solid_shell_thin_AD,
                  std::string("solid-shell"),
                  0.1,
                  std::string("AD"))
  ->Unit(benchmark::kMillisecond);

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
