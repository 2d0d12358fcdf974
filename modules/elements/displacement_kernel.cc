// Standard displacement-based finite-strain element (any FE_Q degree).
#include <deal.II/fe/fe_values.h>

#include <modules/core/cell_kernel.h>
#include <modules/core/tensor_utilities.h>

namespace evar
{
  /**
   * Pure displacement element in the spatial (Kirchhoff) form of step-44:
   * residual \f$\int \tau:\nabla^s_x N_i\,J_p^{-1}dV_X\f$ and tangent
   * \f$\int [\nabla^s_x N_i : c : \nabla^s_x N_j +
   * \delta_{ab}\nabla_x N_i\cdot\tau\nabla_x N_j] J_p^{-1} dV_X\f$ with
   * c the push-forward of CC = 2 dS/dC with the total F = F_u F_p.
   * Locks for near-incompressible or thin bodies; see F-bar, EAS and
   * solid-shell kernels for those.
   */
  template <int dim>
  class DisplacementKernel : public CellKernel<dim>
  {
  public:
    void
    initialize(const Mapping<dim>       &mapping,
               const FiniteElement<dim> &fe,
               const Quadrature<dim>    &quadrature) override
    {
      fe_values = std::make_unique<FEValues<dim>>(
        mapping, fe, quadrature, update_gradients | update_JxW_values);
      const unsigned int n = fe.dofs_per_cell;
      grad_Nx.resize(n);
      component.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        component[i] = fe.system_to_component_index(i).first;
    }

    bool
    assemble(const CellContext<dim> &ctx,
             FullMatrix<double>     *cell_matrix,
             Vector<double>         &cell_residual) override
    {
      fe_values->reinit(ctx.cell);
      const unsigned int n = fe_values->dofs_per_cell;
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto    &state = *(*ctx.states)[q];
          Tensor<2, dim> F_u =
            displacement_gradient(*fe_values, *ctx.local_displacement, q);
          for (unsigned int d = 0; d < dim; ++d)
            F_u[d][d] += 1.;
          const Tensor<2, dim> &F_p = state.prestress_deformation_gradient;
          const Tensor<2, dim>  F   = F_u * F_p;
          const double          J_u = determinant(F_u);
          if (!(J_u > 0.) || !(determinant(F) > 0.))
            return false;

          const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
          SymmetricTensor<2, dim>       S;
          SymmetricTensor<4, dim>       CC;
          ctx.law->stress_and_tangent(C, state.fields, S, CC);
          const SymmetricTensor<2, dim> tau     = push_forward(S, F);
          const Tensor<2, dim>          F_u_inv = invert(F_u);
          const double dV = fe_values->JxW(q) / determinant(F_p);

          // Spatial gradients of the scalar shape functions of each dof.
          for (unsigned int i = 0; i < n; ++i)
            grad_Nx[i] =
              fe_values->shape_grad_component(i, q, component[i]) * F_u_inv;

          for (unsigned int i = 0; i < n; ++i)
            {
              const unsigned int a = component[i];
              double             r = 0.;
              for (unsigned int k = 0; k < dim; ++k)
                r += tau[a][k] * grad_Nx[i][k];
              cell_residual[i] += r * dV;
            }
          if (cell_matrix == nullptr)
            continue;

          const SymmetricTensor<4, dim> c = push_forward(CC, F);
          for (unsigned int i = 0; i < n; ++i)
            {
              const unsigned int    a       = component[i];
              const Tensor<1, dim> &g_i     = grad_Nx[i];
              const Tensor<1, dim>  tau_g_i = tau * g_i;
              for (unsigned int j = 0; j < n; ++j)
                {
                  const unsigned int    b   = component[j];
                  const Tensor<1, dim> &g_j = grad_Nx[j];
                  double                k   = 0.;
                  // Material part: g_i,k c_{akbl} g_j,l (minor symmetries of
                  // c).
                  for (unsigned int kk = 0; kk < dim; ++kk)
                    for (unsigned int ll = 0; ll < dim; ++ll)
                      k += g_i[kk] * c[a][kk][b][ll] * g_j[ll];
                  // Geometric part.
                  if (a == b)
                    k += tau_g_i * g_j;
                  (*cell_matrix)(i, j) += k * dV;
                }
            }
        }
      return true;
    }

    void
    point_results(const CellContext<dim>        &ctx,
                  std::vector<PointResult<dim>> &results) override
    {
      fe_values->reinit(ctx.cell);
      results.resize(fe_values->n_quadrature_points);
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto    &state = *(*ctx.states)[q];
          Tensor<2, dim> F_u =
            displacement_gradient(*fe_values, *ctx.local_displacement, q);
          for (unsigned int d = 0; d < dim; ++d)
            F_u[d][d] += 1.;
          results[q] = point_result(*ctx.law,
                                    F_u * state.prestress_deformation_gradient,
                                    state.fields);
        }
    }

  private:
    std::unique_ptr<FEValues<dim>> fe_values;
    std::vector<Tensor<1, dim>>    grad_Nx;
    std::vector<unsigned int>      component;
  };

  EVAR_REGISTER_CELL_KERNEL(
    DisplacementKernel,
    "displacement",
    "Standard displacement-based element (FE_Q of the chosen degree).")
} // namespace evar
