#pragma once
// Mortar penalty contact at slave nodes (METHOD (E4), (E5)): the mortar
// integrals of one slave/master face pair (pair_integrals(), in plain
// numbers), the nodal contact law that combines the pairs around a slave node
// into its weighted gap, pressure and friction traction (node_law()), and the
// tangent in two parts: node_contact() differentiates the law through the
// pairs' nodal integrals, pair_linearisation() the pair's force at fixed nodal
// pressures and tractions, both by the pair's 24 nodal coordinates.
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

      /** out += c a for a constant c. */
      inline void
      add_scaled(PairAD &out, const PairAD &a, const double c)
      {
        double *o = &out.fastAccessDx(0);
        if (a.size() > 0)
          {
            const double *ad = &a.fastAccessDx(0);
            for (unsigned int i = 0; i < 24; ++i)
              o[i] += c * ad[i];
          }
        out.val() += c * a.val();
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
        if (a.size() > 0 && b.size() > 0)
          {
            double       *o  = &out.fastAccessDx(0);
            const double *ad = &a.fastAccessDx(0), *bd = &b.fastAccessDx(0);
            for (unsigned int i = 0; i < 24; ++i)
              o[i] += av * bd[i] + bv * ad[i];
            out.val() += av * b.val();
          }
        else if (b.size() > 0)
          add_scaled(out, b, av);
        else
          add_scaled(out, a, bv);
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

      /** The edge vectors of a bilinear slave face: its tangents are
       * t0 = a0 + xi_1 b0, t1 = a1 + xi_0 b1 (linear in the other
       * coordinate), computed once per pair instead of the shape derivatives
       * at every point. */
      template <typename Number>
      struct SlaveEdges
      {
        Tensor<1, 3, Number> a0, b0, a1, b1;

        explicit SlaveEdges(const BilinearFace<Number> &s)
        {
          for (unsigned int d = 0; d < 3; ++d)
            {
              a0[d] = s.x[1][d] - s.x[0][d];
              b0[d] = (s.x[3][d] - s.x[2][d]) - a0[d];
              a1[d] = s.x[2][d] - s.x[0][d];
              b1[d] = (s.x[3][d] - s.x[1][d]) - a1[d];
            }
        }
      };

      /** gap, area, normal and slip of every vertex of @p out (PairIntegrals
       * or PairLinearisation) set to @p zero. */
      template <typename Integrals, typename Number>
      inline void
      zero_nodal_integrals(Integrals &out, const Number &zero)
      {
        for (unsigned int a = 0; a < 4; ++a)
          {
            out.gap[a]  = zero;
            out.area[a] = zero;
            for (unsigned int d = 0; d < 3; ++d)
              {
                out.normal[a][d] = zero;
                out.slip[a][d]   = zero;
              }
          }
      }

      /** What the integrands need at one mortar point: the shape values on
       * both faces, the slave's outward unit normal n, the gap
       * g = (x_m - x_s) . n and the relative increment
       * du = (x_s - x_s,old) - (x_m - x_m,old). */
      template <typename Number>
      struct PointGeometry
      {
        std::array<Number, 4> Ns, Nm;
        Tensor<1, 3, Number>  n, du;
        Number                g;

        PointGeometry() = default;

        PointGeometry(const MortarPoint<Number>     &q,
                      const BilinearFace<Number>    &s,
                      const BilinearFace<Number>    &m,
                      const std::array<Point<3>, 4> &s_old,
                      const std::array<Point<3>, 4> &m_old,
                      const SlaveEdges<Number>      &e)
          : Ns(BilinearFace<Number>::shape_values(q.slave_xi))
          , Nm(BilinearFace<Number>::shape_values(q.master_xi))
        {
          // x_s and x_m as BilinearFace::point() computes them, from the
          // shape values that the integrals need anyway.
          Tensor<1, 3, Number> xs, xm;
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int d = 0; d < 3; ++d)
              {
                xs[d] += Ns[a] * s.x[a][d];
                xm[d] += Nm[a] * m.x[a][d];
              }
          for (unsigned int b = 0; b < 4; ++b)
            for (unsigned int d = 0; d < 3; ++d)
              du[d] += Ns[b] * (s.x[b][d] - s_old[b][d]) -
                       Nm[b] * (m.x[b][d] - m_old[b][d]);
          // The slave's unit normal (BilinearFace::unit_normal()).
          Tensor<1, 3, Number> t0, t1;
          for (unsigned int d = 0; d < 3; ++d)
            {
              t0[d] = e.a0[d] + q.slave_xi[1] * e.b0[d];
              t1[d] = e.a1[d] + q.slave_xi[0] * e.b1[d];
            }
          const Tensor<1, 3, Number> c  = cross(t0, t1);
          const Number               cn = sqrt_of(Number(c * c));
          for (unsigned int d = 0; d < 3; ++d)
            n[d] = c[d] / cn;
          g = (xm - xs) * n;
        }
      };

      /**
       * PointGeometry<PairAD> with the derivatives written out, for a pair
       * whose 24 coordinates are the AD variables (slave x[v][d] variable
       * 3v + d, master 12 + 3v + d; @p xs, @p xm their values, @p e the
       * slave's edge vectors from them): everything at a mortar point is a
       * function of the point's xi on both faces (whose derivatives the
       * clipping and the projection give) and, explicitly and sparsely, of
       * the coordinates. Sacado's forward mode carried all 24 derivatives
       * through every product of that; here each output's derivative is the
       * chain rule through the 4 xi plus the few explicit entries.
       * tests/unit/contact_point_geometry.cc checks it against
       * PointGeometry<PairAD>.
       */
      inline PointGeometry<PairAD>
      pair_point_geometry(const MortarPoint<PairAD>         &q,
                          const std::array<Tensor<1, 3>, 4> &xs,
                          const std::array<Tensor<1, 3>, 4> &xm,
                          const std::array<Point<3>, 4>     &s_old,
                          const std::array<Point<3>, 4>     &m_old,
                          const SlaveEdges<double>          &e)
      {
        constexpr unsigned int n_x = 24;
        // The xi of the point on both faces and their derivatives.
        double     ds[2][n_x], dm[2][n_x];
        const auto derivatives = [](const PairAD &a, double *out) {
          for (unsigned int k = 0; k < n_x; ++k)
            out[k] = a.size() > 0 ? a.fastAccessDx(k) : 0.;
        };
        for (unsigned int i = 0; i < 2; ++i)
          {
            derivatives(q.slave_xi[i], ds[i]);
            derivatives(q.master_xi[i], dm[i]);
          }
        // Shape values (as BilinearFace::shape_values()) and their
        // derivatives by xi_0 (u) and xi_1 (v).
        const auto shape = [](const double u,
                              const double v,
                              double      *N,
                              double      *dNu,
                              double      *dNv) {
          const double mu = 1. - u, mv = 1. - v;
          N[0]   = mu * mv;
          N[1]   = u * mv;
          N[2]   = mu * v;
          N[3]   = u * v;
          dNu[0] = -mv;
          dNu[1] = mv;
          dNu[2] = -v;
          dNu[3] = v;
          dNv[0] = -mu;
          dNv[1] = -u;
          dNv[2] = mu;
          dNv[3] = u;
        };
        const double us = q.slave_xi[0].val(), vs = q.slave_xi[1].val();
        double       Ns[4], dNs[2][4], Nm[4], dNm[2][4];
        shape(us, vs, Ns, dNs[0], dNs[1]);
        shape(q.master_xi[0].val(), q.master_xi[1].val(), Nm, dNm[0], dNm[1]);

        PointGeometry<PairAD> pg;
        for (unsigned int a = 0; a < 4; ++a)
          {
            pg.Ns[a] = PairAD(n_x, Ns[a]);
            pg.Nm[a] = PairAD(n_x, Nm[a]);
            for (unsigned int k = 0; k < n_x; ++k)
              {
                pg.Ns[a].fastAccessDx(k) =
                  dNs[0][a] * ds[0][k] + dNs[1][a] * ds[1][k];
                pg.Nm[a].fastAccessDx(k) =
                  dNm[0][a] * dm[0][k] + dNm[1][a] * dm[1][k];
              }
          }

        // Values as PointGeometry<double> computes them: positions, the
        // relative increment, the normal from the edge vectors, the gap.
        Tensor<1, 3> x_s, x_m, du;
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int d = 0; d < 3; ++d)
            {
              x_s[d] += Ns[a] * xs[a][d];
              x_m[d] += Nm[a] * xm[a][d];
            }
        for (unsigned int b = 0; b < 4; ++b)
          for (unsigned int d = 0; d < 3; ++d)
            du[d] += Ns[b] * (xs[b][d] - s_old[b][d]) -
                     Nm[b] * (xm[b][d] - m_old[b][d]);
        Tensor<1, 3> t0, t1;
        for (unsigned int d = 0; d < 3; ++d)
          {
            t0[d] = e.a0[d] + vs * e.b0[d];
            t1[d] = e.a1[d] + us * e.b1[d];
          }
        const Tensor<1, 3> c          = cross(t0, t1);
        const double       cn         = std::sqrt(c * c);
        const Tensor<1, 3> n          = c / cn;
        const Tensor<1, 3> gap_vector = x_m - x_s;
        const double       g          = gap_vector * n;

        // The surfaces' tangents at the point (dx/dxi) and those of the
        // increments, for the chain rule through xi.
        Tensor<1, 3> Ts[2], Tm[2], Ds[2], Dm[2];
        for (unsigned int i = 0; i < 2; ++i)
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int d = 0; d < 3; ++d)
              {
                Ts[i][d] += dNs[i][a] * xs[a][d];
                Tm[i][d] += dNm[i][a] * xm[a][d];
                Ds[i][d] += dNs[i][a] * (xs[a][d] - s_old[a][d]);
                Dm[i][d] += dNm[i][a] * (xm[a][d] - m_old[a][d]);
              }
        // c = t0 x t1, t0 = a0 + v b0, t1 = a1 + u b1: through xi,
        // dc = (b0 x t1) dv + (t0 x b1) du; explicitly, slave vertex a's
        // coordinate d moves t0 by dN_a/du e_d and t1 by dN_a/dv e_d, so
        // dc = e_d x w_a with w_a = dN_a/du t1 - dN_a/dv t0.
        const Tensor<1, 3> c_v = cross(e.b0, t1), c_u = cross(t0, e.b1);
        Tensor<1, 3>       w[4];
        for (unsigned int a = 0; a < 4; ++a)
          w[a] = dNs[0][a] * t1 - dNs[1][a] * t0;

        for (unsigned int d = 0; d < 3; ++d)
          {
            pg.n[d]  = PairAD(n_x, n[d]);
            pg.du[d] = PairAD(n_x, du[d]);
          }
        pg.g = PairAD(n_x, g);
        // d(x_m - x_s) . n through xi, per xi component.
        const double n_Tm0 = Tm[0] * n, n_Tm1 = Tm[1] * n, n_Ts0 = Ts[0] * n,
                     n_Ts1 = Ts[1] * n, inv_cn = 1. / cn;
        double *dn_k[3], *du_k[3];
        for (unsigned int d = 0; d < 3; ++d)
          {
            dn_k[d] = &pg.n[d].fastAccessDx(0);
            du_k[d] = &pg.du[d].fastAccessDx(0);
          }
        double *dg_k = &pg.g.fastAccessDx(0);
        for (unsigned int k = 0; k < n_x; ++k)
          {
            const double ds0 = ds[0][k], ds1 = ds[1][k], dm0 = dm[0][k],
                         dm1 = dm[1][k];
            double dc[3], ddu[3];
            for (unsigned int d = 0; d < 3; ++d)
              {
                dc[d]  = c_v[d] * ds1 + c_u[d] * ds0;
                ddu[d] = Ds[0][d] * ds0 + Ds[1][d] * ds1 - Dm[0][d] * dm0 -
                         Dm[1][d] * dm1;
              }
            double dg = n_Tm0 * dm0 + n_Tm1 * dm1 - n_Ts0 * ds0 - n_Ts1 * ds1;
            if (k < 12)
              {
                const unsigned int a = k / 3, d = k % 3;
                // e_d x w_a
                dc[(d + 1) % 3] -= w[a][(d + 2) % 3];
                dc[(d + 2) % 3] += w[a][(d + 1) % 3];
                dg -= Ns[a] * n[d];
                ddu[d] += Ns[a];
              }
            else
              {
                const unsigned int a = (k - 12) / 3, d = (k - 12) % 3;
                dg += Nm[a] * n[d];
                ddu[d] -= Nm[a];
              }
            const double n_dc = n[0] * dc[0] + n[1] * dc[1] + n[2] * dc[2];
            for (unsigned int d = 0; d < 3; ++d)
              {
                const double dn = (dc[d] - n_dc * n[d]) * inv_cn;
                dn_k[d][k]      = dn;
                du_k[d][k]      = ddu[d];
                dg += gap_vector[d] * dn;
              }
            dg_k[k] = dg;
          }
        return pg;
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
      internal::zero_nodal_integrals(out, zero);
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int b = 0; b < 8; ++b)
          {
            for (unsigned int d = 0; d < 3; ++d)
              out.phi[a][b][d] = zero;
            out.psi[a][b] = zero;
          }
      const auto pts = segment_integration_points(s, m, degree);
      out.overlap    = !pts.empty();
      const internal::SlaveEdges<Number> edges(s);
      std::array<Number, 4>              wN;
      for (const auto &q : pts)
        {
          const internal::PointGeometry<Number> pg(
            q, s, m, s_old, m_old, edges);
          const auto &Ns = pg.Ns, &Nm = pg.Nm;
          const auto &n = pg.n;
          for (unsigned int a = 0; a < 4; ++a)
            wN[a] = q.weight * Ns[a];
          for (unsigned int a = 0; a < 4; ++a)
            {
              add_product(out.gap[a], wN[a], pg.g, 1.);
              out.area[a] += wN[a];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  add_product(out.normal[a][d], wN[a], n[d], 1.);
                  add_product(out.slip[a][d], wN[a], pg.du[d], 1.);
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

    /**
     * What the tangent needs of a pair, with derivatives by its 24
     * coordinates: the nodal integrals gap, area, normal and slip of
     * PairIntegrals (the contact law of a node is a function of them), and
     * the pair's contact force for given nodal pressures p_a and tractions
     * t_a of its slave vertices,
     *   force[3b+d] = sum_a p_a phi[a][b][d] - t_a,d psi[a][b]
     *               = int Nhat_b sum_a N_a (p_a n_d - t_a,d) dA,
     * whose derivative at fixed p_a, t_a is the part p dphi - t dpsi of the
     * tangent. The 32 phi and psi of every vertex are then needed in plain
     * numbers only (from pair_integrals<double>): 56 numbers with derivatives
     * per point instead of 152.
     */
    struct PairLinearisation
    {
      std::array<PairAD, 4>               gap, area;
      std::array<Tensor<1, 3, PairAD>, 4> normal, slip;
      std::array<PairAD, 24>              force;
      bool                                overlap = false;
      bool loaded = false; // some p_a or t_a != 0
    };

    inline void
    pair_linearisation(const BilinearFace<PairAD>        &s,
                       const BilinearFace<PairAD>        &m,
                       const std::array<Point<3>, 4>     &s_old,
                       const std::array<Point<3>, 4>     &m_old,
                       const unsigned int                 degree,
                       const std::array<double, 4>       &p,
                       const std::array<Tensor<1, 3>, 4> &t,
                       PairLinearisation                 &out)
    {
      using internal::add_product;
      using internal::add_scaled;
      const PairAD zero = internal::zero_like<PairAD>();
      internal::zero_nodal_integrals(out, zero);
      out.loaded = false;
      for (unsigned int a = 0; a < 4; ++a)
        out.loaded = out.loaded || p[a] != 0. || t[a].norm_square() != 0.;
      for (auto &f : out.force)
        f = zero;
      const auto pts = segment_integration_points(s, m, degree);
      out.overlap    = !pts.empty();
      // The coordinates' values, for the point geometry with its
      // derivatives written out (internal::pair_point_geometry()).
      BilinearFace<double>        sv;
      std::array<Tensor<1, 3>, 4> xm;
      for (unsigned int v = 0; v < 4; ++v)
        for (unsigned int d = 0; d < 3; ++d)
          {
            Assert(s.x[v][d].size() == 24 &&
                     s.x[v][d].fastAccessDx(3 * v + d) == 1. &&
                     m.x[v][d].size() == 24 &&
                     m.x[v][d].fastAccessDx(12 + 3 * v + d) == 1.,
                   ExcMessage("pair_linearisation(): the AD variables must be "
                              "the 24 coordinates, slave then master"));
            sv.x[v][d] = s.x[v][d].val();
            xm[v][d]   = m.x[v][d].val();
          }
      const internal::SlaveEdges<double> edges(sv);
      std::array<PairAD, 4>              wN;
      for (const auto &q : pts)
        {
          const auto pg =
            internal::pair_point_geometry(q, sv.x, xm, s_old, m_old, edges);
          for (unsigned int a = 0; a < 4; ++a)
            {
              wN[a] = q.weight * pg.Ns[a];
              add_product(out.gap[a], wN[a], pg.g, 1.);
              out.area[a] += wN[a];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  add_product(out.normal[a][d], wN[a], pg.n[d], 1.);
                  add_product(out.slip[a][d], wN[a], pg.du[d], 1.);
                }
            }
          if (!out.loaded)
            continue;
          // w sum_a N_a (p_a n - t_a) = P n - T with P = sum_a p_a w N_a and
          // T = sum_a t_a w N_a.
          PairAD               P = zero;
          Tensor<1, 3, PairAD> lambda;
          for (unsigned int d = 0; d < 3; ++d)
            lambda[d] = zero;
          for (unsigned int a = 0; a < 4; ++a)
            {
              add_scaled(P, wN[a], p[a]);
              for (unsigned int d = 0; d < 3; ++d)
                add_scaled(lambda[d], wN[a], -t[a][d]);
            }
          for (unsigned int d = 0; d < 3; ++d)
            add_product(lambda[d], P, pg.n[d], 1.);
          for (unsigned int b = 0; b < 4; ++b)
            for (unsigned int d = 0; d < 3; ++d)
              {
                add_product(out.force[3 * b + d], pg.Ns[b], lambda[d], 1.);
                add_product(out.force[12 + 3 * b + d],
                            pg.Nm[b],
                            lambda[d],
                            -1.);
              }
        }
    }

    /** K(var[i], var[k]) += d force[i] / dx_k: the part of the tangent from
     * the pair integrals' derivatives at fixed nodal pressures and tractions
     * (pair_linearisation()). Each loaded pair is added once. */
    inline void
    add_pair_force_derivative(const PairLinearisation            &pl,
                              const std::array<unsigned int, 24> &var,
                              FullMatrix<double>                 &K)
    {
      for (unsigned int i = 0; i < 24; ++i)
        {
          const PairAD &f  = pl.force[i];
          double       *Kr = &K(var[i], 0);
          if (f.size() > 0)
            for (unsigned int k = 0; k < 24; ++k)
              Kr[var[k]] += f.fastAccessDx(k);
        }
    }

    /** The contact law of a node (E4, E5) in Number: its area, weighted gap,
     * pressure, unit normal and tangential traction. */
    template <typename Number>
    struct NodeLaw
    {
      Number               g, pn;
      Tensor<1, 3, Number> n, t;
      bool                 slip = false;
    };

    /**
     * Contact law of one slave node j from its nodal integrals (sums over
     * the pairs around it) G = sum gap[a], A = sum area[a],
     * W = sum normal[a], U = sum slip[a]: g_j = G / A, active if
     * g_j <= tolerance, p_j = -eps_n g_j (E4); with mu > 0 the nodal normal
     * n_j = W / |W|, the weighted relative tangential increment
     * u_j = P_n U / A and the trial traction t_tr = P_n t_old - eps_t u_j;
     * stick if |t_tr| <= mu p_j, else t_j = mu p_j t_tr / |t_tr| (E5).
     * Returns false if the node is not active. @p zero: a zero of Number
     * with room for its derivatives.
     */
    template <typename Number>
    bool
    node_law(const Number               &G,
             const Number               &A,
             const Tensor<1, 3, Number> &W,
             const Tensor<1, 3, Number> &U,
             const Tensor<1, 3>         &history,
             const PairLaw              &law,
             const Number               &zero,
             NodeLaw<Number>            &out)
    {
      using internal::value;
      if (!(value(A) > 0.))
        return false;
      out.g = G / A;
      if (value(out.g) > law.active_tolerance)
        return false;
      out.pn          = -law.eps_n * out.g;
      const Number wn = internal::sqrt_of(Number(W * W));
      for (unsigned int d = 0; d < 3; ++d)
        {
          out.n[d] = W[d] / wn;
          out.t[d] = Number(0.); // no derivatives unless friction acts
        }
      out.slip = false;
      if (law.mu > 0. && value(out.pn) >= 0.)
        {
          const auto          &n = out.n;
          Tensor<1, 3, Number> u;
          for (unsigned int d = 0; d < 3; ++d)
            u[d] = U[d] / A;
          const Number un = u * n;
          Number       hn = zero;
          for (unsigned int d = 0; d < 3; ++d)
            hn += history[d] * n[d];
          Tensor<1, 3, Number> t_trial;
          for (unsigned int d = 0; d < 3; ++d)
            t_trial[d] =
              (history[d] - hn * n[d]) - law.eps_t * (u[d] - un * n[d]);
          const Number norm2 = t_trial * t_trial;
          const double limit = law.mu * value(out.pn);
          if (value(norm2) <= limit * limit)
            out.t = t_trial;
          else
            {
              const Number scale = law.mu * out.pn / internal::sqrt_of(norm2);
              for (unsigned int d = 0; d < 3; ++d)
                out.t[d] = scale * t_trial[d];
              out.slip = true;
            }
        }
      return true;
    }

    /** The contact law of a node in plain numbers from the pairs' plain
     * integrals (pairs: the integrals and the node's vertex in each slave
     * face): the pressure and traction that pair_linearisation() takes. */
    inline bool
    node_law_values(
      const std::vector<std::pair<const PairIntegrals<double> *, unsigned int>>
                         &pairs,
      const Tensor<1, 3> &history,
      const PairLaw      &law,
      NodeLaw<double>    &out)
    {
      double       G = 0., A = 0.;
      Tensor<1, 3> W, U;
      for (const auto &p : pairs)
        {
          G += p.first->gap[p.second];
          A += p.first->area[p.second];
          W += p.first->normal[p.second];
          U += p.first->slip[p.second];
        }
      return node_law(G, A, W, U, history, law, 0., out);
    }

    /** One pair around a slave node: its nodal integrals with derivatives,
       its plain integrals (phi and psi), the node's vertex a in the slave
       face, and the positions of the pair's 24 coordinates among the node's
       variables. */
    struct NodePair
    {
      const PairLinearisation     *linearisation = nullptr;
      const PairIntegrals<double> *values        = nullptr;
      unsigned int                 a             = 0;
      std::array<unsigned int, 24> var{};
    };

    /**
     * Contact law of one slave node j from the pairs around it (node_law()
     * with derivatives by every coordinate those pairs touch). Adds to R
     * (size n_vars) the residual sum over pairs of
     * p_j phi[a][b][d] - t_j,d psi[a][b], and to K (n_vars x n_vars) its
     * derivative through p_j and t_j; the derivative through phi and psi at
     * fixed p_j, t_j is add_pair_force_derivative()'s, once per pair for all
     * its vertices. Returns false (nothing added) if the node is not active.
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
      const NodeAD         zero(n_vars, 0.);
      NodeAD               G = zero, A = zero;
      Tensor<1, 3, NodeAD> W, U;
      for (unsigned int d = 0; d < 3; ++d)
        {
          W[d] = zero;
          U[d] = zero;
        }
      for (const auto &p : pairs)
        {
          const auto &I = *p.linearisation;
          add(G, I.gap[p.a], p.var);
          add(A, I.area[p.a], p.var);
          for (unsigned int d = 0; d < 3; ++d)
            {
              add(W[d], I.normal[p.a][d], p.var);
              add(U[d], I.slip[p.a][d], p.var);
            }
        }
      NodeLaw<NodeAD> nl;
      if (!node_law(G, A, W, U, history, law, zero, nl))
        return false;
      const NodeAD &pn = nl.pn;
      const auto   &t  = nl.t;

      // r = p_j phi[a][b][d] - t_j,d psi[a][b] and its derivative through
      // p_j and t_j: their derivatives by all the node's variables times the
      // pair integrals' values, summed per variable over the pairs first
      // (a variable is in up to all the pairs around the node), so that each
      // row of K gets one pass per factor.
      const double               pv       = pn.val();
      const bool                 p_varies = pn.size() > 0;
      std::vector<double>        phi_sum(n_vars, 0.), psi_sum(n_vars, 0.);
      std::vector<unsigned char> direction(n_vars, 0);
      Tensor<1, 3>               tv;
      for (unsigned int d = 0; d < 3; ++d)
        tv[d] = t[d].val();
      for (const auto &p : pairs)
        {
          const auto &I = *p.values;
          for (unsigned int b = 0; b < 8; ++b)
            {
              const double psiv = I.psi[p.a][b];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  const double       phiv = I.phi[p.a][b][d];
                  const unsigned int row  = p.var[3 * b + d];
                  R[row] += pv * phiv - tv[d] * psiv;
                  phi_sum[row] += phiv;
                  psi_sum[row] += psiv;
                  direction[row] = d; // each variable is one coordinate
                }
            }
        }
      if (K)
        for (unsigned int row = 0; row < n_vars; ++row)
          {
            double *Kr = &(*K)(row, 0);
            if (p_varies && phi_sum[row] != 0.)
              {
                const double c = phi_sum[row];
                for (unsigned int k = 0; k < n_vars; ++k)
                  Kr[k] += c * pn.fastAccessDx(k);
              }
            const NodeAD &td = t[direction[row]];
            if (td.size() > 0 && psi_sum[row] != 0.)
              {
                const double c = psi_sum[row];
                for (unsigned int k = 0; k < n_vars; ++k)
                  Kr[k] -= c * td.fastAccessDx(k);
              }
          }

      state.weight   = A.val();
      state.gap      = nl.g.val();
      state.pressure = pv;
      state.slip     = nl.slip;
      for (unsigned int d = 0; d < 3; ++d)
        {
          state.normal[d]          = nl.n[d].val();
          state.weighted_normal[d] = W[d].val();
          state.tangential[d]      = tv[d];
        }
      return true;
    }
  } // namespace contact
} // namespace evar
