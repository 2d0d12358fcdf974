// F-bar element (de Souza Neto, Peric, Dutko, Owen 1996) for nearly
// incompressible bodies (vessel wall, ILT; METHOD section 5).
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <modules/core/cell_kernel.h>
#include <modules/core/tensor_utilities.h>

namespace evar
{
  /**
   * F-bar on Q1 hexes: the volumetric part of F_u at every quadrature point
   * is replaced by the one at the cell centre,
   * \f$\bar F_u = (J_0/J)^{1/3} F_u\f$, F = \bar F_u F_p, which removes
   * volumetric locking. The residual is the variation of
   * \f$\int \Psi(\bar F_u F_p) J_p^{-1} dV_X\f$:
   * \f$R_i = \int [\bar\tau : \nabla_x N_i e_a
   *   + \tfrac13 \mathrm{tr}\bar\tau\,(g^0_{i,a} - g_{i,a})] J_p^{-1} dV_X\f$,
   * with g_i = Grad N_i F_u^{-1} at the point and g^0_i at the centre.
   * The tangent is the exact derivative of this residual, computed by
   * Sacado forward AD over the cell's dofs (the law's AD instance gives S),
   * so it is consistent by construction; it is symmetric for hyperelastic laws.
   */
  template <int dim>
  class FBarKernel : public CellKernel<dim>
  {
  public:
    void
    initialize(const Mapping<dim>       &mapping,
               const FiniteElement<dim> &fe,
               const Quadrature<dim>    &quadrature) override
    {
      AssertThrow(
        fe.degree == 1,
        ExcMessage(
          "Element technology 'F-bar' is defined for Q1 (Finite element "
          "degree = 1); use 'displacement' for higher degrees."));
      fe_values = std::make_unique<FEValues<dim>>(
        mapping, fe, quadrature, update_gradients | update_JxW_values);
      fe_center = std::make_unique<FEValues<dim>>(mapping,
                                                  fe,
                                                  QMidpoint<dim>(),
                                                  update_gradients);
      component.resize(fe.dofs_per_cell);
      for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
        component[i] = fe.system_to_component_index(i).first;
    }

    bool
    assemble(const CellContext<dim> &ctx,
             FullMatrix<double>     *K,
             Vector<double>         &R) override
    {
      const unsigned int n = component.size();
      if (K == nullptr)
        {
          std::vector<double> u(n), r(n, 0.);
          for (unsigned int i = 0; i < n; ++i)
            u[i] = (*ctx.local_displacement)[i];
          if (!residual<double>(ctx, *ctx.law, u, r))
            return false;
          for (unsigned int i = 0; i < n; ++i)
            R[i] += r[i];
          return true;
        }
      AssertThrow(ctx.law_ad != nullptr,
                  ExcMessage("F-bar needs the AD instance of the body's law."));
      check_ad_size(n, "F-bar kernel");
      std::vector<ADNumber> u(n), r(n, ADNumber(0.));
      for (unsigned int i = 0; i < n; ++i)
        u[i] = ADNumber(n, i, (*ctx.local_displacement)[i]);
      if (!residual<ADNumber>(ctx, *ctx.law_ad, u, r))
        return false;
      for (unsigned int i = 0; i < n; ++i)
        {
          R[i] += r[i].val();
          for (unsigned int j = 0; j < n; ++j)
            (*K)(i, j) += r[i].fastAccessDx(j);
        }
      return true;
    }

    void
    point_results(const CellContext<dim>        &ctx,
                  std::vector<PointResult<dim>> &results) override
    {
      std::vector<Tensor<2, dim>> F_bar;
      barred_gradients(ctx, F_bar);
      results.resize(F_bar.size());
      for (unsigned int q = 0; q < F_bar.size(); ++q)
        {
          const auto &state = *(*ctx.states)[q];
          results[q] =
            point_result(*ctx.law,
                         Tensor<2, dim>(F_bar[q] *
                                        state.prestress_deformation_gradient),
                         state.fields);
        }
    }

    /** F-bar's F_u: (J_0/J)^(1/3) (I + Grad u), as in the residual. */
    bool
    incremental_deformation_gradients(
      const CellContext<dim>      &ctx,
      std::vector<Tensor<2, dim>> &F_bar) override
    {
      AssertThrow(barred_gradients(ctx, F_bar),
                  ExcMessage("F-bar: MULF fold of an inverted element."));
      return true;
    }

  private:
    /**
     * (J_0/J)^(1/3) (I + Grad u) at each quadrature point; where J or J_0 is
     * not positive, I + Grad u itself and the return value false.
     */
    bool
    barred_gradients(const CellContext<dim>      &ctx,
                     std::vector<Tensor<2, dim>> &F_bar)
    {
      fe_values->reinit(ctx.cell);
      fe_center->reinit(ctx.cell);
      const unsigned int  n = component.size();
      std::vector<double> u(n);
      for (unsigned int i = 0; i < n; ++i)
        u[i] = (*ctx.local_displacement)[i];
      const double J0 =
        determinant(deformation_gradient<double>(*fe_center, u, 0));
      bool ok = true;
      F_bar.resize(fe_values->n_quadrature_points);
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const Tensor<2, dim> F_u =
            deformation_gradient<double>(*fe_values, u, q);
          const double J_u = determinant(F_u);
          ok               = ok && J_u > 0. && J0 > 0.;
          F_bar[q] = (J_u > 0. && J0 > 0. ? std::cbrt(J0 / J_u) : 1.) * F_u;
        }
      return ok;
    }

  private:
    template <typename Number>
    Tensor<2, dim, Number>
    deformation_gradient(const FEValues<dim>       &fv,
                         const std::vector<Number> &u,
                         const unsigned int         q) const
    {
      Tensor<2, dim, Number> F;
      for (unsigned int d = 0; d < dim; ++d)
        F[d][d] = 1.;
      for (unsigned int i = 0; i < component.size(); ++i)
        {
          const Tensor<1, dim> g = fv.shape_grad_component(i, q, component[i]);
          for (unsigned int k = 0; k < dim; ++k)
            F[component[i]][k] += u[i] * g[k];
        }
      return F;
    }

    template <typename Number>
    bool
    residual(const CellContext<dim>         &ctx,
             const MaterialLaw<dim, Number> &law,
             const std::vector<Number>      &u,
             std::vector<Number>            &r)
    {
      using std::cbrt;
      using std::pow;
      fe_values->reinit(ctx.cell);
      fe_center->reinit(ctx.cell);
      const unsigned int           n  = component.size();
      const Tensor<2, dim, Number> F0 = deformation_gradient(*fe_center, u, 0);
      const Number                 J0 = determinant(F0);
      if (!(J0 > 0.))
        return false;
      const Tensor<2, dim, Number>        F0_inv = invert(F0);
      std::vector<Tensor<1, dim, Number>> g0(n), g(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const Tensor<1, dim> G =
            fe_center->shape_grad_component(i, 0, component[i]);
          for (unsigned int k = 0; k < dim; ++k)
            for (unsigned int l = 0; l < dim; ++l)
              g0[i][k] += G[l] * F0_inv[l][k];
        }
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto                  &state = *(*ctx.states)[q];
          const Tensor<2, dim, Number> F_u =
            deformation_gradient(*fe_values, u, q);
          const Number J = determinant(F_u);
          if (!(J > 0.))
            return false;
          const Number           ratio = pow(J0 / J, 1. / 3.);
          Tensor<2, dim, Number> F_p;
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              F_p[a][b] = state.prestress_deformation_gradient[a][b];
          const Tensor<2, dim, Number>          F = ratio * (F_u * F_p);
          const SymmetricTensor<2, dim, Number> C =
            symmetrize(transpose(F) * F);
          const SymmetricTensor<2, dim, Number> S =
            law.second_piola_kirchhoff(C, state.fields);
          const SymmetricTensor<2, dim, Number> tau     = push_forward(S, F);
          const Number                          tr      = trace(tau);
          const Tensor<2, dim, Number>          F_u_inv = invert(F_u);
          const double                          dV      = fe_values->JxW(q) /
                            determinant(state.prestress_deformation_gradient);
          for (unsigned int i = 0; i < n; ++i)
            {
              const unsigned int   a = component[i];
              const Tensor<1, dim> G = fe_values->shape_grad_component(i, q, a);
              for (unsigned int k = 0; k < dim; ++k)
                {
                  Number gk = 0.;
                  for (unsigned int l = 0; l < dim; ++l)
                    gk += G[l] * F_u_inv[l][k];
                  g[i][k] = gk;
                }
              Number ri = (tr / 3.) * (g0[i][a] - g[i][a]);
              for (unsigned int k = 0; k < dim; ++k)
                ri += tau[a][k] * g[i][k];
              r[i] += ri * dV;
            }
        }
      return true;
    }

    std::unique_ptr<FEValues<dim>> fe_values, fe_center;
    std::vector<unsigned int>      component;
  };

  EVAR_REGISTER_CELL_KERNEL(
    FBarKernel,
    "F-bar",
    "Q1 F-bar element for nearly incompressible bodies (wall, ILT).")
} // namespace evar
