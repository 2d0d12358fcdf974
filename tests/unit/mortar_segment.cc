// Segment-based mortar integration (contact/mortar_segment.h): overlap areas
// against exact geometry computed here independently, mortar integrals against
// tensor-product Gauss rules over the known overlap, back-projection
// consistency on warped / tilted faces, partition of unity on a non-matching
// master tiling, exactness of the triangle rules, and AD derivatives (Sacado
// DFad over the 24 nodal coordinates) against central finite differences.
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/full_matrix.h>

#include <Sacado.hpp>
#include <contact/mortar_segment.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

using namespace dealii;
using namespace evar::contact;

namespace
{
  using AD   = Sacado::Fad::DFad<double>;
  using V3   = Tensor<1, 3>;
  using V2   = Tensor<1, 2>;
  using Face = BilinearFace<double>;

  V3
  v3(const double a, const double b, const double c)
  {
    V3 v;
    v[0] = a;
    v[1] = b;
    v[2] = c;
    return v;
  }

  V2
  v2(const double a, const double b)
  {
    V2 v;
    v[0] = a;
    v[1] = b;
    return v;
  }

  Face
  face(const V3 &a, const V3 &b, const V3 &c, const V3 &d)
  {
    Face f;
    f.x = {{a, b, c, d}};
    return f;
  }

  /** Unit square [0,1]^2 at height z, translated by (dx, dy), normal +z. */
  Face
  square(const double dx = 0., const double dy = 0., const double z = 0.)
  {
    return face(v3(dx, dy, z),
                v3(1 + dx, dy, z),
                v3(dx, 1 + dy, z),
                v3(1 + dx, 1 + dy, z));
  }

  /** Same square with normal -z (vertices 1 and 2 swapped: xi = (y, x)). */
  Face
  square_flipped(const double dx = 0.,
                 const double dy = 0.,
                 const double z  = 0.)
  {
    return face(v3(dx, dy, z),
                v3(dx, 1 + dy, z),
                v3(1 + dx, dy, z),
                v3(1 + dx, 1 + dy, z));
  }

  /** Unit square centred at (cx, cy, z), rotated by angle about the z axis. */
  Face
  rotated_square(const double angle,
                 const double cx,
                 const double cy,
                 const double z       = 0.,
                 const bool   flipped = false)
  {
    const double            c = std::cos(angle), s = std::sin(angle);
    std::array<V3, 4>       x;
    const std::array<V2, 4> ref = {{v2(0, 0), v2(1, 0), v2(0, 1), v2(1, 1)}};
    for (unsigned int a = 0; a < 4; ++a)
      {
        const V2     r  = flipped ? v2(ref[a][1], ref[a][0]) : ref[a];
        const double px = r[0] - 0.5, py = r[1] - 0.5;
        x[a] = v3(cx + c * px - s * py, cy + s * px + c * py, z);
      }
    Face f;
    f.x = x;
    return f;
  }

  double
  sum_weights(const std::vector<MortarPoint<double>> &pts)
  {
    double s = 0;
    for (const auto &p : pts)
      s += p.weight;
    return s;
  }

  // ---- independent exact polygon geometry (doubles)
  // -------------------------------------

  double
  cross2(const V2 &a, const V2 &b)
  {
    return a[0] * b[1] - a[1] * b[0];
  }

  double
  shoelace(const std::vector<V2> &p)
  {
    double a = 0;
    for (unsigned int i = 0; i < p.size(); ++i)
      a += cross2(p[i], p[(i + 1) % p.size()]);
    return 0.5 * a;
  }

  std::vector<V2>
  ccw(std::vector<V2> p)
  {
    if (shoelace(p) < 0)
      std::reverse(p.begin(), p.end());
    return p;
  }

  bool
  inside_convex(const std::vector<V2> &poly, const V2 &q)
  {
    for (unsigned int i = 0; i < poly.size(); ++i)
      if (cross2(poly[(i + 1) % poly.size()] - poly[i], q - poly[i]) < -1e-13)
        return false;
    return true;
  }

  /** Area of the intersection of two convex polygons: the vertices of each
     inside the other plus all edge-edge intersections, sorted by angle about
     their mean, shoelace. (A different algorithm from the Sutherland-Hodgman
     clipping under test.) */
  double
  convex_intersection_area(std::vector<V2> A, std::vector<V2> B)
  {
    A = ccw(A);
    B = ccw(B);
    std::vector<V2> pts;
    for (const V2 &a : A)
      if (inside_convex(B, a))
        pts.push_back(a);
    for (const V2 &b : B)
      if (inside_convex(A, b))
        pts.push_back(b);
    for (unsigned int i = 0; i < A.size(); ++i)
      for (unsigned int j = 0; j < B.size(); ++j)
        {
          const V2     p = A[i], r = A[(i + 1) % A.size()] - A[i];
          const V2     q = B[j], s = B[(j + 1) % B.size()] - B[j];
          const double den = cross2(r, s);
          if (std::abs(den) < 1e-15)
            continue;
          const double t = cross2(q - p, s) / den, u = cross2(q - p, r) / den;
          if (t >= 0 && t <= 1 && u >= 0 && u <= 1)
            pts.push_back(p + t * r);
        }
    if (pts.size() < 3)
      return 0;
    V2 m;
    for (const V2 &p : pts)
      m += p;
    m /= pts.size();
    std::sort(pts.begin(), pts.end(), [&](const V2 &a, const V2 &b) {
      return std::atan2(a[1] - m[1], a[0] - m[0]) <
             std::atan2(b[1] - m[1], b[0] - m[0]);
    });
    return shoelace(pts);
  }

  /** Auxiliary plane of a face computed here: centre and unit normal from the
     vertex differences (t0 = (x1-x0+x3-x2)/2, t1 = (x2-x0+x3-x1)/2 at xi =
     (1/2,1/2)). */
  struct Plane
  {
    V3 x0, n, e1, e2;
    V2
    coords(const V3 &y) const
    {
      return v2((y - x0) * e1, (y - x0) * e2);
    }
    V3
    project(const V3 &y) const
    {
      return y - ((y - x0) * n) * n;
    }
  };

  Plane
  plane_of(const Face &f)
  {
    Plane    P;
    const V3 t0 = 0.5 * (f.x[1] - f.x[0] + f.x[3] - f.x[2]);
    const V3 t1 = 0.5 * (f.x[2] - f.x[0] + f.x[3] - f.x[1]);
    P.x0        = 0.25 * (f.x[0] + f.x[1] + f.x[2] + f.x[3]);
    P.n         = cross_product_3d(t0, t1);
    P.n /= P.n.norm();
    P.e1 = t0 / t0.norm();
    P.e2 = cross_product_3d(P.n, P.e1);
    return P;
  }

  std::vector<V2>
  projected_polygon(const Plane &P, const Face &f)
  {
    return {P.coords(f.x[0]),
            P.coords(f.x[1]),
            P.coords(f.x[3]),
            P.coords(f.x[2])};
  }

  double
  max_xi_excess(const V2 &xi)
  {
    double e = 0;
    for (unsigned int k = 0; k < 2; ++k)
      e = std::max({e, -xi[k], xi[k] - 1.});
    return e;
  }
} // namespace

// 1. Coplanar unit squares offset by (0.3, 0.2).
TEST(MortarSegment, CoplanarOffsetSquares)
{
  const Face slave = square(), master = square(0.3, 0.2);
  const auto pts = segment_integration_points(slave, master, 4);
  ASSERT_FALSE(pts.empty());
  const double area = sum_weights(pts);
  std::cout << "  overlap area " << std::setprecision(17) << area
            << " (exact 0.56), " << pts.size() << " points" << std::endl;
  EXPECT_NEAR(area, 0.56, 1e-14);

  // Mortar matrix M_ab = int N_a^s N_b^m over the overlap [0.3,1] x [0.2,1]:
  // reference by a 10x10 Gauss rule there with slave xi = (x, y), master xi =
  // (x-0.3, y-0.2).
  FullMatrix<double> M(4, 4), Mref(4, 4);
  for (const auto &p : pts)
    {
      const auto Ns = Face::shape_values(p.slave_xi),
                 Nm = Face::shape_values(p.master_xi);
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int b = 0; b < 4; ++b)
          M(a, b) += p.weight * Ns[a] * Nm[b];
    }
  const QGauss<1> g(10);
  for (unsigned int i = 0; i < g.size(); ++i)
    for (unsigned int j = 0; j < g.size(); ++j)
      {
        const double x  = 0.3 + 0.7 * g.point(i)[0],
                     y  = 0.2 + 0.8 * g.point(j)[0];
        const double w  = 0.7 * 0.8 * g.weight(i) * g.weight(j);
        const auto   Ns = Face::shape_values(v2(x, y)),
                   Nm   = Face::shape_values(v2(x - 0.3, y - 0.2));
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int b = 0; b < 4; ++b)
            Mref(a, b) += w * Ns[a] * Nm[b];
      }
  double err = 0;
  for (unsigned int a = 0; a < 4; ++a)
    for (unsigned int b = 0; b < 4; ++b)
      err = std::max(err, std::abs(M(a, b) - Mref(a, b)));
  std::cout << "  max |M - M_ref| = " << err << std::endl;
  EXPECT_LT(err, 1e-14);

  // The points themselves: slave and master xi describe the same point.
  for (const auto &p : pts)
    {
      EXPECT_NEAR(p.master_xi[0], p.slave_xi[0] - 0.3, 1e-14);
      EXPECT_NEAR(p.master_xi[1], p.slave_xi[1] - 0.2, 1e-14);
      EXPECT_LT(max_xi_excess(p.slave_xi), 1e-14);
      EXPECT_LT(max_xi_excess(p.master_xi), 1e-14);
    }
}

// The triangle rules are exact for the requested degree: identical squares, the
// clip polygon is the unit square, int x^i y^j = 1 / ((i+1)(j+1)).
TEST(MortarSegment, RuleExactness)
{
  const Face slave = square(), master = square_flipped();
  for (const unsigned int degree : {1u, 2u, 3u, 4u, 5u, 6u, 8u, 11u})
    {
      const auto pts = segment_integration_points(slave, master, degree);
      double     err = 0;
      for (unsigned int i = 0; i <= degree; ++i)
        for (unsigned int j = 0; i + j <= degree; ++j)
          {
            double I = 0;
            for (const auto &p : pts)
              I += p.weight * std::pow(p.slave_xi[0], i) *
                   std::pow(p.slave_xi[1], j);
            err = std::max(err, std::abs(I - 1. / ((i + 1.) * (j + 1.))));
          }
      std::cout << "  degree " << degree << ": " << pts.size()
                << " points, max monomial error " << err << std::endl;
      EXPECT_LT(err, 1e-14) << "degree " << degree;
    }
  // and directly on the reference triangle: int x^i y^j = i! j! / (i+j+2)!
  for (const unsigned int degree : {0u, 1u, 2u, 4u, 6u, 7u, 10u})
    {
      const auto &rule = evar::contact::internal::triangle_rule(degree);
      double      err  = 0;
      for (unsigned int i = 0; i <= degree; ++i)
        for (unsigned int j = 0; i + j <= degree; ++j)
          {
            double I = 0;
            for (const auto &q : rule)
              I += 0.5 * q.w * std::pow(q.l1, i) * std::pow(q.l2, j);
            const double exact = std::tgamma(i + 1.) * std::tgamma(j + 1.) /
                                 std::tgamma(i + j + 3.);
            err = std::max(err, std::abs(I - exact));
          }
      EXPECT_LT(err, 3e-15) << "degree " << degree;
    }
}

// 2. Master square rotated by 30 degrees about the normal and shifted.
TEST(MortarSegment, RotatedMaster)
{
  const Face   slave  = square();
  const double angle  = M_PI / 6.;
  const Face   master = rotated_square(angle, 0.8, 0.35);
  const auto   pts    = segment_integration_points(slave, master, 4);
  const Plane  P      = plane_of(slave);
  const double ref    = convex_intersection_area(projected_polygon(P, slave),
                                              projected_polygon(P, master));
  const double area   = sum_weights(pts);
  std::cout << "  area " << std::setprecision(17) << area << ", reference "
            << ref << ", difference " << area - ref << std::endl;
  EXPECT_GT(ref, 0.2);
  EXPECT_NEAR(area, ref, 1e-14);
  // master_xi analytically: inverse rotation about the centre (0.8, 0.35).
  for (const auto &p : pts)
    {
      const V3     X  = slave.point(p.slave_xi);
      const double px = X[0] - 0.8, py = X[1] - 0.35;
      const double c = std::cos(angle), s = std::sin(angle);
      EXPECT_NEAR(p.master_xi[0], 0.5 + c * px + s * py, 1e-13);
      EXPECT_NEAR(p.master_xi[1], 0.5 - s * px + c * py, 1e-13);
      EXPECT_LT(max_xi_excess(p.master_xi), 1e-13);
    }
}

// 3. Parallel planes with a gap, master with opposite orientation.
TEST(MortarSegment, GapAndOppositeOrientation)
{
  const Face slave = square();
  {
    const Face master = square_flipped(0.3, 0.2, 0.1);
    EXPECT_LT(master.unit_normal(v2(0.5, 0.5))[2], 0.);
    const auto pts = segment_integration_points(slave, master, 4);
    EXPECT_NEAR(sum_weights(pts), 0.56, 1e-14);
    double err = 0;
    for (const auto &p : pts)
      {
        const V3 Xs = slave.point(p.slave_xi), Xm = master.point(p.master_xi);
        err = std::max({err,
                        std::abs(Xm[0] - Xs[0]),
                        std::abs(Xm[1] - Xs[1]),
                        std::abs(Xm[2] - 0.1),
                        std::abs(Xs[2])});
        // analytically: flipped square, xi = (y - 0.2, x - 0.3)
        EXPECT_NEAR(p.master_xi[0], Xs[1] - 0.2, 1e-14);
        EXPECT_NEAR(p.master_xi[1], Xs[0] - 0.3, 1e-14);
      }
    std::cout << "  offset squares, gap 0.1, flipped: area "
              << std::setprecision(17) << sum_weights(pts)
              << ", max point mismatch " << err << std::endl;
    EXPECT_LT(err, 1e-14);
  }
  {
    const Face master = rotated_square(M_PI / 6., 0.8, 0.35, -0.05, true);
    EXPECT_LT(master.unit_normal(v2(0.5, 0.5))[2], 0.);
    const auto   pts = segment_integration_points(slave, master, 6);
    const Plane  P   = plane_of(slave);
    const double ref = convex_intersection_area(projected_polygon(P, slave),
                                                projected_polygon(P, master));
    EXPECT_NEAR(sum_weights(pts), ref, 1e-14);
    double err = 0;
    for (const auto &p : pts)
      {
        const V3 Xs = slave.point(p.slave_xi), Xm = master.point(p.master_xi);
        err = std::max({err,
                        std::abs(Xm[0] - Xs[0]),
                        std::abs(Xm[1] - Xs[1]),
                        std::abs(Xm[2] + 0.05)});
        EXPECT_LT(max_xi_excess(p.master_xi), 1e-13);
      }
    std::cout << "  rotated, gap -0.05, flipped: area " << sum_weights(pts)
              << " (ref " << ref << "), max point mismatch " << err
              << std::endl;
    EXPECT_LT(err, 1e-14);
  }
}

namespace
{
  Face
  warped_slave()
  {
    return face(v3(0.0, 0.0, -0.03),
                v3(1.05, 0.02, 0.01),
                v3(-0.04, 0.97, 0.02),
                v3(1.02, 1.03, 0.06));
  }

  /** Master tilted by ~10 degrees about an axis, slightly warped, shifted,
   * flipped. */
  Face
  tilted_master()
  {
    const double a = 10. * M_PI / 180.;
    const auto   m = [&](const double x, const double y, const double dz) {
      // rotate (x, y, 0) about the x axis by a, then about z by 20 deg, then
      // shift
      const double y1 = y * std::cos(a), z1 = y * std::sin(a);
      const double b = 20. * M_PI / 180.;
      return v3(0.35 + std::cos(b) * x - std::sin(b) * y1,
                0.15 + std::sin(b) * x + std::cos(b) * y1,
                0.12 + z1 + dz);
    };
    // flipped: vertex 1 along local y, vertex 2 along local x
    return face(m(0, 0, 0),
                m(0, 0.9, 0.01),
                m(1.1, 0, -0.02),
                m(1.1, 0.9, 0.0));
  }
} // namespace

// 4. Non-planar: warped slave, tilted master.
TEST(MortarSegment, WarpedSlaveTiltedMaster)
{
  const Face  slave = warped_slave(), master = tilted_master();
  const auto  pts = segment_integration_points(slave, master, 4);
  const Plane P   = plane_of(slave);
  ASSERT_FALSE(pts.empty());
  double err = 0, excess = 0;
  for (const auto &p : pts)
    {
      const V3 Ps = P.project(slave.point(p.slave_xi)),
               Pm = P.project(master.point(p.master_xi));
      err         = std::max(err, (Ps - Pm).norm());
      excess      = std::max(
        {excess, max_xi_excess(p.slave_xi), max_xi_excess(p.master_xi)});
    }
  const double ref = convex_intersection_area(projected_polygon(P, slave),
                                              projected_polygon(P, master));
  std::cout << "  " << pts.size() << " points, max |P(x_s) - P(x_m)| = " << err
            << ", max xi outside [0,1]^2 " << excess << ", area "
            << std::setprecision(17) << sum_weights(pts) << " (ref " << ref
            << ")" << std::endl;
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(excess, 1e-12);
  EXPECT_NEAR(sum_weights(pts), ref, 1e-14);
  // the plane computed here and the one of the header agree
  EXPECT_LT((slave.unit_normal(v2(0.5, 0.5)) - P.n).norm(), 1e-15);
}

// 5. AD derivatives against central finite differences.
namespace
{
  template <typename Number>
  Number
  functional(const std::array<Number, 24> &X, const unsigned int degree)
  {
    BilinearFace<Number> s, m;
    for (unsigned int a = 0; a < 4; ++a)
      for (unsigned int d = 0; d < 3; ++d)
        {
          s.x[a][d] = X[3 * a + d];
          m.x[a][d] = X[12 + 3 * a + d];
        }
    const auto pts = segment_integration_points(s, m, degree);
    Number     J   = 0.;
    using std::cos;
    using std::sin;
    for (const auto &p : pts)
      {
        const Number f =
          (1. + 0.3 * p.slave_xi[0] + 0.2 * p.slave_xi[1] * p.slave_xi[1]) *
          (0.5 + p.master_xi[0] * p.master_xi[1] + 0.1 * sin(p.master_xi[0])) *
          cos(0.4 * p.slave_xi[1] - 0.2 * p.master_xi[1]);
        J += p.weight * f;
      }
    return J;
  }
} // namespace

namespace
{
  /** Master rotated by 30 degrees about the slave centre, tilted and warped,
     flipped: the clip polygon is an octagon of edge-edge intersections. */
  Face
  octagon_master()
  {
    Face m = rotated_square(M_PI / 6., 0.52, 0.49, 0.08, true);
    m.x[0][2] += 0.03;
    m.x[1][2] -= 0.02;
    m.x[3][2] += 0.05;
    m.x[2][0] += 0.02;
    return m;
  }
} // namespace

TEST(MortarSegment, ADAgainstFiniteDifferences)
{
  for (const bool octagon : {false, true})
    {
      const Face s = warped_slave(),
                 m = octagon ? octagon_master() : tilted_master();
      std::array<double, 24> X;
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int d = 0; d < 3; ++d)
          {
            X[3 * a + d]      = s.x[a][d];
            X[12 + 3 * a + d] = m.x[a][d];
          }
      // generic: the clip polygon has vertices of both faces and intersections
      // (first case), or 8 intersections (second case); with the 6-point rule,
      // 6 points per fan triangle
      {
        const auto pts = segment_integration_points(s, m, 4);
        std::cout << "  " << (octagon ? "octagon" : "tilted")
                  << " master: clip polygon with " << pts.size() / 6
                  << " vertices" << std::endl;
        if (octagon)
          EXPECT_EQ(pts.size(), 8u * 6u);
        else
          EXPECT_GE(pts.size(), 4u * 6u);
      }
      for (const unsigned int degree : {2u, 4u})
        {
          std::array<AD, 24> Xad;
          for (unsigned int i = 0; i < 24; ++i)
            Xad[i] = AD(24, i, X[i]);
          const AD J = functional(Xad, degree);
          EXPECT_NEAR(J.val(), functional(X, degree), 1e-14);

          const double h    = 1e-6;
          double       gmax = 0;
          for (unsigned int i = 0; i < 24; ++i)
            gmax = std::max(gmax, std::abs(J.dx(i)));
          double max_abs = 0, max_rel = 0;
          for (unsigned int i = 0; i < 24; ++i)
            {
              auto Xp = X, Xm = X;
              Xp[i] += h;
              Xm[i] -= h;
              const double fd =
                (functional(Xp, degree) - functional(Xm, degree)) / (2 * h);
              const double ad  = J.dx(i);
              const double dif = std::abs(fd - ad);
              max_abs          = std::max(max_abs, dif);
              max_rel =
                std::max(max_rel, dif / std::max(std::abs(ad), 1e-3 * gmax));
              EXPECT_LE(dif, 1e-6 * std::max(std::abs(ad), 1e-2 * gmax))
                << "coordinate " << i << " AD " << ad << " FD " << fd;
            }
          std::cout << "  degree " << degree << ": J = " << J.val()
                    << ", max |dJ| = " << gmax
                    << ", max |AD - FD| = " << max_abs << ", max relative "
                    << max_rel << std::endl;
        }
    }
}

// 6. Partition of unity: four non-matching, non-planar master faces tiling a
// region that covers the slave (a parallelogram, so that N_a^s is polynomial in
// the plane).
TEST(MortarSegment, PartitionOfUnity)
{
  const Face slave =
    face(v3(0, 0, 0), v3(1.1, 0.1, 0), v3(0.2, 0.9, 0), v3(1.3, 1.0, 0));
  // 3 x 3 master nodes; shared edges are identical, so the projections tile the
  // plane.
  std::array<std::array<V3, 3>, 3> node;
  const double xs[3] = {-0.3, 0.47, 1.6}, ys[3] = {-0.25, 0.58, 1.4};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      node[i][j] = v3(xs[i] + 0.07 * j - 0.03 * i * j,
                      ys[j] + 0.05 * i,
                      0.05 + 0.02 * std::sin(1.0 + i + 2. * j));
  std::vector<Face> masters;
  for (unsigned int i = 0; i < 2; ++i)
    for (unsigned int j = 0; j < 2;
         ++j) // flipped orientation: vertex 1 along j
      masters.push_back(
        face(node[i][j], node[i][j + 1], node[i + 1][j], node[i + 1][j + 1]));

  double                area = 0;
  std::array<double, 4> sumM{}, D{};
  for (const Face &m : masters)
    {
      const auto pts = segment_integration_points(slave, m, 4);
      EXPECT_FALSE(pts.empty());
      for (const auto &p : pts)
        {
          area += p.weight;
          const auto Ns = Face::shape_values(p.slave_xi),
                     Nm = Face::shape_values(p.master_xi);
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int b = 0; b < 4; ++b)
              sumM[a] += p.weight * Ns[a] * Nm[b];
        }
    }
  // int N_a^s over the slave: Gauss on [0,1]^2 with the (constant) area element
  const double    J = std::abs(1.1 * 0.9 - 0.1 * 0.2);
  const QGauss<2> g(4);
  for (unsigned int q = 0; q < g.size(); ++q)
    {
      const auto N = Face::shape_values(v2(g.point(q)[0], g.point(q)[1]));
      for (unsigned int a = 0; a < 4; ++a)
        D[a] += g.weight(q) * J * N[a];
    }
  double err = 0;
  for (unsigned int a = 0; a < 4; ++a)
    err = std::max(err, std::abs(sumM[a] - D[a]));
  std::cout << "  sum of weights " << std::setprecision(17) << area
            << " (slave area " << J << ", difference " << area - J
            << "), max_a |sum_b M_ab - D_a| = " << err << std::endl;
  EXPECT_NEAR(area, J, 1e-13);
  EXPECT_LT(err, 1e-13);
}

// 7. No overlap -> empty; touching along an edge only -> empty.
TEST(MortarSegment, NoOverlap)
{
  const Face slave = square();
  EXPECT_TRUE(
    segment_integration_points(slave, square_flipped(2.0, 0.3, 0.1)).empty());
  EXPECT_TRUE(
    segment_integration_points(slave, square_flipped(1.0, 0.3, 0.1)).empty());
  EXPECT_TRUE(
    segment_integration_points(slave, square_flipped(1.0, 1.0, 0.0)).empty());
  EXPECT_TRUE(
    segment_integration_points(
      slave, rotated_square(M_PI / 4, 1.0 + std::sqrt(0.5) + 1e-9, 0.5))
      .empty());
  // tiny overlap above the threshold is not dropped
  EXPECT_NEAR(sum_weights(segment_integration_points(
                slave, square_flipped(0.999, 0.0, 0.1))),
              0.001,
              1e-14);
}

// BilinearFace basics: shape functions, tangents, normal orientation,
// projection.
TEST(MortarSegment, BilinearFace)
{
  const Face f  = warped_slave();
  const V2   xi = v2(0.3, 0.7);
  const auto N  = Face::shape_values(xi);
  EXPECT_NEAR(N[0] + N[1] + N[2] + N[3], 1., 1e-15);
  for (unsigned int k = 0; k < 2; ++k)
    {
      V2 xp = xi, xm = xi;
      xp[k] += 1e-6;
      xm[k] -= 1e-6;
      EXPECT_LT((f.tangent(xi, k) - (f.point(xp) - f.point(xm)) / 2e-6).norm(),
                1e-9);
    }
  EXPECT_GT(f.unit_normal(xi)[2], 0.9);
  EXPECT_NEAR(f.unit_normal(xi).norm(), 1., 1e-15);
  const V3 d = v3(0.1, -0.2, 1.0);
  const V3 p = f.point(xi) + 0.37 * d; // point(xi) + s d = p with s = 0.37
  V2       xi2;
  double   s;
  ASSERT_TRUE(f.project_along(p, d, xi2, s));
  EXPECT_NEAR(xi2[0], 0.3, 1e-14);
  EXPECT_NEAR(xi2[1], 0.7, 1e-14);
  EXPECT_NEAR(s, 0.37, 1e-14);
  // direction in the plane of a flat face: no solution
  EXPECT_FALSE(square().project_along(v3(0.5, 0.5, 1.0), v3(1, 0, 0), xi2, s));
}

// Invariance: a rigid motion of both faces and a renumbering of the master that
// flips its orientation change neither the overlap area nor the mortar matrix.
TEST(MortarSegment, RigidMotionAndMasterNumbering)
{
  const Face s = warped_slave(), m = tilted_master();
  // rotation about the axis (1, 2, 2)/3 by 50 degrees, translation (0.4,
  // -1.2, 2.5)
  const V3     k      = v3(1. / 3., 2. / 3., 2. / 3.);
  const double t      = 50. * M_PI / 180.;
  const auto   motion = [&](const V3 &x) {
    return std::cos(t) * x + std::sin(t) * cross_product_3d(k, x) +
           (1. - std::cos(t)) * (k * x) * k + v3(0.4, -1.2, 2.5);
  };
  Face s2 = s, m2 = m, m3 = m;
  for (unsigned int a = 0; a < 4; ++a)
    {
      s2.x[a] = motion(s.x[a]);
      m2.x[a] = motion(m.x[a]);
    }
  // m3: vertices 1 and 2 swapped (opposite orientation, xi_m3 = (xi_1, xi_0))
  std::swap(m3.x[1], m3.x[2]);

  const auto mortar = [](const std::vector<MortarPoint<double>> &pts,
                         const bool                              swap_m) {
    FullMatrix<double> M(4, 4);
    for (const auto &p : pts)
      {
        const V2 xm = swap_m ? v2(p.master_xi[1], p.master_xi[0]) : p.master_xi;
        const auto Ns = Face::shape_values(p.slave_xi),
                   Nm = Face::shape_values(xm);
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int b = 0; b < 4; ++b)
            M(a, b) += p.weight * Ns[a] * Nm[b];
      }
    return M;
  };
  const auto p1               = segment_integration_points(s, m, 6),
             p2               = segment_integration_points(s2, m2, 6),
             p3               = segment_integration_points(s, m3, 6);
  const FullMatrix<double> M1 = mortar(p1, false), M2 = mortar(p2, false),
                           M3 = mortar(p3, true);
  double e2 = 0, e3 = 0;
  for (unsigned int a = 0; a < 4; ++a)
    for (unsigned int b = 0; b < 4; ++b)
      {
        e2 = std::max(e2, std::abs(M1(a, b) - M2(a, b)));
        e3 = std::max(e3, std::abs(M1(a, b) - M3(a, b)));
      }
  std::cout << "  max |M - M(rigid motion)| = " << e2
            << ", max |M - M(renumbered master)| = " << e3 << std::endl;
  EXPECT_NEAR(sum_weights(p1), sum_weights(p2), 1e-14);
  EXPECT_NEAR(sum_weights(p1), sum_weights(p3), 1e-14);
  EXPECT_LT(e2, 1e-14);
  EXPECT_LT(e3, 1e-14);
}
