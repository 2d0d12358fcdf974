// Hexahedral solid-shell at finite strain (ANS + EAS) for the graft and
// other thin bodies meshed with one hexahedron through the thickness
// (issue 7; METHOD section 5).
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/mapping.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/lac/lapack_full_matrix.h>

#include <modules/core/cell_kernel.h>
#include <modules/core/checkpoint.h>
#include <modules/core/tensor_utilities.h>
#include <modules/elements/enhanced_parameters.h>
#include <modules/elements/solid_shell_kernel.h>
#include <modules/elements/static_condensation.h>
#include <modules/elements/voigt.h>

#include <algorithm>
#include <array>
#include <map>
#include <sstream>
#include <type_traits>

#include <Eigen/Dense>

namespace evar
{
  namespace
  {
    /** Gradient of the trilinear shape function of vertex v with respect to xi
     * in [-1,1]^3. */
    Tensor<1, 3>
    shape_grad(const unsigned int v, const Point<3> &xi)
    {
      double s[3], f[3];
      for (unsigned int d = 0; d < 3; ++d)
        {
          s[d] = ((v >> d) & 1u) ? 1. : -1.;
          f[d] = 0.5 * (1. + s[d] * xi[d]);
        }
      Tensor<1, 3> g;
      g[0] = 0.5 * s[0] * f[1] * f[2];
      g[1] = 0.5 * s[1] * f[0] * f[2];
      g[2] = 0.5 * s[2] * f[0] * f[1];
      return g;
    }

    std::array<double, 3>
    mean_edge_lengths(const std::array<Point<3>, 8> &X)
    {
      std::array<double, 3> L = {{0., 0., 0.}};
      for (unsigned int d = 0; d < 3; ++d)
        for (unsigned int v = 0; v < 8; ++v)
          if (((v >> d) & 1u) == 0)
            L[d] += 0.25 * X[v].distance(X[v + (1u << d)]);
      return L;
    }
  } // namespace

  double
  solid_shell_thickness_ratio(const std::array<Point<3>, 8> &vertices)
  {
    std::array<double, 3> L = mean_edge_lengths(vertices);
    std::sort(L.begin(), L.end());
    return L[0] / L[1];
  }

  unsigned int
  solid_shell_thickness_axis(const std::array<Point<3>, 8> &vertices,
                             const double                   max_ratio)
  {
    const std::array<double, 3> L = mean_edge_lengths(vertices);
    const unsigned int t = std::min_element(L.begin(), L.end()) - L.begin();
    const double       second = std::min(L[(t + 1) % 3], L[(t + 2) % 3]);
    if (!(L[t] <= max_ratio * second))
      {
        Point<3> centre;
        for (const auto &p : vertices)
          centre += 0.125 * p;
        std::ostringstream msg;
        msg
          << "Element technology 'solid-shell': the cell with centre ("
          << centre
          << ") mm has no clear thickness direction: its mean edge lengths along the three cell "
             "axes are "
          << L[0] << ", " << L[1] << ", " << L[2]
          << " mm, and the shortest is not below " << max_ratio
          << " x the second shortest. The solid-shell needs a thin cell (one "
             "hexahedron through the thickness of a thin body); use 'EAS' or 'displacement' "
             "for this body or mesh it with thin cells.";
        AssertThrow(false, ExcMessage(msg.str()));
      }
    return t;
  }

  /**
   * Eight-node hexahedral solid-shell at finite strain with assumed natural
   * strains (ANS) and enhanced assumed strains (EAS), following Vu-Quoc &
   * Tan 2003 ("Optimal solid shells for non-linear analyses of multilayer
   * composites. I. Statics", CMAME 192) and Klinkel, Gruttmann & Wagner
   * 1999 ("A continuum based three-dimensional shell element for laminated
   * structures", Comput. Struct. 71).
   *
   * Per cell the thickness direction is the unit-cell axis with the
   * shortest mean edge length in the reference (X_ref) geometry
   * (solid_shell_thickness_axis(); a cell that is not clearly thin is an
   * error). In natural coordinates r = (r_1, r_2, r_3) in [-1,1]^3, r_3
   * through the thickness, with covariant base vectors G_k = dX/dr_k and
   * g_k = dx/dr_k = G_k + du/dr_k, the covariant Green-Lagrange components
   * are \f$E_{kl} = \tfrac12(g_k\cdot g_l - G_k\cdot G_l)\f$. Assumed:
   * - transverse shear (Bathe & Dvorkin 1986): E_13 sampled at the
   *   mid-surface edge midpoints A, C = (0, -+1, 0) and interpolated
   *   linearly in r_2, E_23 sampled at D, B = (-+1, 0, 0) and interpolated
   *   in r_1;
   * - transverse normal strain (Betsch & Stein 1995, Bischoff & Ramm
   *   1997): E_33 sampled on the four thickness edges (r_1, r_2) = (+-1,
   *   +-1) and interpolated bilinearly (removes curvature thickness locking);
   * - E_11, E_22, E_12 are those of the trilinear displacement field.
   * The covariant strain goes to Cartesian components with the
   * contravariant basis of the point, \f$E^{u} = E_{kl}\,G^k\otimes G^l\f$
   * (so without the ANS substitution this is exactly the Green-Lagrange
   * strain of the displacement element). Enhanced (Simo & Rifai 1990,
   * with the centre basis as in Klinkel et al. 1999 and Vu-Quoc & Tan):
   * \f$\tilde E = \frac{j_0}{j}\sum_m \alpha_m M^m_{kl}(r)\,\hat
   * G_0^k\otimes\hat G_0^l\f$, j = det(dX/dr), j_0 and \f$\hat G_0^k\f$ (the
   * contravariant basis of the unit-normalised centre covariant basis, so alpha
   * is a dimensionless strain) at the cell centre. 5 modes: thickness E_33 ~
   * r_3 (Poisson thickness locking), and the membrane modes E_11 ~ r_1, E_22 ~
   * r_2, E_12 ~ r_1, E_12 ~ r_2 (in-plane bending). Every mode has zero mean
   * over the cube under the 2x2x2 Gauss rule, so the enhanced strain is
   * L2-orthogonal to constant stresses (patch test).
   *
   * Prestress: the total \f$C = F_p^T (I + 2(E^u + \tilde E)) F_p\f$. For
   * the displacement element this is exactly \f$(F_u F_p)^T F_u F_p\f$;
   * with ANS/EAS it replaces the compatible \f$F_u^T F_u\f$ by the assumed
   * one, and F_p = I gives the plain solid-shell exactly. The energy is
   * \f$\Pi_e = \int \Psi(C) J_p^{-1} dV_X\f$ and with
   * \f$\hat S = F_p S F_p^T\f$ the residuals are
   * \f$R_u = \int \hat S : \partial E^u/\partial u\, J_p^{-1} dV_X\f$,
   * \f$R_\alpha = \int \hat S : \partial\tilde E/\partial\alpha\, J_p^{-1}
   * dV_X\f$. The MULF fold (SolidSystem::fold_prestress) moves the compatible
   * I + Grad u, not the assumed strain, into F_p; the prestress hold
   * iterations absorb the difference (as for EAS).
   *
   * Storage of alpha per CellId and the local Newton are those of
   * EnhancedParameterKernel (enhanced_parameters.h, shared with the EAS
   * kernel). The tangent (default 'Tangent = analytic',
   * residual_and_tangent()): the strain operator of the assumed and the
   * enhanced strains by hand, the law's own stress and material tangent, K =
   * B^T CC B / 4 + the geometric part of the ANS strains, condensed K_uu -
   * K_ua K_aa^{-1} K_au with fixed-size Eigen matrices; the local Newton
   * uses the same K_aa. 'Tangent = AD' keeps the Sacado path (forward AD of
   * the residual over the 24 dofs and the 5 alphas, add_condensed in
   * static_condensation.h), the reference of
   * tests/unit/analytic_kernel_tangents.cc (equal to round-off) and about
   * 6 times slower (benchmarks/element_kernels).
   *
   * Output (point_results): the assumed C has no deformation gradient;
   * the kernel reports F* = R U*, R the rotation of the compatible
   * F_u F_p and U* = C^{1/2} of the assumed C, so the Cauchy stress,
   * Green-Lagrange strain and det F = (det C)^{1/2} are those of the
   * assumed strain.
   *
   * Limits: Q1 and 2x2x2 Gauss only. ANS interpolates covariant
   * components, so the patch test is passed exactly on meshes whose cells
   * are prisms in the thickness direction (in-plane distortion of any kind,
   * thickness edges parallel within a cell: G_3 constant per cell, G_1, G_2
   * independent of r_3); cells warped through the thickness pass it only
   * approximately (tests/unit/solid_shell_patch_test.cc measures both).
   */
  template <int dim>
  class SolidShellKernel : public EnhancedParameterKernel<dim, 5>
  {
    static_assert(dim == 3, "The solid-shell kernel is three-dimensional.");
    using Base                               = EnhancedParameterKernel<dim, 5>;
    static constexpr unsigned int n_modes    = 5;
    static constexpr unsigned int n_vertices = 8;
    static constexpr unsigned int n_dofs     = 24;

    /** Enhanced mode m: covariant component (k, l) (and (l, k)) times r_p. */
    struct Mode
    {
      unsigned int k, l, p;
    };
    static constexpr std::array<Mode, n_modes> modes = {
      {{2, 2, 2}, {0, 0, 0}, {1, 1, 1}, {0, 1, 0}, {0, 1, 1}}};

    /** The reference geometry of one cell. */
    struct Geometry
    {
      std::array<Point<3>, n_vertices> X;
      std::array<unsigned int, 3>
        axis; // unit-cell axis of r_1, r_2, r_3 (r_3: thickness)
      std::array<Point<3>, 8> r; // natural coordinates of the quadrature points
      std::array<Tensor<2, 3>, 8>
        J_inv; // rows: contravariant G^k at the quadrature points
      std::array<double, 8> j; // det(dX/dr)
      std::array<std::array<Tensor<1, 3>, n_vertices>, 8>
        dN_q; // dN_v/dr_k at the quadrature points
      Tensor<2, 3>
             J0_inv; // rows: contravariant basis of the normalised centre basis
      double j0 = 0.;
      // Sampling points: 0, 1 (A, C: E_13), 2, 3 (D, B: E_23), 4..7 (corners:
      // E_33).
      std::array<std::array<Tensor<1, 3>, n_vertices>, 8> dN_s;
      std::array<std::array<Tensor<1, 3>, 3>, 8>          G_s;
      std::array<std::array<Tensor<1, 3>, 3>, 8>          G_q;
    };

    /** Per point, for output: assumed C and compatible F = F_u F_p. */
    struct PointKinematics
    {
      SymmetricTensor<2, 3> C;
      Tensor<2, 3>          F;
    };

  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Thickness axis ratio",
        "0.7",
        Patterns::Double(0., 1.),
        "A cell's thickness direction is the cell axis with the shortest mean edge "
        "length; the cell is accepted only if that length is at most this ratio times "
        "the second shortest (otherwise the run stops naming the cell: it is not a "
        "thin cell). Dimensionless. Range: (0, 1).");
      prm.declare_entry(
        "Membrane enhanced modes",
        "true",
        Patterns::Bool(),
        "Whether the four membrane EAS modes (E_11 ~ r_1, E_22 ~ r_2, E_12 ~ r_1, r_2: "
        "in-plane bending without shear locking) are used besides the thickness mode "
        "(E_33 ~ r_3, always). The enhanced Green-Lagrange strain is additive, C = I + "
        "2 (E_u + E~), so a large membrane mode can take det C at a Gauss point towards "
        "zero where the compatible field is far from inverting (a coarse graft cell "
        "folded in deployment): there the volumetric energy's curvature explodes and "
        "Newton stalls (see 'Tangent check'). false: thickness mode only.");
      declare_tangent_parameter(
        prm,
        "the strain operator of the ANS and enhanced strains by hand: K = B^T CC B / 4 "
        "+ the geometric part, condensed with fixed-size Eigen matrices; the local "
        "Newton of the enhanced parameters with the same K_aa",
        "the residual over the 24 dofs and the 5 modes");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      thickness_axis_ratio = prm.get_double("Thickness axis ratio");
      n_active_modes = prm.get_bool("Membrane enhanced modes") ? n_modes : 1;
      tangent_by_ad  = prm.get("Tangent") == "AD";
    }

    void
    initialize(const Mapping<dim>       &mapping,
               const FiniteElement<dim> &fe,
               const Quadrature<dim>    &quadrature) override
    {
      AssertThrow(
        fe.degree == 1,
        ExcMessage(
          "Element technology 'solid-shell' is an 8-node hexahedron: it needs "
          "'Finite element degree = 1' (Q1); use 'displacement' for higher degrees."));
      AssertThrow(
        fe.dofs_per_cell == n_dofs && fe.n_components() == 3,
        ExcMessage(
          "Element technology 'solid-shell' needs the vector Q1 element."));
      AssertThrow(
        quadrature.size() == 8,
        ExcMessage(
          "Element technology 'solid-shell' needs the 2x2x2 Gauss rule of Q1."));
      reference_mapping = &mapping;
      for (unsigned int i = 0; i < n_dofs; ++i)
        {
          component[i] = fe.system_to_component_index(i).first;
          vertex[i]    = fe.system_to_component_index(i).second;
          AssertThrow(vertex[i] < n_vertices, ExcInternalError());
        }
      for (unsigned int q = 0; q < 8; ++q)
        {
          for (unsigned int d = 0; d < 3; ++d)
            xi_q[q][d] = 2. * quadrature.point(q)[d] - 1.;
          weight_q[q] = 8. * quadrature.weight(q); // unit cube -> [-1,1]^3
        }
    }

    bool
    assemble(const CellContext<dim> &ctx,
             FullMatrix<double>     *K,
             Vector<double>         &R) override
    {
      AssertThrow(
        ctx.law_ad != nullptr,
        ExcMessage(
          "Element technology 'solid-shell' needs the AD instance of the body's law."));
      Geometry geo;
      compute_geometry(ctx, geo);
      std::array<double, n_dofs> u;
      for (unsigned int i = 0; i < n_dofs; ++i)
        u[i] = (*ctx.local_displacement)[i];
      std::array<double, n_modes> alpha;
      if (!tangent_by_ad)
        return assemble_analytic(ctx, geo, u, K, R);
      if (!Base::condense(
            ctx.cell->id(), local_residual(ctx, geo, u), 1e-12, alpha))
        return false;

      if (K == nullptr)
        {
          std::array<double, n_dofs>  r;
          std::array<double, n_modes> r_a;
          if (!residual<double>(ctx, *ctx.law, geo, u, alpha, r, r_a, nullptr))
            return false;
          for (unsigned int i = 0; i < n_dofs; ++i)
            R[i] += r[i];
          return true;
        }

      constexpr unsigned int m = n_dofs + n_modes;
      static_assert(m <= max_ad_derivatives,
                    "the solid-shell's AD derivatives exceed ADNumber's size");
      std::array<ADNumber, n_dofs>  u_ad, r;
      std::array<ADNumber, n_modes> a_ad, r_a;
      for (unsigned int i = 0; i < n_dofs; ++i)
        u_ad[i] = ADNumber(m, i, u[i]);
      for (unsigned int k = 0; k < n_modes; ++k)
        a_ad[k] = ADNumber(m, n_dofs + k, alpha[k]);
      if (!residual<ADNumber>(
            ctx, *ctx.law_ad, geo, u_ad, a_ad, r, r_a, nullptr))
        return false;

      // K = K_uu - K_ua K_aa^{-1} K_au.
      add_condensed(r, r_a, n_dofs, n_modes, R, *K);
      return true;
    }

    void
    point_results(const CellContext<dim>        &ctx,
                  std::vector<PointResult<dim>> &results) override
    {
      Geometry geo;
      compute_geometry(ctx, geo);
      std::array<double, n_dofs> u;
      for (unsigned int i = 0; i < n_dofs; ++i)
        u[i] = (*ctx.local_displacement)[i];
      std::array<double, n_modes> alpha =
        Base::stored_parameters(ctx.cell->id());
      if (!(tangent_by_ad ?
              Base::solve_local(local_residual(ctx, geo, u), 1e-12, alpha) :
              Base::solve_local_with_jacobian(local_jacobian(ctx, geo, u),
                                              1e-12,
                                              alpha)))
        alpha.fill(0.);
      std::array<double, n_dofs>   r;
      std::array<double, n_modes>  r_a;
      std::vector<PointKinematics> kin;
      residual<double>(ctx, *ctx.law, geo, u, alpha, r, r_a, &kin);
      results.resize(8);
      for (unsigned int q = 0; q < 8; ++q)
        {
          const auto &state = *(*ctx.states)[q];
          if (q >= kin.size()) // inverted point: zero stress, det F = 0
            {
              results[q]          = PointResult<dim>();
              results[q].jacobian = 0.;
              continue;
            }
          const Tensor<2, 3> F_star =
            rotation(kin[q].F) * Tensor<2, 3>(sqrt_spd(kin[q].C));
          results[q] = point_result(*ctx.law, F_star, state.fields);
        }
    }

  private:
    static SymmetricTensor<2, 3>
    sqrt_spd(const SymmetricTensor<2, 3> &C)
    {
      const auto            eig = eigenvectors(C);
      SymmetricTensor<2, 3> U;
      for (const auto &e : eig)
        U += std::sqrt(std::max(e.first, 0.)) *
             symmetrize(outer_product(e.second, e.second));
      return U;
    }

    /** Rotation of the polar decomposition F = R U (det F > 0). */
    static Tensor<2, 3>
    rotation(const Tensor<2, 3> &F)
    {
      const SymmetricTensor<2, 3> U = sqrt_spd(symmetrize(transpose(F) * F));
      return F * Tensor<2, 3>(invert(U));
    }


    Point<3>
    unit_point(const Geometry &geo, const Point<3> &r) const
    {
      Point<3> xi;
      for (unsigned int k = 0; k < 3; ++k)
        xi[geo.axis[k]] = r[k];
      return xi;
    }

    /** dN_v/dr_k (natural, thickness-last coordinates) at r. */
    void
    natural_gradients(const Geometry                       &geo,
                      const Point<3>                       &r,
                      std::array<Tensor<1, 3>, n_vertices> &dN) const
    {
      const Point<3> xi = unit_point(geo, r);
      for (unsigned int v = 0; v < n_vertices; ++v)
        {
          const Tensor<1, 3> g = shape_grad(v, xi);
          for (unsigned int k = 0; k < 3; ++k)
            dN[v][k] = g[geo.axis[k]];
        }
    }

    void
    covariant_basis(const Geometry                             &geo,
                    const std::array<Tensor<1, 3>, n_vertices> &dN,
                    std::array<Tensor<1, 3>, 3>                &G) const
    {
      for (unsigned int k = 0; k < 3; ++k)
        {
          G[k] = 0.;
          for (unsigned int v = 0; v < n_vertices; ++v)
            G[k] += dN[v][k] * geo.X[v];
        }
    }

    static Tensor<2, 3>
    columns(const std::array<Tensor<1, 3>, 3> &G)
    {
      Tensor<2, 3> J;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int k = 0; k < 3; ++k)
          J[i][k] = G[k][i];
      return J;
    }

    void
    compute_geometry(const CellContext<dim> &ctx, Geometry &geo) const
    {
      const auto vertices = reference_mapping->get_vertices(ctx.cell);
      for (unsigned int v = 0; v < n_vertices; ++v)
        geo.X[v] = vertices[v];
      const unsigned int t =
        solid_shell_thickness_axis(geo.X, thickness_axis_ratio);
      geo.axis = {
        {(t + 1) % 3, (t + 2) % 3, t}}; // cyclic: det(dX/dr) = det(dX/dxi)
      for (unsigned int q = 0; q < 8; ++q)
        {
          for (unsigned int k = 0; k < 3; ++k)
            geo.r[q][k] = xi_q[q][geo.axis[k]];
          natural_gradients(geo, geo.r[q], geo.dN_q[q]);
          covariant_basis(geo, geo.dN_q[q], geo.G_q[q]);
          const Tensor<2, 3> J = columns(geo.G_q[q]);
          geo.j[q]             = determinant(J);
          AssertThrow(geo.j[q] > 0.,
                      ExcMessage(
                        "Element technology 'solid-shell': a reference cell is "
                        "inverted (det J <= 0); check the mesh."));
          geo.J_inv[q] = invert(J);
        }
      std::array<Tensor<1, 3>, n_vertices> dN0;
      std::array<Tensor<1, 3>, 3>          G0;
      natural_gradients(geo, Point<3>(), dN0);
      covariant_basis(geo, dN0, G0);
      geo.j0 = determinant(columns(G0));
      for (unsigned int k = 0; k < 3; ++k)
        G0[k] /= G0[k].norm();
      geo.J0_inv = invert(columns(G0));

      const std::array<Point<3>, 8> samples = {{Point<3>(0, -1, 0),
                                                Point<3>(0, 1, 0),
                                                Point<3>(-1, 0, 0),
                                                Point<3>(1, 0, 0),
                                                Point<3>(-1, -1, 0),
                                                Point<3>(1, -1, 0),
                                                Point<3>(-1, 1, 0),
                                                Point<3>(1, 1, 0)}};
      for (unsigned int s = 0; s < 8; ++s)
        {
          natural_gradients(geo, samples[s], geo.dN_s[s]);
          covariant_basis(geo, geo.dN_s[s], geo.G_s[s]);
        }
    }

    /** g_k = G_k + sum_v u_v dN_v/dr_k. */
    template <typename Number>
    void
    current_basis(const std::array<Tensor<1, 3, Number>, n_vertices> &U,
                  const std::array<Tensor<1, 3>, n_vertices>         &dN,
                  const std::array<Tensor<1, 3>, 3>                  &G,
                  std::array<Tensor<1, 3, Number>, 3>                &g) const
    {
      for (unsigned int k = 0; k < 3; ++k)
        {
          for (unsigned int a = 0; a < 3; ++a)
            g[k][a] = G[k][a];
          for (unsigned int v = 0; v < n_vertices; ++v)
            for (unsigned int a = 0; a < 3; ++a)
              g[k][a] += dN[v][k] * U[v][a];
        }
    }

    /**
     * Residuals R_u (24; left zero unless @p need_r_u) and R_alpha of the
     * cell at (u, alpha); false if a point inverts. With @p kinematics
     * (Number = double) also the assumed C and the compatible F per point.
     */
    template <typename Number>
    bool
    residual(const CellContext<dim>            &ctx,
             const MaterialLaw<dim, Number>    &law,
             const Geometry                    &geo,
             const std::array<Number, n_dofs>  &u,
             const std::array<Number, n_modes> &alpha,
             std::array<Number, n_dofs>        &r,
             std::array<Number, n_modes>       &r_a,
             std::vector<PointKinematics>      *kinematics,
             const bool                         need_r_u = true) const
    {
      for (auto &x : r)
        x = 0.;
      for (auto &x : r_a)
        x = 0.;
      std::array<Tensor<1, 3, Number>, n_vertices> U;
      for (unsigned int i = 0; i < n_dofs; ++i)
        U[vertex[i]][component[i]] = u[i];

      // Covariant strains and their derivatives dE/du_{v,a} at the sampling
      // points.
      std::array<Number, 8>                                       E_s;
      std::array<std::array<Tensor<1, 3, Number>, n_vertices>, 8> dE_s;
      for (unsigned int s = 0; s < 8; ++s)
        {
          std::array<Tensor<1, 3, Number>, 3> g;
          current_basis(U, geo.dN_s[s], geo.G_s[s], g);
          const unsigned int k = s < 2 ? 0 : (s < 4 ? 1 : 2); // E_k3
          E_s[s] = 0.5 * (g[k] * g[2] - geo.G_s[s][k] * geo.G_s[s][2]);
          for (unsigned int v = 0; v < n_vertices; ++v)
            for (unsigned int a = 0; a < 3; ++a)
              dE_s[s][v][a] = 0.5 * (geo.dN_s[s][v][k] * g[2][a] +
                                     geo.dN_s[s][v][2] * g[k][a]);
        }

      for (unsigned int q = 0; q < 8; ++q)
        {
          const auto                         &state = *(*ctx.states)[q];
          const Point<3>                     &rq    = geo.r[q];
          const Tensor<2, 3>                 &Ji    = geo.J_inv[q];
          std::array<Tensor<1, 3, Number>, 3> g;
          current_basis(U, geo.dN_q[q], geo.G_q[q], g);

          // Compatible F_u = g_k (x) G^k; inversion check.
          Tensor<2, 3, Number> F_u;
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int b = 0; b < 3; ++b)
              for (unsigned int k = 0; k < 3; ++k)
                F_u[a][b] += g[k][a] * Ji[k][b];
          if (!(determinant(F_u) > 0.))
            return false;

          // Interpolation weights of the sampling points at this point.
          std::array<double, 8> c;
          c[0] = 0.5 * (1. - rq[1]);
          c[1] = 0.5 * (1. + rq[1]);
          c[2] = 0.5 * (1. - rq[0]);
          c[3] = 0.5 * (1. + rq[0]);
          c[4] = 0.25 * (1. - rq[0]) * (1. - rq[1]);
          c[5] = 0.25 * (1. + rq[0]) * (1. - rq[1]);
          c[6] = 0.25 * (1. - rq[0]) * (1. + rq[1]);
          c[7] = 0.25 * (1. + rq[0]) * (1. + rq[1]);

          Tensor<2, 3, Number> E_cov;
          for (unsigned int k = 0; k < 2; ++k)
            for (unsigned int l = 0; l < 2; ++l)
              E_cov[k][l] = 0.5 * (g[k] * g[l] - geo.G_q[q][k] * geo.G_q[q][l]);
          E_cov[0][2] = c[0] * E_s[0] + c[1] * E_s[1];
          E_cov[1][2] = c[2] * E_s[2] + c[3] * E_s[3];
          E_cov[2][2] =
            c[4] * E_s[4] + c[5] * E_s[5] + c[6] * E_s[6] + c[7] * E_s[7];
          E_cov[2][0] = E_cov[0][2];
          E_cov[2][1] = E_cov[1][2];

          // Enhanced covariant strain (normalised centre basis).
          Tensor<2, 3, Number> E_enh;
          const double         scale = geo.j0 / geo.j[q];
          for (unsigned int m = 0; m < n_active_modes; ++m)
            {
              const Number e = scale * rq[modes[m].p] * alpha[m];
              E_enh[modes[m].k][modes[m].l] += e;
              if (modes[m].k != modes[m].l)
                E_enh[modes[m].l][modes[m].k] += e;
            }

          // Cartesian E = J^{-T} E_cov J^{-1} + J0^{-T} E_enh J0^{-1}; C =
          // F_p^T (I + 2E) F_p.
          const Tensor<2, 3> Jit = transpose(Ji);
          const Tensor<2, 3> J0i = geo.J0_inv, J0it = transpose(geo.J0_inv);
          const Tensor<2, 3, Number> E = Jit * E_cov * Ji + J0it * E_enh * J0i;
          Tensor<2, 3, Number>       F_p;
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int b = 0; b < 3; ++b)
              F_p[a][b] = state.prestress_deformation_gradient[a][b];
          Tensor<2, 3, Number> C_u = 2. * E;
          for (unsigned int a = 0; a < 3; ++a)
            C_u[a][a] += 1.;
          const SymmetricTensor<2, 3, Number> C =
            symmetrize(transpose(F_p) * C_u * F_p);
          if (!(determinant(C) > 0.))
            return false;
          if constexpr (std::is_same_v<Number, double>)
            if (kinematics != nullptr)
              kinematics->push_back({C, F_u * F_p});

          const SymmetricTensor<2, 3, Number> S =
            law.second_piola_kirchhoff(C, state.fields);
          const Tensor<2, 3, Number> S_hat =
            F_p * Tensor<2, 3, Number>(S) * transpose(F_p);
          const Tensor<2, 3, Number> S_cov = Ji * S_hat * Jit; // S^{kl}
          const Tensor<2, 3, Number> S_0 =
            J0i * S_hat * J0it; // against the centre basis
          const double dV = weight_q[q] * geo.j[q] /
                            determinant(state.prestress_deformation_gradient);

          for (unsigned int i = 0; i < (need_r_u ? n_dofs : 0); ++i)
            {
              const unsigned int v = vertex[i], a = component[i];
              Number             ri = 0.;
              for (unsigned int k = 0; k < 2; ++k)
                for (unsigned int l = 0; l < 2; ++l)
                  ri += S_cov[k][l] * geo.dN_q[q][v][k] * g[l][a];
              ri += 2. * S_cov[0][2] *
                    (c[0] * dE_s[0][v][a] + c[1] * dE_s[1][v][a]);
              ri += 2. * S_cov[1][2] *
                    (c[2] * dE_s[2][v][a] + c[3] * dE_s[3][v][a]);
              ri += S_cov[2][2] * (c[4] * dE_s[4][v][a] + c[5] * dE_s[5][v][a] +
                                   c[6] * dE_s[6][v][a] + c[7] * dE_s[7][v][a]);
              r[i] += ri * dV;
            }
          for (unsigned int m = 0; m < n_active_modes; ++m)
            {
              const double f = (modes[m].k == modes[m].l ? 1. : 2.) * scale *
                               rq[modes[m].p] * dV;
              r_a[m] += f * S_0[modes[m].k][modes[m].l];
            }
        }
      // An unused mode: R_alpha = alpha (so alpha = 0, and K_aa stays
      // regular with no coupling to u: the condensation drops it exactly).
      for (unsigned int m = n_active_modes; m < n_modes; ++m)
        r_a[m] = alpha[m];
      return true;
    }

    static constexpr unsigned int n_q = n_dofs + n_modes;
    using CellMatrix                  = Eigen::Matrix<double, n_q, n_q>;

    /**
     * 'Tangent = analytic': alpha by the local Newton with the analytic
     * K_aa, then R_u and the condensed K_uu - K_ua K_aa^{-1} K_au.
     */
    bool
    assemble_analytic(const CellContext<dim>           &ctx,
                      const Geometry                   &geo,
                      const std::array<double, n_dofs> &u,
                      FullMatrix<double>               *K,
                      Vector<double>                   &R)
    {
      std::array<double, n_modes> alpha;
      if (!Base::condense_with_jacobian(
            ctx.cell->id(), local_jacobian(ctx, geo, u), 1e-12, alpha))
        return false;
      std::array<double, n_dofs>  r;
      std::array<double, n_modes> r_a;
      CellMatrix                  Kc;
      if (!residual_and_tangent(
            ctx, geo, u, alpha, true, K != nullptr, r, r_a, Kc))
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
    local_jacobian(const CellContext<dim>           &ctx,
                   const Geometry                   &geo,
                   const std::array<double, n_dofs> &u) const
    {
      return [this, &ctx, &geo, &u](const std::array<double, n_modes> &a,
                                    std::array<double, n_modes>       &r_a,
                                    typename Base::LocalMatrix        &K_aa) {
        std::array<double, n_dofs> r;
        CellMatrix                 Kc;
        if (!residual_and_tangent(ctx, geo, u, a, false, true, r, r_a, Kc))
          return false;
        K_aa = Kc.template bottomRightCorner<n_modes, n_modes>();
        return true;
      };
    }

    /**
     * The residuals of residual() in double and, with @p need_tangent,
     * their derivatives by (u, alpha) by hand: false if a point inverts.
     * With @p need_u false only R_alpha and K_aa (the local Newton).
     *
     * Per point, with the covariant strain E_cov(u) (ANS) and the enhanced
     * one linear in alpha, dC = 2 M^T dE_cov M + 2 M_0^T dE_enh M_0 (M = J^{-1}
     * F_p, M_0 = J_0^{-1} F_p) is linear in the strain increments: in Voigt
     * form b_I = T B_cov,I with the 6x6 map T. R_I = 1/2 S : dC_I,
     * K_IJ = 1/4 b_I . CC b_J + S^cov : d^2 E_cov/du_I du_J (the geometric
     * part, u-u only: E_cov is quadratic in u, linear in alpha), CC = 2
     * dS/dC from the law (MaterialLaw::stress_and_tangent).
     */
    bool
    residual_and_tangent(const CellContext<dim>            &ctx,
                         const Geometry                    &geo,
                         const std::array<double, n_dofs>  &u,
                         const std::array<double, n_modes> &alpha,
                         const bool                         need_u,
                         const bool                         need_tangent,
                         std::array<double, n_dofs>        &r,
                         std::array<double, n_modes>       &r_a,
                         CellMatrix                        &K) const
    {
      r.fill(0.);
      r_a.fill(0.);
      K.setZero();
      std::array<Tensor<1, 3>, n_vertices> U;
      for (unsigned int i = 0; i < n_dofs; ++i)
        U[vertex[i]][component[i]] = u[i];

      // Covariant strains, dE/du_{v,a} at the sampling points.
      std::array<double, 8>                               E_s;
      std::array<std::array<Tensor<1, 3>, n_vertices>, 8> dE_s;
      for (unsigned int s = 0; s < 8; ++s)
        {
          std::array<Tensor<1, 3>, 3> g;
          current_basis(U, geo.dN_s[s], geo.G_s[s], g);
          const unsigned int k = s < 2 ? 0 : (s < 4 ? 1 : 2); // E_k3
          E_s[s] = 0.5 * (g[k] * g[2] - geo.G_s[s][k] * geo.G_s[s][2]);
          for (unsigned int v = 0; v < n_vertices; ++v)
            dE_s[s][v] =
              0.5 * (geo.dN_s[s][v][k] * g[2] + geo.dN_s[s][v][2] * g[k]);
        }

      for (unsigned int q = 0; q < 8; ++q)
        {
          const auto                 &state = *(*ctx.states)[q];
          const Point<3>             &rq    = geo.r[q];
          const Tensor<2, 3>         &Ji    = geo.J_inv[q];
          const auto                 &dN    = geo.dN_q[q];
          std::array<Tensor<1, 3>, 3> g;
          current_basis(U, dN, geo.G_q[q], g);

          Tensor<2, 3> F_u;
          for (unsigned int k = 0; k < 3; ++k)
            F_u += outer_product(g[k], Ji[k]);
          if (!(determinant(F_u) > 0.))
            return false;

          const std::array<double, 8> c = {
            {0.5 * (1. - rq[1]),
             0.5 * (1. + rq[1]),
             0.5 * (1. - rq[0]),
             0.5 * (1. + rq[0]),
             0.25 * (1. - rq[0]) * (1. - rq[1]),
             0.25 * (1. + rq[0]) * (1. - rq[1]),
             0.25 * (1. - rq[0]) * (1. + rq[1]),
             0.25 * (1. + rq[0]) * (1. + rq[1])}};

          Tensor<2, 3> E_cov;
          for (unsigned int k = 0; k < 2; ++k)
            for (unsigned int l = 0; l < 2; ++l)
              E_cov[k][l] = 0.5 * (g[k] * g[l] - geo.G_q[q][k] * geo.G_q[q][l]);
          E_cov[0][2] = E_cov[2][0] = c[0] * E_s[0] + c[1] * E_s[1];
          E_cov[1][2] = E_cov[2][1] = c[2] * E_s[2] + c[3] * E_s[3];
          E_cov[2][2] =
            c[4] * E_s[4] + c[5] * E_s[5] + c[6] * E_s[6] + c[7] * E_s[7];

          const double scale = geo.j0 / geo.j[q];
          Tensor<2, 3> E_enh;
          for (unsigned int m = 0; m < n_active_modes; ++m)
            {
              const double e = scale * rq[modes[m].p] * alpha[m];
              E_enh[modes[m].k][modes[m].l] += e;
              if (modes[m].k != modes[m].l)
                E_enh[modes[m].l][modes[m].k] += e;
            }

          const Tensor<2, 3> &F_p = state.prestress_deformation_gradient;
          const Tensor<2, 3>  M = Ji * F_p, M0 = geo.J0_inv * F_p;
          // C = F_p^T F_p + 2 M^T E_cov M + 2 M0^T E_enh M0.
          const Tensor<2, 3> C_full = transpose(F_p) * F_p +
                                      2. * (transpose(M) * E_cov * M) +
                                      2. * (transpose(M0) * E_enh * M0);
          const SymmetricTensor<2, 3> C = symmetrize(C_full);
          if (!(determinant(C) > 0.))
            return false;
          SymmetricTensor<2, 3> S;
          SymmetricTensor<4, 3> CC;
          ctx.law->stress_and_tangent(C, state.fields, S, CC);
          const double dV = weight_q[q] * geo.j[q] / determinant(F_p);

          // b = T a: engineering Voigt of dC from the tensor Voigt a of a
          // symmetric covariant increment, for M and M0.
          const Eigen::Matrix<double, 6, 6> T  = voigt::congruence(M),
                                            T0 = voigt::congruence(M0);

          // Strain operator: columns 0..23 the dofs, 24.. the modes.
          Eigen::Matrix<double, 6, n_q> B;
          B.setZero();
          if (need_u)
            {
              Eigen::Matrix<double, 6, n_dofs> B_cov;
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  const unsigned int v = vertex[i], a = component[i];
                  B_cov(0, i) = dN[v][0] * g[0][a];
                  B_cov(1, i) = dN[v][1] * g[1][a];
                  B_cov(3, i) = 0.5 * (dN[v][0] * g[1][a] + dN[v][1] * g[0][a]);
                  B_cov(4, i) = c[0] * dE_s[0][v][a] + c[1] * dE_s[1][v][a];
                  B_cov(5, i) = c[2] * dE_s[2][v][a] + c[3] * dE_s[3][v][a];
                  B_cov(2, i) = c[4] * dE_s[4][v][a] + c[5] * dE_s[5][v][a] +
                                c[6] * dE_s[6][v][a] + c[7] * dE_s[7][v][a];
                }
              B.template leftCols<n_dofs>() = T * B_cov;
            }
          for (unsigned int m = 0; m < n_active_modes; ++m)
            B.col(n_dofs + m) = T0.col(voigt::index[modes[m].k][modes[m].l]) *
                                (scale * rq[modes[m].p]);

          const Eigen::Matrix<double, 6, 1>   s_v = voigt::stress(S);
          const Eigen::Matrix<double, n_q, 1> r_q =
            (0.5 * dV) * (B.transpose() * s_v);
          if (need_u)
            for (unsigned int i = 0; i < n_dofs; ++i)
              r[i] += r_q[i];
          for (unsigned int m = 0; m < n_active_modes; ++m)
            r_a[m] += r_q[n_dofs + m];
          if (!need_tangent)
            continue;

          add_material_part<n_dofs, n_modes>(
            B, voigt::tangent(CC), 0.25 * dV, !need_u, K);
          if (!need_u)
            continue; // the geometric part is u-u only

          // Geometric part: S^cov : d^2 E_cov / du_{v,a} du_{w,a}.
          const Tensor<2, 3> S_cov =
            Ji * F_p * Tensor<2, 3>(S) * transpose(F_p) * transpose(Ji);
          double Gq[n_vertices][n_vertices];
          for (unsigned int v = 0; v < n_vertices; ++v)
            for (unsigned int w = 0; w < n_vertices; ++w)
              {
                double h = 0.;
                for (unsigned int k = 0; k < 2; ++k)
                  for (unsigned int l = 0; l < 2; ++l)
                    h += S_cov[k][l] * dN[v][k] * dN[w][l];
                for (unsigned int s = 0; s < 8; ++s)
                  {
                    const unsigned int k = s < 2 ? 0 : (s < 4 ? 1 : 2);
                    const double       f =
                      s < 4 ? 2. * S_cov[k][2] : S_cov[2][2]; // E_k3 twice
                    const auto &dNs = geo.dN_s[s];
                    h += f * c[s] * 0.5 *
                         (dNs[v][k] * dNs[w][2] + dNs[v][2] * dNs[w][k]);
                  }
                Gq[v][w] = h * dV;
              }
          for (unsigned int i = 0; i < n_dofs; ++i)
            for (unsigned int j = 0; j < n_dofs; ++j)
              if (component[i] == component[j])
                K(i, j) += Gq[vertex[i]][vertex[j]];
        }
      for (unsigned int m = n_active_modes; m < n_modes; ++m)
        {
          r_a[m]                    = alpha[m];
          K(n_dofs + m, n_dofs + m) = 1.;
        }
      return true;
    }

    /**
     * R_alpha of the cell at fixed u as a function of alpha (with the
     * derivatives by alpha), for EnhancedParameterKernel::solve_local.
     */
    auto
    local_residual(const CellContext<dim>           &ctx,
                   const Geometry                   &geo,
                   const std::array<double, n_dofs> &u) const
    {
      std::array<ADNumber, n_dofs> u_ad;
      for (unsigned int i = 0; i < n_dofs; ++i)
        u_ad[i] = u[i];
      return [this, &ctx, &geo, u_ad](const std::array<ADNumber, n_modes> &a,
                                      std::array<ADNumber, n_modes> &r_a) {
        std::array<ADNumber, n_dofs> r;
        return residual<ADNumber>(
          ctx, *ctx.law_ad, geo, u_ad, a, r, r_a, nullptr, false);
      };
    }

    const Mapping<dim>              *reference_mapping = nullptr;
    std::array<unsigned int, n_dofs> component, vertex;
    std::array<Point<3>, 8>          xi_q;
    std::array<double, 8>            weight_q;
    double                           thickness_axis_ratio = 0.7;
    /** The modes used: the first n_active_modes of 'modes' (the thickness mode
     * first); the others stay 0. */
    unsigned int n_active_modes = n_modes;
    /** 'Tangent = AD': the Sacado reference path instead of the analytic one.
     */
    bool tangent_by_ad = false;
  };

  EVAR_REGISTER_CELL_KERNEL(
    SolidShellKernel,
    "solid-shell",
    "8-node hexahedral solid-shell (ANS transverse shear and thickness strain, "
    "5 EAS modes), one element through the thickness of thin bodies (graft).")
} // namespace evar
