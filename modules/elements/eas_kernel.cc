// Enhanced assumed strain hexahedron at finite strain (Simo & Armero 1992)
// for thin and bending-dominated bodies (stent; METHOD section 5).
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/lac/lapack_full_matrix.h>

#include <modules/core/cell_kernel.h>
#include <modules/core/checkpoint.h>
#include <modules/core/tensor_utilities.h>
#include <modules/elements/enhanced_parameters.h>
#include <modules/elements/static_condensation.h>
#include <modules/elements/voigt.h>

#include <array>
#include <map>

#include <Eigen/Dense>

namespace evar
{
  /**
   * Q1/E9 enhanced deformation gradient element (Simo & Armero 1992,
   * "Geometrically non-linear enhanced strain mixed methods and the method
   * of incompatible modes", IJNME 33). The displacement gradient of the
   * trilinear field is enhanced by 9 modes per cell,
   * \f[ F_e = I + \mathrm{Grad}\,u + \tilde H, \qquad
   *     \tilde H_{aL} = \frac{j_0}{j(\xi)} \sum_{k=1}^{3} \alpha_{ak}\,\xi_k\,
   *                     (J_0^{-1})_{kL}, \f]
   * with \f$\xi\in[-1,1]^3\f$ the cell coordinates, J(xi) = dX/dxi the
   * Jacobian of the reference (X_ref) mapping, j = det J, J_0, j_0 their
   * values at the cell centre, and alpha (3 x 3, units mm) the cell's
   * enhanced parameters. These are the gradients of Wilson's incompatible
   * modes (1 - xi_k^2)/2 per displacement component, so the element bends
   * without parasitic shear; the factor j_0/j and J_0 at the centre make
   * \f$\int_{\Omega_e}\tilde H\,dV = 0\f$ for every alpha (2x2x2 Gauss:
   * \f$\sum_q w_q \xi_{k,q} = 0\f$), so the patch test is passed on
   * distorted meshes. The total F = F_e F_p (prestress F_p, METHOD 4.1).
   *
   * Energy \f$\Pi_e(u,\alpha) = \int \Psi(F_e F_p)\,J_p^{-1}\,dV_X\f$;
   * with \f$P_e = \tau F_e^{-T}\f$ (= F S F_p^T):
   * \f[ R_{u,i} = \int P_e : (e_a \otimes \mathrm{Grad} N_i)\,J_p^{-1}dV_X,
   * \quad R_{\alpha,ak} = \int P_e : \partial\tilde
   * H/\partial\alpha_{ak}\,J_p^{-1}dV_X. \f] Condensation: each assemble()
   * first solves R_alpha(u, alpha) = 0 at the given u by a local Newton
   * iteration, starting from the alpha stored for the cell; then K_uu, K_ua,
   * K_au, K_aa at (u, alpha) give R = R_u(u, alpha(u)) and K = K_uu - K_ua
   * K_aa^{-1} K_au, the exact tangent of the condensed residual (implicit
   * function theorem). Those derivatives are analytic by default
   * (residual_and_tangent(): F is linear in (u, alpha), so K = B^T CC B / 4
   * + the geometric part, with the law's own tangent; fixed-size Eigen
   * matrices); 'Tangent = AD' computes them by Sacado forward AD over the
   * 24 dofs and the 9 modes, the reference of
   * tests/unit/analytic_kernel_tangents.cc. alpha is kept per cell (by CellId)
   * across Newton iterations and load steps as the starting value of the local
   * iteration, restored with the state of a cutback and carried by checkpoints
   * (EnhancedParameterKernel, enhanced_parameters.h, shared with the
   * solid-shell kernel; after a failed local iteration it is retried from
   * zero). If the local iteration fails (no convergence in 25 steps, or det F_e
   * <= 0 at a point) assemble() returns false and the solver cuts the step
   * back as for an inverted element.
   *
   * Limits: Q1 (Finite element degree = 1) and 2x2x2 Gauss only. At large
   * compressive strain this variant can show the known hourglass
   * instability of enhanced elements (Wriggers & Reese 1996). Like every
   * 8-node element that passes the patch test it locks on trapezoidal
   * elements in thin bending (MacNeal 1987): in the cantilever of
   * tests/unit/eas_cantilever_bending.cc (trapezoidal case) at L/h = 50,
   * element edges through the thickness tilted by 45 deg, it gives 3.6 % of the
   * beam deflection (plain Q1 1.9 %); rectangular elements give 99.8 %. Thin
   * bodies on distorted meshes need the solid-shell (ANS) kernel. The MULF
   * fold (SolidSystem::fold_prestress) moves I + Grad u, not the enhanced
   * F_e, into F_p; the hold iterations of the prestress stage absorb the
   * difference, but MULF is meant for the vessel (F-bar), not EAS bodies.
   */
  template <int dim>
  class EASKernel : public EnhancedParameterKernel<dim, dim * dim>
  {
    static_assert(dim == 3, "The EAS kernel is three-dimensional.");
    using Base = EnhancedParameterKernel<dim, dim * dim>;
    static constexpr unsigned int n_modes = dim * dim;
    static constexpr unsigned int n_dofs  = 8 * dim; // Q1
    static constexpr unsigned int n_q     = n_dofs + n_modes;
    using CellMatrix                      = Eigen::Matrix<double, n_q, n_q>;

  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      declare_tangent_parameter(
        prm,
        "dF/d(u, alpha) is constant per point: K = B^T CC B / 4 + the geometric "
        "part, condensed with fixed-size Eigen matrices; the local Newton of the "
        "enhanced parameters with the same K_aa",
        "the residual over the 24 dofs and the 9 modes");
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
        ExcMessage("Element technology 'EAS' is defined for Q1 (Finite element "
                   "degree = 1); use 'displacement' for higher degrees."));
      AssertThrow(
        quadrature.size() == Utilities::fixed_power<dim>(2u),
        ExcMessage(
          "Element technology 'EAS' needs the 2x2x2 Gauss rule of Q1."));
      fe_values =
        std::make_unique<FEValues<dim>>(mapping,
                                        fe,
                                        quadrature,
                                        update_gradients | update_JxW_values |
                                          update_jacobians);
      fe_center = std::make_unique<FEValues<dim>>(mapping,
                                                  fe,
                                                  QMidpoint<dim>(),
                                                  update_jacobians |
                                                    update_inverse_jacobians);
      component.resize(fe.dofs_per_cell);
      for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
        component[i] = fe.system_to_component_index(i).first;
      xi.resize(quadrature.size());
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        for (unsigned int k = 0; k < dim; ++k)
          xi[q][k] = 2. * quadrature.point(q)[k] - 1.;
    }

    bool
    assemble(const CellContext<dim> &ctx,
             FullMatrix<double>     *K,
             Vector<double>         &R) override
    {
      AssertThrow(ctx.law_ad != nullptr,
                  ExcMessage("EAS needs the AD instance of the body's law."));
      const unsigned int  n = component.size();
      std::vector<double> u(n);
      for (unsigned int i = 0; i < n; ++i)
        u[i] = (*ctx.local_displacement)[i];
      std::array<double, n_modes> alpha;
      if (!tangent_by_ad)
        return assemble_analytic(ctx, u, K, R);
      if (!Base::condense(ctx.cell->id(),
                          local_residual(ctx, u),
                          1e-10 * ctx.cell->diameter(),
                          alpha))
        return false;

      if (K == nullptr)
        {
          std::vector<double>         r(n, 0.);
          std::array<double, n_modes> r_a;
          std::array<double, n_modes> a = alpha;
          if (!residual<double>(ctx, *ctx.law, u, a, r, r_a))
            return false;
          for (unsigned int i = 0; i < n; ++i)
            R[i] += r[i];
          return true;
        }

      const unsigned int m = n + n_modes;
      check_ad_size(m, "EAS kernel");
      std::vector<ADNumber>         u_ad(n), r(n, ADNumber(0.));
      std::array<ADNumber, n_modes> a_ad, r_a;
      for (unsigned int i = 0; i < n; ++i)
        u_ad[i] = ADNumber(m, i, u[i]);
      for (unsigned int k = 0; k < n_modes; ++k)
        a_ad[k] = ADNumber(m, n + k, alpha[k]);
      if (!residual<ADNumber>(ctx, *ctx.law_ad, u_ad, a_ad, r, r_a))
        return false;

      // K = K_uu - K_ua K_aa^{-1} K_au.
      add_condensed(r, r_a, n, n_modes, R, *K);
      return true;
    }

    /** Cauchy stress sigma = tau / det F with the enhanced F = F_e F_p. */
    void
    point_results(const CellContext<dim>        &ctx,
                  std::vector<PointResult<dim>> &results) override
    {
      const unsigned int  n = component.size();
      std::vector<double> u(n);
      for (unsigned int i = 0; i < n; ++i)
        u[i] = (*ctx.local_displacement)[i];
      std::array<double, n_modes> alpha =
        Base::stored_parameters(ctx.cell->id());
      const double tolerance = 1e-10 * ctx.cell->diameter();
      if (!(tangent_by_ad ?
              Base::solve_local(local_residual(ctx, u), tolerance, alpha) :
              Base::solve_local_with_jacobian(local_jacobian(ctx, u),
                                              tolerance,
                                              alpha)))
        alpha.fill(0.);
      fe_values->reinit(ctx.cell);
      fe_center->reinit(ctx.cell);
      results.resize(fe_values->n_quadrature_points);
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto &state = *(*ctx.states)[q];
          results[q] =
            point_result(*ctx.law,
                         Tensor<2, dim>(enhanced_gradient<double>(u, alpha, q) *
                                        state.prestress_deformation_gradient),
                         state.fields);
        }
    }

  private:
    /**
     * 'Tangent = analytic': alpha by the local Newton with the analytic
     * K_aa, then R_u and the condensed K_uu - K_ua K_aa^{-1} K_au.
     */
    bool
    assemble_analytic(const CellContext<dim>    &ctx,
                      const std::vector<double> &u,
                      FullMatrix<double>        *K,
                      Vector<double>            &R)
    {
      std::array<double, n_modes> alpha, r_a;
      if (!Base::condense_with_jacobian(ctx.cell->id(),
                                        local_jacobian(ctx, u),
                                        1e-10 * ctx.cell->diameter(),
                                        alpha))
        return false;
      std::array<double, n_dofs> r;
      CellMatrix                 Kc;
      if (!residual_and_tangent(ctx, u, alpha, true, K != nullptr, r, r_a, Kc))
        return false;
      for (unsigned int i = 0; i < n_dofs; ++i)
        R[i] += r[i];
      if (K == nullptr)
        return true;
      add_condensed_matrix<n_dofs, n_modes>(Kc, *K);
      return true;
    }

    /** R_alpha and K_aa at fixed u, analytic, for the local Newton. */
    auto
    local_jacobian(const CellContext<dim> &ctx, const std::vector<double> &u)
    {
      return [this, &ctx, &u](const std::array<double, n_modes> &a,
                              std::array<double, n_modes>       &r_a,
                              typename Base::LocalMatrix        &K_aa) {
        std::array<double, n_dofs> r;
        CellMatrix                 Kc;
        if (!residual_and_tangent(ctx, u, a, false, true, r, r_a, Kc))
          return false;
        K_aa = Kc.template bottomRightCorner<n_modes, n_modes>();
        return true;
      };
    }

    /**
     * The residuals of residual() in double and, with @p need_tangent, their
     * derivatives by (u, alpha) by hand: false if a point inverts. With
     * @p need_u false only R_alpha and K_aa (the local Newton).
     *
     * F = F_e F_p is linear in (u, alpha): generalised dof I (a dof i of
     * component a with gradient Grad N_i, or a mode alpha_ak with
     * dH~/dalpha_ak = e_a (x) m_k) moves F by e_a (x) G^_I with G^_I = F_p^T
     * Grad N_i or F_p^T m_k. Then dC_I = f_a (x) G^_I + G^_I (x) f_a (f_a =
     * F^T e_a), R_I = 1/2 S : dC_I = (F S G^_I)_a, and K_IJ = 1/4 dC_I : CC :
     * dC_J + delta_ab G^_I . S G^_J, with CC = 2 dS/dC from the law.
     */
    bool
    residual_and_tangent(const CellContext<dim>            &ctx,
                         const std::vector<double>         &u,
                         const std::array<double, n_modes> &alpha,
                         const bool                         need_u,
                         const bool                         need_tangent,
                         std::array<double, n_dofs>        &r,
                         std::array<double, n_modes>       &r_a,
                         CellMatrix                        &K)
    {
      fe_values->reinit(ctx.cell);
      fe_center->reinit(ctx.cell);
      r.fill(0.);
      r_a.fill(0.);
      K.setZero();
      const unsigned int first = need_u ? 0 : n_dofs;
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto          &state = *(*ctx.states)[q];
          const Tensor<2, dim> F_e   = enhanced_gradient<double>(u, alpha, q);
          if (!(determinant(F_e) > 0.))
            return false;
          const Tensor<2, dim> &F_p = state.prestress_deformation_gradient;
          const Tensor<2, dim>  F   = F_e * F_p;
          const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
          SymmetricTensor<2, dim>       S;
          SymmetricTensor<4, dim>       CC;
          ctx.law->stress_and_tangent(C, state.fields, S, CC);
          const double dV = fe_values->JxW(q) / determinant(F_p);

          std::array<Tensor<1, dim>, n_q> G;
          std::array<unsigned int, n_q>   comp;
          const Tensor<2, dim>            F_pt = transpose(F_p);
          for (unsigned int i = first; i < n_dofs; ++i)
            {
              comp[i] = component[i];
              G[i] = F_pt * fe_values->shape_grad_component(i, q, component[i]);
            }
          for (unsigned int k = 0; k < dim; ++k)
            {
              const Tensor<1, dim> m = F_pt * mode_gradient(q, k);
              for (unsigned int a = 0; a < dim; ++a)
                {
                  comp[n_dofs + a * dim + k] = a;
                  G[n_dofs + a * dim + k]    = m;
                }
            }
          Eigen::Matrix<double, 6, n_q> B;
          B.setZero();
          for (unsigned int I = first; I < n_q; ++I)
            B.col(I) = voigt::symmetric_product(F[comp[I]], G[I]);
          const Eigen::Matrix<double, n_q, 1> r_q =
            (0.5 * dV) * (B.transpose() * voigt::stress(S));
          for (unsigned int i = first; i < n_dofs; ++i)
            r[i] += r_q[i];
          for (unsigned int m = 0; m < n_modes; ++m)
            r_a[m] += r_q[n_dofs + m];
          if (!need_tangent)
            continue;
          add_material_part<n_dofs, n_modes>(
            B, voigt::tangent(CC), 0.25 * dV, !need_u, K);
          // Geometric part delta_ab G^_I . S G^_J.
          std::array<Tensor<1, dim>, n_q> SG;
          for (unsigned int I = first; I < n_q; ++I)
            SG[I] = S * G[I];
          for (unsigned int I = first; I < n_q; ++I)
            for (unsigned int J = first; J < n_q; ++J)
              if (comp[I] == comp[J])
                K(I, J) += (G[I] * SG[J]) * dV;
        }
      return true;
    }

    /**
     * R_alpha of the cell at fixed u as a function of alpha (with the
     * derivatives by alpha), for EnhancedParameterKernel::solve_local; the
     * increment tolerance there is 1e-10 h (alpha in mm: alpha / h is the
     * enhanced strain).
     */
    auto
    local_residual(const CellContext<dim> &ctx, const std::vector<double> &u)
    {
      std::vector<ADNumber> u_ad(u.begin(), u.end());
      return [this, &ctx, u_ad](const std::array<ADNumber, n_modes> &a,
                                std::array<ADNumber, n_modes>       &r_a) {
        std::vector<ADNumber> r(u_ad.size(), ADNumber(0.));
        return residual<ADNumber>(ctx, *ctx.law_ad, u_ad, a, r, r_a);
      };
    }

    /** F_e = I + Grad u + H~(alpha) at quadrature point q (fe_values, fe_center
     * reinit'ed). */
    template <typename Number>
    Tensor<2, dim, Number>
    enhanced_gradient(const std::vector<Number>         &u,
                      const std::array<Number, n_modes> &alpha,
                      const unsigned int                 q) const
    {
      Tensor<2, dim, Number> F;
      for (unsigned int d = 0; d < dim; ++d)
        F[d][d] = 1.;
      for (unsigned int i = 0; i < component.size(); ++i)
        {
          const Tensor<1, dim> g =
            fe_values->shape_grad_component(i, q, component[i]);
          for (unsigned int k = 0; k < dim; ++k)
            F[component[i]][k] += u[i] * g[k];
        }
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int k = 0; k < dim; ++k)
          {
            const Tensor<1, dim> m = mode_gradient(q, k);
            for (unsigned int L = 0; L < dim; ++L)
              F[a][L] += alpha[a * dim + k] * m[L];
          }
      return F;
    }

    /** dH~_{aL}/dalpha_{ak} = j0/j xi_k (J0^{-1})_{kL}, for any a. */
    Tensor<1, dim>
    mode_gradient(const unsigned int q, const unsigned int k) const
    {
      const double   j0 = fe_center->jacobian(0).determinant();
      const double   j  = fe_values->jacobian(q).determinant();
      Tensor<1, dim> m;
      for (unsigned int L = 0; L < dim; ++L)
        m[L] = j0 / j * xi[q][k] * fe_center->inverse_jacobian(0)[k][L];
      return m;
    }

    template <typename Number>
    bool
    residual(const CellContext<dim>            &ctx,
             const MaterialLaw<dim, Number>    &law,
             const std::vector<Number>         &u,
             const std::array<Number, n_modes> &alpha,
             std::vector<Number>               &r,
             std::array<Number, n_modes>       &r_a)
    {
      fe_values->reinit(ctx.cell);
      fe_center->reinit(ctx.cell);
      for (auto &x : r_a)
        x = 0.;
      const unsigned int n = component.size();
      for (unsigned int q = 0; q < fe_values->n_quadrature_points; ++q)
        {
          const auto                  &state = *(*ctx.states)[q];
          const Tensor<2, dim, Number> F_e   = enhanced_gradient(u, alpha, q);
          if (!(determinant(F_e) > 0.))
            return false;
          Tensor<2, dim, Number> F_p;
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              F_p[a][b] = state.prestress_deformation_gradient[a][b];
          const Tensor<2, dim, Number>          F = F_e * F_p;
          const SymmetricTensor<2, dim, Number> C =
            symmetrize(transpose(F) * F);
          const SymmetricTensor<2, dim, Number> S =
            law.second_piola_kirchhoff(C, state.fields);
          const Tensor<2, dim, Number> P =
            F * Tensor<2, dim, Number>(S) * transpose(F_p);
          const double dV = fe_values->JxW(q) /
                            determinant(state.prestress_deformation_gradient);
          for (unsigned int i = 0; i < n; ++i)
            {
              const unsigned int   a = component[i];
              const Tensor<1, dim> G = fe_values->shape_grad_component(i, q, a);
              Number               ri = 0.;
              for (unsigned int L = 0; L < dim; ++L)
                ri += P[a][L] * G[L];
              r[i] += ri * dV;
            }
          for (unsigned int k = 0; k < dim; ++k)
            {
              const Tensor<1, dim> m = mode_gradient(q, k);
              for (unsigned int a = 0; a < dim; ++a)
                {
                  Number ra = 0.;
                  for (unsigned int L = 0; L < dim; ++L)
                    ra += P[a][L] * m[L];
                  r_a[a * dim + k] += ra * dV;
                }
            }
        }
      return true;
    }

    std::unique_ptr<FEValues<dim>> fe_values, fe_center;
    std::vector<unsigned int>      component;
    std::vector<Point<dim>>        xi;
    /** 'Tangent = AD': the Sacado reference path instead of the analytic one.
     */
    bool tangent_by_ad = false;
  };

  EVAR_REGISTER_CELL_KERNEL(
    EASKernel,
    "EAS",
    "Q1/E9 enhanced deformation gradient hexahedron (Simo-Armero 1992) for "
    "thin and bending-dominated bodies (stent).")
} // namespace evar
