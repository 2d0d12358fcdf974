#pragma once

// Helpers shared by the evar tests.
#include <deal.II/base/mpi.h>

#include <modules/solver/simulation.h>

#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace evar::test_tools
{
  /** The assembled system of a serial SolidSystem as dense K and R. */
  struct DenseSystem
  {
    FullMatrix<double> K;
    Vector<double>     R;
  };

  inline DenseSystem
  dense_system(const SolidSystem<3> &s)
  {
    const unsigned int n = s.dof_handler.n_dofs();
    DenseSystem        a{FullMatrix<double>(n, n), Vector<double>(n)};
    for (unsigned int i = 0; i < n; ++i)
      {
        a.R[i] = s.residual[i];
        for (unsigned int j = 0; j < n; ++j)
          a.K(i, j) = s.system_matrix.el(i, j);
      }
    return a;
  }

  /** Apply f(Cauchy stress, reference position) at every owned quadrature
   * point. */
  inline void
  for_each_point(SolidSystem<3>                              &s,
                 const std::function<void(const SymmetricTensor<2, 3> &,
                                          const Point<3> &)> &f)
  {
    FEValues<3>                 fe_values(s.reference_mapping(),
                          s.fe,
                          s.quadrature,
                          update_quadrature_points);
    Vector<double>              local_u(s.fe.dofs_per_cell);
    std::vector<PointResult<3>> results;
    for (const auto &cell : s.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell->get_dof_values(s.solution, local_u);
          const auto states =
            std::as_const(s.quadrature_point_states).get_data(cell);
          CellContext<3> ctx;
          ctx.cell               = cell;
          ctx.local_displacement = &local_u;
          ctx.states             = &states;
          ctx.law                = s.body(cell->material_id()).law.get();
          ctx.law_ad             = s.body(cell->material_id()).law_ad.get();
          s.body(cell->material_id()).kernel->point_results(ctx, results);
          for (unsigned int q = 0; q < results.size(); ++q)
            f(results[q].cauchy_stress, fe_values.quadrature_point(q));
        }
  }

  /**
   * Observed order of convergence from three successive errors
   * e0 > e1 > e2 of an iteration: log(e2/e1) / log(e1/e0) (2 = quadratic).
   */
  inline double
  convergence_order(const double e0, const double e1, const double e2)
  {
    return std::log(e2 / e1) / std::log(e1 / e0);
  }

  /**
   * Largest observed Newton order over the triples of a residual history
   * whose last member is above @p floor relative to the largest residual
   * (below it round-off, not the method, sets the residual).
   */
  inline double
  best_newton_order(const std::vector<double> &residuals,
                    const double               floor = 1e-12)
  {
    double ref = 0.;
    for (const double r : residuals)
      ref = std::max(ref, r);
    double best = 0.;
    for (unsigned int k = 0; k + 2 < residuals.size(); ++k)
      if (residuals[k + 2] > floor * ref && residuals[k + 1] < residuals[k])
        best = std::max(best,
                        convergence_order(residuals[k],
                                          residuals[k + 1],
                                          residuals[k + 2]));
    return best;
  }

  /**
   * Node displacements keyed by body and rounded mesh position
   * (rank-independent; bodies may have nodes at the same position).
   */
  inline std::map<std::tuple<long, long, long, int>, Tensor<1, 3>>
  displacement_by_position(const SolidSystem<3> &s,
                           const double          resolution = 1e-9)
  {
    std::map<std::tuple<long, long, long, int>, Tensor<1, 3>> out;
    for (const auto &n : s.nodes)
      if (n.owned)
        {
          Tensor<1, 3> u;
          for (unsigned int d = 0; d < 3; ++d)
            u[d] = s.solution[n.dofs[d]];
          out[{std::lround(n.mesh_position[0] / resolution),
               std::lround(n.mesh_position[1] / resolution),
               std::lround(n.mesh_position[2] / resolution),
               static_cast<int>(n.body)}] = u;
        }
    return out;
  }

  /**
   * max |u_a - u_b| / max |u_b| over the owned nodes of @p a (distributed),
   * with @p b a complete serial solution held by every rank.
   */
  inline double
  relative_difference(const SolidSystem<3> &a,
                      const SolidSystem<3> &b,
                      const MPI_Comm        comm)
  {
    const auto ua   = displacement_by_position(a);
    const auto ub   = displacement_by_position(b);
    double     diff = 0., scale = 0.;
    for (const auto &e : ub)
      scale = std::max(scale, e.second.norm());
    for (const auto &e : ua)
      {
        const auto it = ub.find(e.first);
        if (it == ub.end())
          return 1e300; // node missing: the meshes differ
        diff = std::max(diff, (e.second - it->second).norm());
      }
    return Utilities::MPI::max(diff, comm) / scale;
  }
} // namespace evar::test_tools
