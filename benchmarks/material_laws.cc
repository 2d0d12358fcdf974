// Stress + tangent evaluations per second (items_per_second) of every
// registered material law, with default parameters, at 64 random
// deformations (det F in [0.7, 1.4]) and fields that activate every branch
// (fibres, blend weight 0.5, ILT depth 0.3, 300 HU: calcification on).
// Machine-readable: --benchmark_format=json.
#include <deal.II/base/parameter_handler.h>

#include <benchmark/benchmark.h>
#include <modules/core/material_law.h>

#include <random>

using namespace dealii;
using namespace evar;

namespace
{
  constexpr int dim = 3;

  std::vector<SymmetricTensor<2, dim>>
  random_C(const unsigned int n)
  {
    std::mt19937                           gen(1);
    std::uniform_real_distribution<double> u(-0.3, 0.3), d(0.7, 1.4);
    std::vector<SymmetricTensor<2, dim>>   out;
    while (out.size() < n)
      {
        Tensor<2, dim> F;
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            F[i][j] = (i == j ? 1. : 0.) + u(gen);
        if (determinant(F) < 0.2)
          continue;
        F *= std::cbrt(d(gen) / determinant(F));
        out.push_back(symmetrize(transpose(F) * F));
      }
    return out;
  }

  void
  stress_and_tangent(benchmark::State &state, const std::string &name)
  {
    ParameterHandler prm;
    MaterialLawFactory<dim>::declare_parameters(prm);
    const auto               law = MaterialLawFactory<dim>::create(name, prm);
    MaterialPointFields<dim> fields;
    const double             g = 49.98 * numbers::PI / 180.;
    fields.fibre_directions   = {Tensor<1, dim>({std::cos(g), 0., std::sin(g)}),
                                 Tensor<1, dim>({std::cos(g), 0., -std::sin(g)})};
    fields.blend_weight       = 0.5;
    fields.ilt_relative_depth = 0.3;
    fields.hounsfield         = 300.;
    const auto              Cs = random_C(64);
    SymmetricTensor<2, dim> S;
    SymmetricTensor<4, dim> CC;
    std::size_t             k = 0;
    for (auto _ : state)
      {
        law->stress_and_tangent(Cs[k++ & 63], fields, S, CC);
        benchmark::DoNotOptimize(S);
        benchmark::DoNotOptimize(CC);
      }
    state.SetItemsProcessed(state.iterations());
  }
} // namespace

int
main(int argc, char **argv)
{
  for (const auto &name : MaterialLawFactory<dim>::names())
    benchmark::RegisterBenchmark(("stress_and_tangent/" + name).c_str(),
                                 stress_and_tangent,
                                 name);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
