// Issue 14: internal::pair_point_geometry() writes out the derivatives of
// the mortar point geometry (shape values on both faces, slave normal, gap,
// relative increment) by the pair's 24 coordinates. Check values and every
// derivative against Sacado's forward mode through the same formulas
// (PointGeometry<PairAD>), at every integration point of warped,
// non-matching face pairs in several relative positions, and the pair
// integrals built on it against central differences of the plain-number
// integrals.
#include <contact/contact_kernel.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace dealii;
using namespace evar::contact;

namespace
{
  struct Pair
  {
    std::array<Point<3>, 4> s, m, s_old, m_old;
  };

  // A warped slave face (outward normal -z) and a tilted, rotated master
  // face (normal +z) above it, shifted by (dx, dy); the old positions differ
  // by a small slip.
  Pair
  make_pair(const double dx, const double dy, const double angle)
  {
    Pair         p;
    const double s[4][3] = {{0.02, 0.01, 0.995},
                            {0.03, 0.98, 0.992},
                            {0.51, 0.03, 0.993},
                            {0.49, 1.01, 0.998}};
    const double ca = std::cos(angle), sa = std::sin(angle);
    const double m[4][3] = {{-0.2, -0.1, 0.999},
                            {0.45, -0.12, 1.004},
                            {-0.18, 0.6, 0.997},
                            {0.47, 0.58, 1.006}};
    for (unsigned int v = 0; v < 4; ++v)
      {
        p.s[v]         = Point<3>(s[v][0], s[v][1], s[v][2]);
        const double x = m[v][0] - 0.15, y = m[v][1] - 0.25;
        p.m[v]     = Point<3>(0.15 + ca * x - sa * y + dx,
                          0.25 + sa * x + ca * y + dy,
                          m[v][2] + 0.01 * x);
        p.s_old[v] = p.s[v] + Tensor<1, 3>({-0.004, 0.001, 0.});
        p.m_old[v] = p.m[v] + Tensor<1, 3>({0.001, 0.002, 0.});
      }
    return p;
  }

  void
  seed(const Pair &p, BilinearFace<PairAD> &s, BilinearFace<PairAD> &m)
  {
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int d = 0; d < 3; ++d)
        {
          s.x[v][d] = PairAD(24, 3 * v + d, p.s[v][d]);
          m.x[v][d] = PairAD(24, 12 + 3 * v + d, p.m[v][d]);
        }
  }

  // max |a - b| over value and derivatives, and max |b|.
  void
  compare(const PairAD &a, const PairAD &b, double &err, double &scale)
  {
    err   = std::max(err, std::abs(a.val() - b.val()));
    scale = std::max(scale, std::abs(b.val()));
    for (unsigned int k = 0; k < 24; ++k)
      {
        err   = std::max(err, std::abs(a.dx(k) - b.dx(k)));
        scale = std::max(scale, std::abs(b.dx(k)));
      }
  }
} // namespace

TEST(ContactPointGeometry, HandDerivativesMatchSacado)
{
  unsigned int n_points = 0;
  double       worst    = 0.;
  for (const double dx : {-0.1, 0.05, 0.2})
    for (const double dy : {-0.15, 0.1})
      for (const double angle : {0., 0.3, 0.8})
        {
          const Pair           p = make_pair(dx, dy, angle);
          BilinearFace<PairAD> s, m;
          seed(p, s, m);
          const auto pts = segment_integration_points(s, m, 4);
          ASSERT_FALSE(pts.empty());
          BilinearFace<double> sv;
          for (unsigned int v = 0; v < 4; ++v)
            sv.x[v] = p.s[v];
          std::array<Tensor<1, 3>, 4> xm;
          for (unsigned int v = 0; v < 4; ++v)
            xm[v] = p.m[v];
          const evar::contact::internal::SlaveEdges<PairAD> edges_ad(s);
          const evar::contact::internal::SlaveEdges<double> edges(sv);
          for (const auto &q : pts)
            {
              const evar::contact::internal::PointGeometry<PairAD> ref(
                q, s, m, p.s_old, p.m_old, edges_ad);
              const auto hand = evar::contact::internal::pair_point_geometry(
                q, sv.x, xm, p.s_old, p.m_old, edges);
              double err = 0., scale = 0.;
              for (unsigned int a = 0; a < 4; ++a)
                {
                  compare(hand.Ns[a], ref.Ns[a], err, scale);
                  compare(hand.Nm[a], ref.Nm[a], err, scale);
                }
              for (unsigned int d = 0; d < 3; ++d)
                {
                  compare(hand.n[d], ref.n[d], err, scale);
                  compare(hand.du[d], ref.du[d], err, scale);
                }
              compare(hand.g, ref.g, err, scale);
              worst = std::max(worst, err / scale);
              ++n_points;
            }
        }
  std::cout << n_points
            << " points: max |hand - Sacado| / max |Sacado| = " << worst
            << '\n';
  EXPECT_GT(n_points, 100u);
  EXPECT_LT(worst, 1e-12);
}

TEST(ContactPointGeometry, PairLinearisationMatchesFiniteDifferences)
{
  // The nodal integrals and the force of pair_linearisation() against central
  // differences of pair_integrals<double> (force = sum_a p_a phi - t_a psi).
  const Pair                        p = make_pair(0.05, 0.1, 0.3);
  const std::array<double, 4>       pa{{0.3, 0.7, 0.2, 0.5}};
  const std::array<Tensor<1, 3>, 4> ta{{Tensor<1, 3>({0.01, -0.02, 0.}),
                                        Tensor<1, 3>({0.03, 0.01, 0.002}),
                                        Tensor<1, 3>(),
                                        Tensor<1, 3>({-0.01, 0.02, 0.})}};
  const auto                        plain = [&](const Pair &x) {
    BilinearFace<double> s, m;
    for (unsigned int v = 0; v < 4; ++v)
      {
        s.x[v] = x.s[v];
        m.x[v] = x.m[v];
      }
    PairIntegrals<double> I;
    pair_integrals(s, m, p.s_old, p.m_old, 4, I);
    // gap, area, normal, slip of the 4 vertices, then the 24 forces.
    std::vector<double> v;
    for (unsigned int a = 0; a < 4; ++a)
      {
        v.push_back(I.gap[a]);
        v.push_back(I.area[a]);
        for (unsigned int d = 0; d < 3; ++d)
          {
            v.push_back(I.normal[a][d]);
            v.push_back(I.slip[a][d]);
          }
      }
    for (unsigned int b = 0; b < 8; ++b)
      for (unsigned int d = 0; d < 3; ++d)
        {
          double f = 0.;
          for (unsigned int a = 0; a < 4; ++a)
            f += pa[a] * I.phi[a][b][d] - ta[a][d] * I.psi[a][b];
          v.push_back(f);
        }
    return v;
  };
  BilinearFace<PairAD> s, m;
  seed(p, s, m);
  PairLinearisation L;
  pair_linearisation(s, m, p.s_old, p.m_old, 4, pa, ta, L);
  ASSERT_TRUE(L.overlap);
  ASSERT_TRUE(L.loaded);
  std::vector<const PairAD *> ad;
  for (unsigned int a = 0; a < 4; ++a)
    {
      ad.push_back(&L.gap[a]);
      ad.push_back(&L.area[a]);
      for (unsigned int d = 0; d < 3; ++d)
        {
          ad.push_back(&L.normal[a][d]);
          ad.push_back(&L.slip[a][d]);
        }
    }
  for (const auto &f : L.force)
    ad.push_back(&f);
  const auto v0 = plain(p);
  ASSERT_EQ(v0.size(), ad.size());
  double       err = 0., scale = 0., value_err = 0.;
  const double h = 1e-6;
  for (unsigned int i = 0; i < v0.size(); ++i)
    value_err = std::max(value_err, std::abs(v0[i] - ad[i]->val()));
  for (unsigned int k = 0; k < 24; ++k)
    {
      Pair plus = p, minus = p;
      if (k < 12)
        {
          plus.s[k / 3][k % 3] += h;
          minus.s[k / 3][k % 3] -= h;
        }
      else
        {
          plus.m[(k - 12) / 3][k % 3] += h;
          minus.m[(k - 12) / 3][k % 3] -= h;
        }
      const auto vp = plain(plus), vm = plain(minus);
      for (unsigned int i = 0; i < v0.size(); ++i)
        {
          const double fd = (vp[i] - vm[i]) / (2 * h);
          err             = std::max(err, std::abs(fd - ad[i]->dx(k)));
          scale           = std::max(scale, std::abs(ad[i]->dx(k)));
        }
    }
  std::cout << "values: max |AD - plain| = " << value_err
            << "; derivatives: max |AD - FD| / max |AD| = " << err / scale
            << '\n';
  EXPECT_LT(value_err, 1e-14);
  EXPECT_LT(err / scale, 1e-7);
}
