// Issue 6: the contact tangent is the Sacado derivative of the pair residual
// (normal penalty, stick, slip). Check it against central differences of
// the same residual in double, for a warped slave face penetrating a tilted,
// non-matching master face after a tangential slip.
#include <Sacado.hpp>
#include <contact/contact_kernel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace dealii;
using namespace evar::contact;

namespace
{
  using AD = Sacado::Fad::DFad<double>;

  // 24 coordinates: slave vertices (outward normal -z: vertex order gives
  // t0 x t1 = -z), then master vertices (normal +z), penetrating by ~0.01.
  std::array<double, 24>
  configuration()
  {
    const double s[4][3] = {{0.05, 0.02, 0.995}, {0.03, 1.01, 1.003}, {1.02, -0.01, 0.992}, {0.98, 1.04, 0.998}};
    const double m[4][3] = {{0.31, 0.27, 0.999}, {1.43, 0.19, 1.004}, {0.37, 1.35, 0.997}, {1.41, 1.28, 1.006}};
    std::array<double, 24> x;
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int d = 0; d < 3; ++d)
        {
          x[3 * v + d]      = s[v][d];
          x[12 + 3 * v + d] = m[v][d];
        }
    return x;
  }

  template <typename Number>
  std::array<Number, 24>
  residual(const std::array<Number, 24> &x, const PairLaw &law, std::vector<ContactPoint> *points = nullptr)
  {
    BilinearFace<Number> s, m;
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int d = 0; d < 3; ++d)
        {
          s.x[v][d] = x[3 * v + d];
          m.x[v][d] = x[12 + 3 * v + d];
        }
    // Old positions: the slave was 0.004 further in -x, the master 0.001 in +y.
    std::array<Point<3>, 4> s_old, m_old;
    const auto              x0 = configuration();
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int d = 0; d < 3; ++d)
        {
          s_old[v][d] = x0[3 * v + d] - (d == 0 ? 0.004 : 0.);
          m_old[v][d] = x0[12 + 3 * v + d] + (d == 1 ? 0.001 : 0.);
        }
    std::array<Tensor<1, 3>, 4> history;
    for (unsigned int v = 0; v < 4; ++v)
      history[v] = Tensor<1, 3>({-0.02 * (1 + v), 0.01, 0.003});
    std::array<Number, 24> r;
    contact_pair_residual(s, m, s_old, m_old, history, law, r, points);
    return r;
  }

  double
  tangent_error(const PairLaw &law, unsigned int &n_points, unsigned int &n_slip)
  {
    const auto         x = configuration();
    std::array<AD, 24> xa;
    for (unsigned int i = 0; i < 24; ++i)
      xa[i] = AD(24, i, x[i]);
    std::vector<ContactPoint> points;
    const auto                ra = residual(xa, law, &points);
    n_points                     = points.size();
    n_slip                       = 0;
    for (const auto &p : points)
      n_slip += p.slip ? 1 : 0;
    double       err = 0., scale = 0.;
    const double h = 1e-7;
    for (unsigned int j = 0; j < 24; ++j)
      {
        auto xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const auto rp = residual(xp, law), rm = residual(xm, law);
        for (unsigned int i = 0; i < 24; ++i)
          {
            const double fd = (rp[i] - rm[i]) / (2 * h);
            const double ad = ra[i].size() ? ra[i].dx(j) : 0.;
            err             = std::max(err, std::abs(fd - ad));
            scale           = std::max(scale, std::abs(ad));
          }
      }
    return err / scale;
  }
} // namespace

TEST(ContactPairTangent, MatchesFiniteDifferencesFrictionlessStickAndSlip)
{
  PairLaw law;
  law.eps_n          = 100.;
  law.eps_t          = 100.;
  law.segment_degree = 4;
  struct Case
  {
    const char *name;
    double      mu;
  };
  for (const Case c : {Case{"frictionless", 0.}, Case{"stick", 50.}, Case{"slip", 0.3}})
    {
      law.mu = c.mu;
      unsigned int n_points = 0, n_slip = 0;
      const double err = tangent_error(law, n_points, n_slip);
      std::cout << c.name << ": " << n_points << " active points, " << n_slip
                << " slipping, max |K_AD - K_FD| / max |K| = " << err << '\n';
      EXPECT_LT(err, 1e-6);
      EXPECT_GT(n_points, 10u);
      if (std::string(c.name) == "stick")
        EXPECT_EQ(n_slip, 0u);
      if (std::string(c.name) == "slip")
        EXPECT_EQ(n_slip, n_points);
    }
}

TEST(ContactPairTangent, ForcesBalance)
{
  // Slave and master forces are equal and opposite (linear momentum).
  PairLaw law;
  law.eps_n = 100.;
  law.eps_t = 100.;
  law.mu    = 0.3;
  const auto x = configuration();
  const auto r = residual(x, law);
  Tensor<1, 3> fs, fm;
  for (unsigned int a = 0; a < 4; ++a)
    for (unsigned int d = 0; d < 3; ++d)
      {
        fs[d] += r[3 * a + d];
        fm[d] += r[12 + 3 * a + d];
      }
  std::cout << "slave force " << fs << ", master force " << fm << '\n';
  EXPECT_GT(fs.norm(), 1e-4);
  EXPECT_LT((fs + fm).norm(), 1e-14);
}
