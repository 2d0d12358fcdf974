// F-bar element (de Souza Neto, Peric, Dutko, Owen 1996) for nearly
// incompressible bodies (vessel wall, ILT; METHOD section 5).
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <modules/core/cell_kernel.h>
#include <modules/core/tensor_utilities.h>
#include <modules/elements/voigt.h>

#include <array>

#include <Eigen/Dense>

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
   * The tangent is the exact derivative of this residual. By default
   * ('Tangent = analytic', residual_and_tangent()), with \f$\beta_i =
   * \tfrac13(g^0_{i,a} - g_{i,a})\f$, h_i the symmetric part of
   * \f$e_a\otimes g_i + \beta_i I\f$ and c the push-forward of the law's
   * CC = 2 dS/dC with \f$\bar F\f$ (dof i of component a, j of b):
   * \f[ K_{ij} = \int \big[h_i : c : h_j + \delta_{ab}\, g_i\cdot\bar\tau
   * g_j + 2\beta_i(\bar\tau g_j)_b + 2\beta_j(\bar\tau g_i)_a +
   * 2\beta_i\beta_j\,\mathrm{tr}\bar\tau + \tfrac13\mathrm{tr}\bar\tau\,
   * (g_{i,b}g_{j,a} - g^0_{i,b}g^0_{j,a})\big] J_p^{-1} dV_X \f]
   * (symmetric for hyperelastic laws). 'Tangent = AD' differentiates the
   * residual by Sacado forward AD over the cell's dofs, the reference of
   * tests/unit/analytic_kernel_tangents.cc.
   */
  template <int dim>
  class FBarKernel : public CellKernel<dim>
  {
    static_assert(dim == 3, "The F-bar kernel is three-dimensional.");
    static constexpr unsigned int n_dofs = 8 * dim; // Q1

  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      declare_tangent_parameter(
        prm,
        "the closed-form linearisation of the barred residual, see the kernel's "
        "documentation",
        "the residual over the 24 dofs");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      tangent_by_ad = prm.get("Tangent") == "AD";
    }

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
      if (!tangent_by_ad)
        return residual_and_tangent(ctx, *K, R);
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
    /** R += the residual, K += its tangent by hand (see the class
     * documentation); false if J or J_0 is not positive. */
    bool
    residual_and_tangent(const CellContext<dim> &ctx,
                         FullMatrix<double>     &K,
                         Vector<double>         &R)
    {
      fe_values->reinit(ctx.cell);
      fe_center->reinit(ctx.cell);
      std::vector<double> u(n_dofs);
      for (unsigned int i = 0; i < n_dofs; ++i)
        u[i] = (*ctx.local_displacement)[i];
      const Tensor<2, dim> F0 = deformation_gradient<double>(*fe_center, u, 0);
      const double         J0 = determinant(F0);
      if (!(J0 > 0.))
        return false;
      const Tensor<2, dim>               F0_inv = invert(F0);
      std::array<Tensor<1, dim>, n_dofs> g0, g;
      for (unsigned int i = 0; i < n_dofs; ++i)
        g0[i] = fe_center->shape_grad_component(i, 0, component[i]) * F0_inv;
      // Added to R and K only once every point is valid.
      std::array<double, n_dofs>            r{};
      Eigen::Matrix<double, n_dofs, n_dofs> Kc;
      Kc.setZero();
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto          &state = *(*ctx.states)[q];
          const Tensor<2, dim> F_u =
            deformation_gradient<double>(*fe_values, u, q);
          const double J = determinant(F_u);
          if (!(J > 0.))
            return false;
          const Tensor<2, dim> &F_p = state.prestress_deformation_gradient;
          const Tensor<2, dim>  F   = std::cbrt(J0 / J) * (F_u * F_p);
          const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
          SymmetricTensor<2, dim>       S;
          SymmetricTensor<4, dim>       CC;
          ctx.law->stress_and_tangent(C, state.fields, S, CC);
          const SymmetricTensor<2, dim> tau     = push_forward(S, F);
          const double                  tr      = trace(tau);
          const Tensor<2, dim>          F_u_inv = invert(F_u);
          const double dV = fe_values->JxW(q) / determinant(F_p);

          std::array<double, n_dofs>         beta;
          std::array<Tensor<1, dim>, n_dofs> tau_g;
          Eigen::Matrix<double, 6, n_dofs>   H;
          for (unsigned int i = 0; i < n_dofs; ++i)
            {
              const unsigned int a = component[i];
              g[i]     = fe_values->shape_grad_component(i, q, a) * F_u_inv;
              beta[i]  = (g0[i][a] - g[i][a]) / 3.;
              tau_g[i] = tau * g[i];
              Tensor<1, dim> e_a;
              e_a[a]   = 1.;
              H.col(i) = 0.5 * voigt::symmetric_product(e_a, g[i]);
              for (unsigned int d = 0; d < dim; ++d)
                H(d, i) += beta[i];
              r[i] += (tau_g[i][a] + tr * beta[i]) * dV;
            }
          const Eigen::Matrix<double, 6, 6> c =
            voigt::tangent(push_forward(CC, F));
          Kc.noalias() += (dV * H.transpose()) * (c * H);
          for (unsigned int i = 0; i < n_dofs; ++i)
            {
              const unsigned int a = component[i];
              for (unsigned int j = 0; j < n_dofs; ++j)
                {
                  const unsigned int b = component[j];
                  double             k =
                    2. * (beta[i] * tau_g[j][b] + beta[j] * tau_g[i][a] +
                          beta[i] * beta[j] * tr) +
                    tr / 3. * (g[i][b] * g[j][a] - g0[i][b] * g0[j][a]);
                  if (a == b)
                    k += g[i] * tau_g[j];
                  Kc(i, j) += k * dV;
                }
            }
        }
      for (unsigned int i = 0; i < n_dofs; ++i)
        {
          R[i] += r[i];
          for (unsigned int j = 0; j < n_dofs; ++j)
            K(i, j) += Kc(i, j);
        }
      return true;
    }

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
    /** 'Tangent = AD': the Sacado reference path instead of the analytic one.
     */
    bool tangent_by_ad = false;
  };

  EVAR_REGISTER_CELL_KERNEL(
    FBarKernel,
    "F-bar",
    "Q1 F-bar element for nearly incompressible bodies (wall, ILT).")
} // namespace evar
