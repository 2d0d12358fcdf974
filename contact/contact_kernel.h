#pragma once
// The frictional penalty contact residual of one slave/master face pair
// (METHOD (E4), (E5)), templated on the number type so that the coupling
// differentiates it with Sacado and the tests check it against differences.
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <contact/mortar_segment.h>

#include <array>
#include <cmath>
#include <vector>

namespace evar
{
  namespace contact
  {
    using namespace dealii;

    /** Output of one mortar integration point of a contact coupling. */
    struct ContactPoint
    {
      Point<3>           x;                 // current position on the slave surface
      double             weight   = 0.;     // current area (mm^2)
      double             gap      = 0.;     // g_n (mm), < 0 = penetration
      double             pressure = 0.;     // p_n >= 0 (MPa)
      Tensor<1, 3>       normal;            // slave outward normal
      Tensor<1, 3>       tangential;        // tangential traction on the slave (MPa)
      bool               slip     = false;
      types::boundary_id boundary = 0;      // of the slave face
      unsigned int       slave_face = 0;    // local slave face index
      Tensor<1, 2>       slave_xi;
    };

    /** Penalty law of a contact pair. */
    struct PairLaw
    {
      double       eps_n = 0.;  // normal penalty (MPa/mm)
      double       eps_t = 0.;  // tangential penalty (MPa/mm)
      double       mu    = 0.;  // Coulomb coefficient
      double       active_tolerance = 0.; // a point is active if g <= this (mm)
      unsigned int segment_degree = 4;
    };

    /**
     * Residual contribution r (slave dofs 0..11, master 12..23, vertex-major)
     * of the contact of slave face @p s against master face @p m at their
     * current positions: at each mortar point (segment_integration_points)
     * the gap g = (x_m - x_s) . n (n the slave's outward unit normal at xi),
     * p = -eps_n g where g <= active_tolerance, and with mu > 0 the
     * tangential traction by the return map from the trial
     * t_tr = P_n t_old(xi) - eps_t P_n [(x_s - x_s,old)(xi) - (x_m - x_m,old)(eta)],
     * stick |t_tr| <= mu p, slip t = mu p t_tr / |t_tr|; t_old is the
     * slave-vertex history interpolated bilinearly. r_s += int N_s (p n - t),
     * r_m -= int N_m (p n - t). Active points are appended to @p points
     * (slave_face left 0) if given.
     */
    template <typename Number>
    void
    contact_pair_residual(const BilinearFace<Number> &               s,
                          const BilinearFace<Number> &               m,
                          const std::array<Point<3>, 4> &            s_old,
                          const std::array<Point<3>, 4> &            m_old,
                          const std::array<Tensor<1, 3>, 4> &        history,
                          const PairLaw &                            law,
                          std::array<Number, 24> &                   r,
                          std::vector<ContactPoint> *                points)
    {
      using internal::value;
      for (auto &v : r)
        v = 0.;
      const auto pts = segment_integration_points(s, m, law.segment_degree);
      for (const auto &q : pts)
        {
          const Tensor<1, 3, Number> xs = s.point(q.slave_xi), xm = m.point(q.master_xi);
          const Tensor<1, 3, Number> n  = s.unit_normal(q.slave_xi);
          const Number               g  = (xm - xs) * n;
          if (value(g) > law.active_tolerance)
            continue;
          const Number pn = -law.eps_n * g;
          const auto   Ns = BilinearFace<Number>::shape_values(q.slave_xi);
          const auto   Nm = BilinearFace<Number>::shape_values(q.master_xi);

          ContactPoint cp;
          for (unsigned int d = 0; d < 3; ++d)
            {
              cp.x[d]      = value(xs[d]);
              cp.normal[d] = value(n[d]);
            }
          cp.slave_xi[0] = value(q.slave_xi[0]);
          cp.slave_xi[1] = value(q.slave_xi[1]);
          cp.weight      = value(q.weight);
          cp.gap         = value(g);
          cp.pressure    = value(pn);

          Tensor<1, 3, Number> t; // tangential traction on the slave
          if (law.mu > 0. && value(pn) >= 0.)
            {
              Tensor<1, 3, Number> slip, t_old;
              for (unsigned int a = 0; a < 4; ++a)
                for (unsigned int d = 0; d < 3; ++d)
                  {
                    slip[d] += Ns[a] * (s.x[a][d] - s_old[a][d]) - Nm[a] * (m.x[a][d] - m_old[a][d]);
                    t_old[d] += Ns[a] * history[a][d];
                  }
              const Number               sn      = slip * n;
              const Number               tn      = t_old * n;
              const Tensor<1, 3, Number> t_trial = (t_old - tn * n) - law.eps_t * (slip - sn * n);
              const Number               norm2   = t_trial * t_trial;
              const double               limit   = law.mu * value(pn);
              if (value(norm2) <= limit * limit)
                t = t_trial;
              else
                {
                  const Number scale = law.mu * pn / std::sqrt(norm2);
                  t                  = scale * t_trial;
                  cp.slip            = true;
                }
              for (unsigned int d = 0; d < 3; ++d)
                cp.tangential[d] = value(t[d]);
            }
          for (unsigned int d = 0; d < 3; ++d)
            {
              const Number f = q.weight * (pn * n[d] - t[d]);
              for (unsigned int a = 0; a < 4; ++a)
                {
                  r[3 * a + d] += Ns[a] * f;
                  r[12 + 3 * a + d] -= Nm[a] * f;
                }
            }
          if (points)
            points->push_back(cp);
        }
    }
  } // namespace contact
} // namespace evar
