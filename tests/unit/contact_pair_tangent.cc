// Issue 6: the contact tangent is the Sacado derivative of the nodal mortar
// penalty law (weighted gap, pressure, stick and slip) through the pair
// integrals, plus (issue 14) the pair integrals' derivative at fixed nodal
// pressure and traction (pair_linearisation()); without the latter the
// tangent is 2 % off (checked by removing it). Check it against central
// differences of the same residual, for a slave node shared by two warped slave
// faces that penetrate two tilted, non-matching master faces after a tangential
// slip.
#include <contact/contact_kernel.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

using namespace dealii;
using namespace evar::contact;

namespace
{
  // Coordinates: 6 slave vertices (two faces sharing the edge of vertices 1
  // and 3; the node is vertex 1 of face 0 = vertex 0 of face 1) and 6 master
  // vertices (two faces), 36 variables.
  std::vector<double>
  configuration()
  {
    // slave: outward normal -z; faces ordered so that t0 x t1 = -z.
    const double        s[6][3] = {{0.02, 0.01, 0.995},
                                   {0.51, 0.03, 0.993},
                                   {0.03, 0.98, 0.992},
                                   {0.49, 1.01, 0.998},
                                   {1.02, -0.02, 1.001},
                                   {0.98, 1.03, 0.996}};
    const double        m[6][3] = {{0.11, -0.07, 0.999},
                                   {0.11, 1.12, 0.997},
                                   {0.63, -0.05, 1.004},
                                   {0.61, 1.09, 1.002},
                                   {1.23, -0.08, 0.998},
                                   {1.21, 1.15, 1.006}};
    std::vector<double> x;
    for (const auto &p : s)
      x.insert(x.end(), p, p + 3);
    for (const auto &p : m)
      x.insert(x.end(), p, p + 3);
    return x;
  }

  // Face vertex lists (deal.II order 0:(0,0) 1:(1,0) 2:(0,1) 3:(1,1)).
  // Slave face 0: vertices (0, 2, 1, 3) -> t0 = +y, t1 = +x, normal -z.
  // Slave face 1: vertices (1, 3, 4, 5). Master faces: (0, 2, 1, 3), (2, 4, 3,
  // 5) -> normal +z.
  const unsigned int slave_face[2][4]  = {{0, 2, 1, 3}, {1, 3, 4, 5}};
  const unsigned int master_face[2][4] = {{6, 8, 7, 9}, {8, 10, 9, 11}};

  struct Result
  {
    std::vector<double> R;
    FullMatrix<double>  K;
    ContactPoint        state;
    bool                active;
  };

  Result
  evaluate(const std::vector<double> &x, const PairLaw &law)
  {
    const unsigned int n = x.size();
    // Old positions: the slave was 0.004 further in -x, the master 0.001 in +y.
    std::vector<double> x_old = configuration();
    for (unsigned int v = 0; v < 6; ++v)
      {
        x_old[3 * v] -= 0.004;
        x_old[3 * (6 + v) + 1] += 0.001;
      }
    // The node's history traction (the converged step's).
    const Tensor<1, 3> history({-0.02, 0.01, 0.003});
    // As MortarContact::assemble(): the pair integrals in plain numbers, the
    // node's law from them (its pressure and traction), then each pair's
    // linearisation at that pressure and traction and the node's law with
    // derivatives.
    std::vector<PairIntegrals<double>> plain(4);
    std::vector<PairLinearisation>     linearisation(4);
    std::vector<NodePair>              pairs;
    std::vector<std::pair<const PairIntegrals<double> *, unsigned int>>
                                           plain_around;
    unsigned int                           k = 0;
    std::array<BilinearFace<PairAD>, 4>    S, M;
    std::array<std::array<Point<3>, 4>, 4> S_old, M_old;
    for (unsigned int fs = 0; fs < 2; ++fs)
      for (unsigned int fm = 0; fm < 2; ++fm, ++k)
        {
          BilinearFace<double> s, m;
          NodePair             np;
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int d = 0; d < 3; ++d)
              {
                const unsigned int is  = 3 * slave_face[fs][v] + d,
                                   im  = 3 * master_face[fm][v] + d;
                s.x[v][d]              = x[is];
                m.x[v][d]              = x[im];
                S[k].x[v][d]           = PairAD(24, 3 * v + d, x[is]);
                M[k].x[v][d]           = PairAD(24, 12 + 3 * v + d, x[im]);
                S_old[k][v][d]         = x_old[is];
                M_old[k][v][d]         = x_old[im];
                np.var[3 * v + d]      = is;
                np.var[12 + 3 * v + d] = im;
              }
          pair_integrals(
            s, m, S_old[k], M_old[k], law.segment_degree, plain[k]);
          np.linearisation = &linearisation[k];
          np.values        = &plain[k];
          np.a             = fs == 0 ? 2 : 0; // global slave vertex 1
          if (plain[k].overlap)
            {
              pairs.push_back(np);
              plain_around.emplace_back(&plain[k], np.a);
            }
        }
    NodeLaw<double> nl;
    const bool      closed = node_law_values(plain_around, history, law, nl);
    for (const auto &np : pairs)
      {
        const unsigned int          k = np.linearisation - linearisation.data();
        std::array<double, 4>       p{};
        std::array<Tensor<1, 3>, 4> t;
        if (closed)
          {
            p[np.a] = nl.pn;
            t[np.a] = nl.t;
          }
        pair_linearisation(S[k],
                           M[k],
                           S_old[k],
                           M_old[k],
                           law.segment_degree,
                           p,
                           t,
                           linearisation[k]);
        EXPECT_TRUE(linearisation[k].overlap);
      }
    Result r;
    r.R.assign(n, 0.);
    r.K.reinit(n, n);
    r.active = node_contact(pairs, n, history, law, r.R, &r.K, r.state);
    EXPECT_EQ(r.active, closed);
    if (closed)
      {
        // The law in plain numbers is the law with derivatives.
        EXPECT_NEAR(r.state.pressure, nl.pn, 1e-12 * std::abs(nl.pn));
        EXPECT_EQ(r.state.slip, nl.slip);
      }
    for (const auto &np : pairs)
      add_pair_force_derivative(*np.linearisation, np.var, r.K);
    return r;
  }

  double
  tangent_error(const PairLaw &law, ContactPoint &state)
  {
    const auto   x  = configuration();
    const Result r0 = evaluate(x, law);
    EXPECT_TRUE(r0.active);
    state            = r0.state;
    double       err = 0., scale = 0.;
    const double h = 1e-7;
    for (unsigned int j = 0; j < x.size(); ++j)
      {
        auto xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const Result rp = evaluate(xp, law), rm = evaluate(xm, law);
        for (unsigned int i = 0; i < x.size(); ++i)
          {
            const double fd = (rp.R[i] - rm.R[i]) / (2 * h);
            err             = std::max(err, std::abs(fd - r0.K(i, j)));
            scale           = std::max(scale, std::abs(r0.K(i, j)));
          }
      }
    return err / scale;
  }
} // namespace

TEST(ContactNodeTangent, MatchesFiniteDifferencesFrictionlessStickAndSlip)
{
  PairLaw law;
  law.eps_n            = 100.;
  law.eps_t            = 100.;
  law.segment_degree   = 4;
  law.active_tolerance = 1e-10;
  struct Case
  {
    const char *name;
    double      mu;
    bool        slip;
  };
  for (const Case c : {Case{"frictionless", 0., false},
                       Case{"stick", 50., false},
                       Case{"slip", 0.3, true}})
    {
      law.mu = c.mu;
      ContactPoint state;
      const double err = tangent_error(law, state);
      std::cout << c.name << ": gap " << state.gap << ", p " << state.pressure
                << ", |t| " << state.tangential.norm() << ", slip "
                << state.slip << ", max |K_AD - K_FD| / max |K| = " << err
                << '\n';
      EXPECT_LT(err, 1e-6);
      EXPECT_LT(state.gap, 0.);
      EXPECT_EQ(state.slip, c.slip);
    }
}

TEST(ContactNodeTangent, ForcesBalance)
{
  // Slave and master forces of a node are equal and opposite (linear momentum).
  PairLaw law;
  law.eps_n          = 100.;
  law.eps_t          = 100.;
  law.mu             = 0.3;
  law.segment_degree = 4;
  const Result r     = evaluate(configuration(), law);
  Tensor<1, 3> fs, fm;
  for (unsigned int v = 0; v < 6; ++v)
    for (unsigned int d = 0; d < 3; ++d)
      {
        fs[d] += r.R[3 * v + d];
        fm[d] += r.R[3 * (6 + v) + d];
      }
  std::cout << "slave force " << fs << ", master force " << fm << '\n';
  EXPECT_GT(fs.norm(), 1e-4);
  EXPECT_LT((fs + fm).norm(), 1e-14);
}
