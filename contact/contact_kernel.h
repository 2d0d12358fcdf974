#pragma once
// Mortar penalty contact at slave nodes (METHOD (E4), (E5)): the mortar
// integrals of one slave/master face pair, differentiated with Sacado with
// respect to the pair's 24 nodal coordinates, and the nodal contact law that
// combines the pairs around a slave node into its weighted gap, pressure and
// friction traction, differentiated with respect to every coordinate those
// pairs touch.
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <deal.II/lac/full_matrix.h>

#include <Sacado.hpp>
#include <contact/mortar_segment.h>
#include <modules/core/ad_number.h>

#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace evar
{
  namespace contact
  {
    using namespace dealii;

    /**
     * Number type of the pair integrals: derivatives by the pair's 24
     * coordinates, of compile-time number (SFad: its loops have a fixed
     * length; SLFad's run to a runtime size; deal.II's tensor traits for both
     * in modules/core/ad_number.h).
     */
    using PairAD = Sacado::Fad::SFad<double, 24>;
    /** Number type of the nodal law: derivatives by the coordinates of all
     * pairs around a node. */
    using NodeAD = Sacado::Fad::DFad<double>;

    /** State of one slave node in contact (owned by this rank). */
    struct ContactPoint
    {
      std::array<types::global_dof_index, 3> dofs{};
      Point<3>                               x; // current position of the node
      double weight = 0.; // nodal mortar area A_j = int N_j dA (mm^2)
      double gap =
        0.; // weighted gap g_j = int N_j g dA / A_j (mm), < 0: penetration
      double       pressure = 0.;   // p_j >= 0 (MPa)
      Tensor<1, 3> normal;          // unit nodal normal (slave outward)
      Tensor<1, 3> weighted_normal; // int N_j n dA (mm^2)
      Tensor<1, 3> tangential;      // tangential traction on the slave (MPa)
      bool         slip = false;
      /** A_j split by the boundary id of the slave faces around the node. */
      std::vector<std::pair<types::boundary_id, double>> areas;
      types::boundary_id                                 boundary =
        0; // of the first slave face around the node
    };

    /** Penalty law of a contact node. */
    struct PairLaw
    {
      double eps_n                = 0.; // normal penalty (MPa/mm)
      double eps_t                = 0.; // tangential penalty (MPa/mm)
      double mu                   = 0.; // Coulomb coefficient
      double active_tolerance     = 0.; // a node is active if g_j <= this (mm)
      unsigned int segment_degree = 4;
    };

    /**
     * Mortar integrals of a slave face s against a master face m over their
     * overlap (segment_integration_points), for each slave vertex a:
     *   gap[a]    = int N_a g dA,  g = (x_m(eta) - x_s(xi)) . n,
     *   area[a]   = int N_a dA,
     *   normal[a] = int N_a n dA,
     *   slip[a]   = int N_a [(x_s - x_s,old)(xi) - (x_m - x_m,old)(eta)] dA,
     *   phi[a][b] = int N_a Nhat_b n dA,  psi[a][b] = int N_a Nhat_b dA,
     * with Nhat_b = N^s_b for b < 4 and -N^m_{b-4} for b >= 4 and n the
     * slave's outward unit normal at xi. The residual of a nodal pressure p
     * and traction t at vertex a is r_{3b+d} = p phi[a][b][d] - t_d psi[a][b].
     */
    template <typename Number>
    struct PairIntegrals
    {
      std::array<Number, 4>                              gap, area;
      std::array<Tensor<1, 3, Number>, 4>                normal, slip;
      std::array<std::array<Tensor<1, 3, Number>, 8>, 4> phi;
      std::array<std::array<Number, 8>, 4>               psi;
      bool                                               overlap = false;
    };

    namespace internal
    {
      /** out += sign a b; the PairAD version below is the hot loop of the
       * contact assembly. */
      template <typename Number>
      inline void
      add_product(Number       &out,
                  const Number &a,
                  const Number &b,
                  const double  sign)
      {
        out += sign * (a * b);
      }

      /**
       * out += sign a b for the pair's AD numbers as one fixed-length loop
       * over the 24 derivatives (Sacado's expression loops run to the
       * runtime size and build a temporary for every product). @p out has
       * all 24 derivatives (zero_like()); an operand without derivatives (a
       * constant) contributes its value only.
       */
      inline void
      add_product(PairAD       &out,
                  const PairAD &a,
                  const PairAD &b,
                  const double  sign)
      {
        const double av = sign * a.val(), bv = sign * b.val();
        double      *o = &out.fastAccessDx(0);
        if (a.size() > 0 && b.size() > 0)
          {
            const double *ad = &a.fastAccessDx(0), *bd = &b.fastAccessDx(0);
            for (unsigned int i = 0; i < 24; ++i)
              o[i] += av * bd[i] + bv * ad[i];
          }
        else if (b.size() > 0)
          {
            const double *bd = &b.fastAccessDx(0);
            for (unsigned int i = 0; i < 24; ++i)
              o[i] += av * bd[i];
          }
        else if (a.size() > 0)
          {
            const double *ad = &a.fastAccessDx(0);
            for (unsigned int i = 0; i < 24; ++i)
              o[i] += bv * ad[i];
          }
        out.val() += av * b.val();
      }

      /** A zero with room for the derivatives that add_product() writes. */
      template <typename Number>
      inline Number
      zero_like()
      {
        return Number(0.);
      }

      template <>
      inline PairAD
      zero_like<PairAD>()
      {
        return PairAD(24, 0.);
      }
    } // namespace internal

    template <typename Number>
    void
    pair_integrals(const BilinearFace<Number>    &s,
                   const BilinearFace<Number>    &m,
                   const std::array<Point<3>, 4> &s_old,
                   const std::array<Point<3>, 4> &m_old,
                   const unsigned int             degree,
                   PairIntegrals<Number>         &out)
    {
      using internal::add_product;
      const Number zero = internal::zero_like<Number>();
      for (unsigned int a = 0; a < 4; ++a)
        {
          out.gap[a]  = zero;
          out.area[a] = zero;
          for (unsigned int d = 0; d < 3; ++d)
            {
              out.normal[a][d] = zero;
              out.slip[a][d]   = zero;
            }
          for (unsigned int b = 0; b < 8; ++b)
            {
              for (unsigned int d = 0; d < 3; ++d)
                out.phi[a][b][d] = zero;
              out.psi[a][b] = zero;
            }
        }
      const auto pts = segment_integration_points(s, m, degree);
      out.overlap    = !pts.empty();
      // The slave tangents are linear in the other coordinate (a bilinear
      // face): t0 = a0 + xi_1 b0, t1 = a1 + xi_0 b1, from edge vectors once
      // per pair instead of the shape derivatives at every point.
      Tensor<1, 3, Number> a0, b0, a1, b1;
      for (unsigned int d = 0; d < 3; ++d)
        {
          a0[d] = s.x[1][d] - s.x[0][d];
          b0[d] = (s.x[3][d] - s.x[2][d]) - a0[d];
          a1[d] = s.x[2][d] - s.x[0][d];
          b1[d] = (s.x[3][d] - s.x[1][d]) - a1[d];
        }
      std::array<Number, 4> wN;
      for (const auto &q : pts)
        {
          // x_s and x_m as BilinearFace::point() computes them, from the
          // shape values that the integrals need anyway.
          const auto Ns = BilinearFace<Number>::shape_values(q.slave_xi);
          const auto Nm = BilinearFace<Number>::shape_values(q.master_xi);
          Tensor<1, 3, Number> xs, xm;
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int d = 0; d < 3; ++d)
              {
                xs[d] += Ns[a] * s.x[a][d];
                xm[d] += Nm[a] * m.x[a][d];
              }
          Tensor<1, 3, Number> du;
          for (unsigned int b = 0; b < 4; ++b)
            for (unsigned int d = 0; d < 3; ++d)
              du[d] += Ns[b] * (s.x[b][d] - s_old[b][d]) -
                       Nm[b] * (m.x[b][d] - m_old[b][d]);
          // The slave's unit normal (BilinearFace::unit_normal()).
          Tensor<1, 3, Number> t0, t1;
          for (unsigned int d = 0; d < 3; ++d)
            {
              t0[d] = a0[d] + q.slave_xi[1] * b0[d];
              t1[d] = a1[d] + q.slave_xi[0] * b1[d];
            }
          const Tensor<1, 3, Number> c  = internal::cross(t0, t1);
          const Number               cn = internal::sqrt_of(Number(c * c));
          Tensor<1, 3, Number>       n;
          for (unsigned int d = 0; d < 3; ++d)
            n[d] = c[d] / cn;
          const Number g = (xm - xs) * n;
          for (unsigned int a = 0; a < 4; ++a)
            wN[a] = q.weight * Ns[a];
          for (unsigned int a = 0; a < 4; ++a)
            {
              add_product(out.gap[a], wN[a], g, 1.);
              out.area[a] += wN[a];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  add_product(out.normal[a][d], wN[a], n[d], 1.);
                  add_product(out.slip[a][d], wN[a], du[d], 1.);
                }
              // The slave-slave block int N_a N_b (n) dA is symmetric in
              // (a, b): b >= a here, the rest copied after the loop.
              for (unsigned int b = a; b < 4; ++b)
                {
                  const Number ws = wN[a] * Ns[b];
                  out.psi[a][b] += ws;
                  for (unsigned int d = 0; d < 3; ++d)
                    add_product(out.phi[a][b][d], ws, n[d], 1.);
                }
              for (unsigned int b = 0; b < 4; ++b)
                {
                  add_product(out.psi[a][4 + b], wN[a], Nm[b], -1.);
                  const Number wm = wN[a] * Nm[b];
                  for (unsigned int d = 0; d < 3; ++d)
                    add_product(out.phi[a][4 + b][d], wm, n[d], -1.);
                }
            }
        }
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int b = 0; b < a; ++b)
          {
            out.psi[a][b] = out.psi[b][a];
            out.phi[a][b] = out.phi[b][a];
          }
    }

    /** One pair around a slave node: its integrals, the node's vertex a in the
       slave face, and the positions of the pair's 24 coordinates among the
       node's variables. */
    struct NodePair
    {
      const PairIntegrals<PairAD> *integrals = nullptr;
      unsigned int                 a         = 0;
      std::array<unsigned int, 24> var{};
    };

    /**
     * Contact law of one slave node j from the pairs around it:
     * A_j = sum area[a], g_j = sum gap[a] / A_j, active if g_j <= tolerance,
     * p_j = -eps_n g_j (E4); with mu > 0 the nodal normal n_j = W_j / |W_j|
     * (W_j = sum normal[a]), the weighted relative tangential increment
     * u_j = P_n sum slip[a] / A_j and the trial traction
     * t_tr = P_n t_old - eps_t u_j; stick if |t_tr| <= mu p_j, else
     * t_j = mu p_j t_tr / |t_tr| (E5). Adds to R (size n_vars) and K
     * (n_vars x n_vars) the residual sum over pairs of
     * p_j phi[a][b][d] - t_j,d psi[a][b] and its exact derivative. Returns
     * false (nothing added) if the node is not active.
     */
    inline bool
    node_contact(const std::vector<NodePair> &pairs,
                 const unsigned int           n_vars,
                 const Tensor<1, 3>          &history,
                 const PairLaw               &law,
                 std::vector<double>         &R,
                 FullMatrix<double>          *K,
                 ContactPoint                &state)
    {
      // out += v, v's 24 derivatives scattered to the node's variables.
      const auto add = [](NodeAD                             &out,
                          const PairAD                       &v,
                          const std::array<unsigned int, 24> &var) {
        out.val() += v.val();
        for (unsigned int k = 0; k < 24; ++k)
          out.fastAccessDx(var[k]) += v.dx(k);
      };
      NodeAD               G(n_vars, 0.), A(n_vars, 0.);
      Tensor<1, 3, NodeAD> W, U;
      for (unsigned int d = 0; d < 3; ++d)
        {
          W[d] = NodeAD(n_vars, 0.);
          U[d] = NodeAD(n_vars, 0.);
        }
      for (const auto &p : pairs)
        {
          const auto &I = *p.integrals;
          add(G, I.gap[p.a], p.var);
          add(A, I.area[p.a], p.var);
          for (unsigned int d = 0; d < 3; ++d)
            {
              add(W[d], I.normal[p.a][d], p.var);
              add(U[d], I.slip[p.a][d], p.var);
            }
        }
      if (!(A.val() > 0.))
        return false;
      const NodeAD g = G / A;
      if (g.val() > law.active_tolerance)
        return false;
      const NodeAD pn = -law.eps_n * g;

      const NodeAD         wn = std::sqrt(W * W);
      Tensor<1, 3, NodeAD> n;
      for (unsigned int d = 0; d < 3; ++d)
        n[d] = W[d] / wn;
      Tensor<1, 3, NodeAD> t;
      for (unsigned int d = 0; d < 3; ++d)
        t[d] = NodeAD(n_vars, 0.);
      bool slip = false;
      if (law.mu > 0. && pn.val() >= 0.)
        {
          Tensor<1, 3, NodeAD> u;
          for (unsigned int d = 0; d < 3; ++d)
            u[d] = U[d] / A;
          const NodeAD un = u * n;
          NodeAD       hn(n_vars, 0.);
          for (unsigned int d = 0; d < 3; ++d)
            hn += history[d] * n[d];
          Tensor<1, 3, NodeAD> t_trial;
          for (unsigned int d = 0; d < 3; ++d)
            t_trial[d] =
              (history[d] - hn * n[d]) - law.eps_t * (u[d] - un * n[d]);
          const NodeAD norm2 = t_trial * t_trial;
          const double limit = law.mu * pn.val();
          if (norm2.val() <= limit * limit)
            t = t_trial;
          else
            {
              const NodeAD scale = law.mu * pn / std::sqrt(norm2);
              for (unsigned int d = 0; d < 3; ++d)
                t[d] = scale * t_trial[d];
              slip = true;
            }
        }

      // r = p_j phi[a][b][d] - t_j,d psi[a][b] and its derivative by the
      // product rule, written out: p_j's and t_j's derivatives by all the
      // node's variables times the pair integrals' values, plus p_j and t_j
      // times the pair integrals' 24 derivatives (NodeAD temporaries for
      // each r, on the heap, were most of the law's cost).
      const double pv       = pn.val();
      const bool   p_varies = pn.size() > 0;
      Tensor<1, 3> tv;
      for (unsigned int d = 0; d < 3; ++d)
        tv[d] = t[d].val();
      for (const auto &p : pairs)
        {
          const auto &I = *p.integrals;
          for (unsigned int b = 0; b < 8; ++b)
            {
              const PairAD &psi = I.psi[p.a][b];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  const PairAD      &phi = I.phi[p.a][b][d];
                  const unsigned int row = p.var[3 * b + d];
                  R[row] += pv * phi.val() - tv[d] * psi.val();
                  if (!K)
                    continue;
                  double      *Kr   = &(*K)(row, 0);
                  const double phiv = phi.val(), psiv = psi.val();
                  if (p_varies)
                    for (unsigned int k = 0; k < n_vars; ++k)
                      Kr[k] += phiv * pn.fastAccessDx(k);
                  if (t[d].size() > 0)
                    for (unsigned int k = 0; k < n_vars; ++k)
                      Kr[k] -= psiv * t[d].fastAccessDx(k);
                  for (unsigned int k = 0; k < 24; ++k)
                    Kr[p.var[k]] += pv * phi.dx(k) - tv[d] * psi.dx(k);
                }
            }
        }

      state.weight   = A.val();
      state.gap      = g.val();
      state.pressure = pn.val();
      state.slip     = slip;
      for (unsigned int d = 0; d < 3; ++d)
        {
          state.normal[d]          = n[d].val();
          state.weighted_normal[d] = W[d].val();
          state.tangential[d]      = t[d].val();
        }
      return true;
    }
  } // namespace contact
} // namespace evar
