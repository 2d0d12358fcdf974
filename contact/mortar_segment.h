/**
 * @file mortar_segment.h
 * Segment-based mortar integration of one slave / master face pair in 3D.
 *
 * References
 *  - M.A. Puso, T.A. Laursen, "A mortar segment-to-segment contact method for
 * large deformation solid mechanics", CMAME 193 (2004) 601-629.
 *  - A. Popp, M.W. Gee, W.A. Wall, "A finite deformation mortar contact
 * formulation using a primal-dual active set strategy", IJNME 79 (2009)
 * 1354-1391, and A. Popp, M. Gitterle, M.W. Gee, W.A. Wall, "A dual mortar
 * approach for 3D finite deformation contact with consistent linearization",
 * IJNME 83 (2010) 1428-1465 (auxiliary plane, clipping, triangulation of the
 * clip polygon).
 *  - D.A. Dunavant, "High degree efficient symmetrical Gaussian quadrature
 * rules for the triangle", IJNME 21 (1985) 1129-1148 (rules of degree 2, 4, 6
 * with 3, 6, 12 points).
 *
 * Algorithm of segment_integration_points(slave, master, degree)
 *  1. Auxiliary plane: x0 = slave.point((1/2,1/2)), n0 =
 * slave.unit_normal((1/2,1/2)). In-plane orthonormal basis e1 = t0/|t0| (t0 =
 * slave tangent 0 at the centre, which is orthogonal to n0), e2 = n0 x e1, so
 * (e1, e2, n0) is right-handed.
 *  2. The 4 slave and the 4 master vertices are projected onto the plane along
 * n0; a vertex x gets the plane coordinates ((x-x0).e1, (x-x0).e2). A bilinear
 * face has straight edges, so the projected face is exactly the polygon of the
 * projected vertices in the cyclic order 0,1,3,2. A polygon with negative
 * signed area (for the master the usual case: its normal points against n0) is
 * reversed, so both polygons are counter-clockwise.
 *  3. Sutherland-Hodgman: the master polygon (subject, may even be non-convex)
 * is clipped against the half planes of the edges of the slave polygon (clip
 * polygon, must be convex). A vertex counts as inside when its signed distance
 * to the edge is >= -tol (tol = 1e-14 x slave diameter); an intersection point
 * is only created between a vertex inside and one outside, so the divisions
 * never degenerate. Consecutive vertices closer than 1e-13 x diameter are
 * merged.
 *  4. If the clip polygon has fewer than 3 vertices or its area is < 1e-12 x
 * (projected) slave area, the pair has no overlap: the result is empty.
 *  5. The clip polygon (convex) is triangulated from its vertex centroid c:
 * triangles (c, v_i, v_{i+1}); on each one the triangle rule of the requested
 * degree is placed (degree 0/1: centroid; 2: 3 points; 3, 4: 6 points; 5, 6: 12
 * points (Dunavant); 7..30: collapsed (Duffy) tensor-product Gauss rule, exact
 * for the degree; larger degrees throw). weight = rule weight (sum 1) x signed
 * triangle area (positive for the CCW polygon).
 *  6. Every integration point X = x0 + q1 e1 + q2 e2 is projected back along n0
 * onto the slave and the master face (BilinearFace::project_along), which gives
 * slave_xi and master_xi. A failing projection (folded face, direction in the
 * face's plane) throws.
 *
 * Differentiability: every operation on coordinates is done in Number; the code
 * branches only on values (internal::value()). With Number =
 * Sacado::Fad::DFad<double> seeded on the 24 nodal coordinates, the derivatives
 * of xi and weights are exact for fixed clipping combinatorics. project_along
 * iterates in plain numbers (to convergence, plus one extra step) and then
 * takes one Newton step in Number from the converged values, with the residual
 * r in Number and the Jacobian J in plain numbers (J's derivative would
 * multiply r, zero at convergence): the derivative of that step is
 * -J^{-1} dr/dx, the implicit-function derivative of the solution, which
 * Newton iterations in Number would only converge to (and cost about twice the
 * whole pair integral).
 */
#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/tensor.h>

// ProductType / EnableIfScalar for Sacado numbers in deal.II tensors; includes
// Sacado.
#include <deal.II/differentiation/ad/sacado_product_types.h>

#include <Sacado_Traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

namespace evar
{
  namespace contact
  {
    using namespace dealii;

    namespace internal
    {
      /** The double value of a number (a Sacado type or a built-in one). */
      template <typename Number>
      inline double
      value(const Number &v)
      {
        return Sacado::ScalarValue<Number>::eval(v);
      }

      template <typename Number>
      inline Number
      sqrt_of(const Number &v)
      {
        using std::sqrt;
        return sqrt(v);
      }

      template <typename Number>
      inline Tensor<1, 3, Number>
      cross(const Tensor<1, 3, Number> &a, const Tensor<1, 3, Number> &b)
      {
        Tensor<1, 3, Number> c;
        c[0] = a[1] * b[2] - a[2] * b[1];
        c[1] = a[2] * b[0] - a[0] * b[2];
        c[2] = a[0] * b[1] - a[1] * b[0];
        return c;
      }

      /** z-component of the 2D cross product a x b. */
      template <typename Number>
      inline Number
      cross2(const Tensor<1, 2, Number> &a, const Tensor<1, 2, Number> &b)
      {
        return a[0] * b[1] - a[1] * b[0];
      }

      /** Signed area (shoelace) of a 2D polygon. */
      template <typename Number>
      inline Number
      signed_area(const std::vector<Tensor<1, 2, Number>> &poly)
      {
        Number a = 0.;
        for (unsigned int i = 0; i < poly.size(); ++i)
          a += cross2(poly[i], poly[(i + 1) % poly.size()]);
        return 0.5 * a;
      }

      /** Quadrature point on the reference triangle: barycentric coordinates
         (l0, l1, l2) and weight; the weights sum to 1 (multiply by the triangle
         area). */
      struct TrianglePoint
      {
        double l0, l1, l2, w;
      };

      /** Add the orbit of the barycentric point (a, b, b) (3 points). */
      inline void
      add_orbit_3(std::vector<TrianglePoint> &r,
                  const double                a,
                  const double                b,
                  const double                w)
      {
        r.push_back({a, b, b, w});
        r.push_back({b, a, b, w});
        r.push_back({b, b, a, w});
      }

      /** Add the orbit of the barycentric point (a, b, c), all different (6
       * points). */
      inline void
      add_orbit_6(std::vector<TrianglePoint> &r,
                  const double                a,
                  const double                b,
                  const double                c,
                  const double                w)
      {
        r.push_back({a, b, c, w});
        r.push_back({a, c, b, w});
        r.push_back({b, a, c, w});
        r.push_back({b, c, a, w});
        r.push_back({c, a, b, w});
        r.push_back({c, b, a, w});
      }

      /** Collapsed (Duffy) Gauss rule, exact for total degree `degree`. */
      inline std::vector<TrianglePoint>
      collapsed_gauss_rule(const unsigned int degree)
      {
        // x = u, y = v (1-u): the Jacobian (1-u) raises the degree in u by one,
        // so n Gauss points (exact for 2n-1) per direction with 2n-1 >=
        // degree+1, n = ceil((degree+2)/2).
        const unsigned int         n = (degree + 3) / 2;
        const QGauss<1>            g(n);
        std::vector<TrianglePoint> r;
        r.reserve(n * n);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j < n; ++j)
            {
              const double u = g.point(i)[0], v = g.point(j)[0];
              const double x = u, y = v * (1. - u);
              r.push_back(
                {1. - x - y, x, y, 2. * g.weight(i) * g.weight(j) * (1. - u)});
            }
        return r;
      }

      /** A triangle rule exact for polynomials of total degree `degree`. */
      inline const std::vector<TrianglePoint> &
      triangle_rule(const unsigned int degree)
      {
        static const std::vector<TrianglePoint> centroid = {
          {1. / 3., 1. / 3., 1. / 3., 1.}};
        // Dunavant (1985), degree 2, 3 points.
        static const std::vector<TrianglePoint> d2 = [] {
          std::vector<TrianglePoint> r;
          add_orbit_3(r, 2. / 3., 1. / 6., 1. / 3.);
          return r;
        }();
        // Dunavant (1985), degree 4, 6 points.
        static const std::vector<TrianglePoint> d4 = [] {
          std::vector<TrianglePoint> r;
          add_orbit_3(r,
                      0.108103018168070,
                      0.445948490915965,
                      0.223381589678011);
          add_orbit_3(r,
                      0.816847572980459,
                      0.091576213509771,
                      0.109951743655322);
          return r;
        }();
        // Dunavant (1985), degree 6, 12 points.
        static const std::vector<TrianglePoint> d6 = [] {
          std::vector<TrianglePoint> r;
          add_orbit_3(r,
                      0.501426509658179,
                      0.249286745170910,
                      0.116786275726379);
          add_orbit_3(r,
                      0.873821971016996,
                      0.063089014491502,
                      0.050844906370207);
          add_orbit_6(r,
                      0.053145049844817,
                      0.310352451033784,
                      0.636502499121399,
                      0.082851075618374);
          return r;
        }();
        if (degree <= 1)
          return centroid;
        if (degree == 2)
          return d2;
        if (degree <= 4)
          return d4;
        if (degree <= 6)
          return d6;
        // Higher degrees: built once per degree (thread-safe static init is per
        // object, so keep one cache per degree up to a bound).
        static const std::vector<std::vector<TrianglePoint>> high = [] {
          std::vector<std::vector<TrianglePoint>> h(31);
          for (unsigned int p = 7; p <= 30; ++p)
            h[p] = collapsed_gauss_rule(p);
          return h;
        }();
        AssertThrow(degree <= 30,
                    ExcMessage(
                      "segment_integration_points: degree > 30 not supported"));
        return high[degree];
      }
    } // namespace internal

    /** Bilinear quadrilateral in 3D, deal.II face vertex order on [0,1]^2:
        0:(0,0) 1:(1,0) 2:(0,1) 3:(1,1). */
    template <typename Number>
    struct BilinearFace
    {
      std::array<Tensor<1, 3, Number>, 4> x;

      /** N_a(xi) */
      static std::array<Number, 4>
      shape_values(const Tensor<1, 2, Number> &xi)
      {
        const Number u = xi[0], v = xi[1];
        const Number mu = 1. - u, mv = 1. - v;
        return {{mu * mv, u * mv, mu * v, u * v}};
      }

      Tensor<1, 3, Number>
      point(const Tensor<1, 2, Number> &xi) const
      {
        const std::array<Number, 4> N = shape_values(xi);
        Tensor<1, 3, Number>        p;
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int d = 0; d < 3; ++d)
            p[d] += N[a] * x[a][d];
        return p;
      }

      /** dx/dxi_k, k = 0, 1 */
      Tensor<1, 3, Number>
      tangent(const Tensor<1, 2, Number> &xi, const unsigned int k) const
      {
        Assert(k < 2, ExcIndexRange(k, 0, 2));
        // dN_a/dxi_k
        std::array<Number, 4> dN;
        if (k == 0)
          {
            const Number mv = 1. - xi[1];
            dN              = {{-mv, mv, -xi[1], xi[1]}};
          }
        else
          {
            const Number mu = 1. - xi[0];
            dN              = {{-mu, -xi[0], mu, xi[0]}};
          }
        Tensor<1, 3, Number> t;
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int d = 0; d < 3; ++d)
            t[d] += dN[a] * x[a][d];
        return t;
      }

      /** (t0 x t1) / |t0 x t1| : right-hand rule of the vertex order. */
      Tensor<1, 3, Number>
      unit_normal(const Tensor<1, 2, Number> &xi) const
      {
        const Tensor<1, 3, Number> n =
          internal::cross(tangent(xi, 0), tangent(xi, 1));
        const Number norm = internal::sqrt_of(Number(n * n));
        return n / norm;
      }

      /** Point of the face that projects onto p along direction d (solve
         point(xi) + s d = p by Newton for (xi, s)); returns false if it did not
         converge; xi may lie outside [0,1]^2. Starts at xi = (1/2, 1/2), s = 0;
         converged when |dxi|_inf < 1e-13 and |ds| < 1e-13 (1 + face size /
         |d|_inf); then one more Newton step is taken. For an AD Number the
         iterations are done in plain numbers and one step in Number follows
          from the converged values (its derivatives are those of the solution).
       */
      bool
      project_along(const Tensor<1, 3, Number> &p,
                    const Tensor<1, 3, Number> &d,
                    Tensor<1, 2, Number>       &xi,
                    Number                     &s) const
      {
        using internal::value;
        if constexpr (!std::is_same_v<Number, double>)
          {
            // Newton in plain numbers to convergence, then one Newton step
            // in Number from there: at a converged xi the step's derivative
            // is -J^{-1} dr/dx, the implicit-function derivative that the
            // iterations in Number converge to, at a fraction of their cost.
            BilinearFace<double> plain;
            Tensor<1, 3>         pv, dv;
            for (unsigned int c = 0; c < 3; ++c)
              {
                for (unsigned int a = 0; a < 4; ++a)
                  plain.x[a][c] = value(x[a][c]);
                pv[c] = value(p[c]);
                dv[c] = value(d[c]);
              }
            Tensor<1, 2> xv;
            double       sv = 0.;
            if (!plain.project_along(pv, dv, xv, sv))
              return false;
            // r(xi, x) = point(xi) + s d - p at the converged (xi, s), in
            // Number (shape values in plain numbers: xi carries no
            // derivatives yet). The step -J^{-1} r takes J = [t0 t1 d] in
            // plain numbers: its derivative would multiply r, which is zero
            // at convergence up to round-off, so the step's derivative is
            // -J^{-1} dr/dx exactly as with J in Number, at a fraction of
            // the cost (the tangents and cross products in Number were a
            // quarter of the contact assembly).
            const auto           N = BilinearFace<double>::shape_values(xv);
            Tensor<1, 3, Number> r;
            for (unsigned int c = 0; c < 3; ++c)
              {
                r[c] = sv * d[c] - p[c];
                for (unsigned int a = 0; a < 4; ++a)
                  r[c] += N[a] * x[a][c];
              }
            const Tensor<1, 3> t0  = plain.tangent(xv, 0),
                               t1  = plain.tangent(xv, 1);
            const Tensor<1, 3> c12 = internal::cross(t1, dv);
            const double       det = t0 * c12;
            const Tensor<1, 3> c20 = internal::cross(dv, t0);
            const Tensor<1, 3> c01 = internal::cross(t0, t1);
            xi[0]                  = xv[0] - (r * c12) / det;
            xi[1]                  = xv[1] - (r * c20) / det;
            s                      = sv - (r * c01) / det;
            return true;
          }
        double size = 0.;
        for (unsigned int a = 1; a < 4; ++a)
          for (unsigned int c = 0; c < 3; ++c)
            size = std::max(size, std::abs(value(x[a][c]) - value(x[0][c])));
        double dnorm = 0.;
        for (unsigned int c = 0; c < 3; ++c)
          dnorm = std::max(dnorm, std::abs(value(d[c])));
        if (size == 0. || dnorm == 0.)
          return false;
        const double s_scale = size / dnorm;

        xi[0]          = 0.5;
        xi[1]          = 0.5;
        s              = 0.;
        bool converged = false;
        for (unsigned int it = 0; it < 50; ++it)
          {
            const Tensor<1, 3, Number> r  = point(xi) + s * d - p;
            const Tensor<1, 3, Number> t0 = tangent(xi, 0), t1 = tangent(xi, 1);
            // J = [t0 t1 d]; Cramer's rule for J delta = -r.
            const Tensor<1, 3, Number> c12 = internal::cross(t1, d);
            const Number               det = t0 * c12;
            if (!(std::abs(value(det)) > 1e-14 * size * size * dnorm))
              return false;
            const Tensor<1, 3, Number> c20 = internal::cross(d, t0);
            const Tensor<1, 3, Number> c01 = internal::cross(t0, t1);
            const Number               d0  = -(r * c12) / det;
            const Number               d1  = -(r * c20) / det;
            const Number               ds  = -(r * c01) / det;
            xi[0] += d0;
            xi[1] += d1;
            s += ds;
            if (converged)
              return true; // the extra step is done
            if (!std::isfinite(value(s)) || std::abs(value(xi[0])) > 1e6 ||
                std::abs(value(xi[1])) > 1e6)
              return false;
            if (std::abs(value(d0)) < 1e-13 && std::abs(value(d1)) < 1e-13 &&
                std::abs(value(ds)) < 1e-13 * (1. + s_scale))
              converged = true;
          }
        return converged;
      }
    };

    template <typename Number>
    struct MortarPoint
    {
      Tensor<1, 2, Number> slave_xi;  // in [0,1]^2
      Tensor<1, 2, Number> master_xi; // in [0,1]^2 (up to round-off)
      Number weight; // integration weight = rule weight x area element on
                     // the auxiliary plane
    };

    /** Segment-based mortar integration points of a slave / master face pair;
       see the description at the top of this file. Returns an empty vector when
       the projections of the two faces onto the auxiliary plane of the slave do
       not overlap (overlap area < 1e-12 x slave area). */
    template <typename Number>
    std::vector<MortarPoint<Number>>
    segment_integration_points(const BilinearFace<Number> &slave,
                               const BilinearFace<Number> &master,
                               const unsigned int          degree = 4)
    {
      using internal::value;
      using Vec2 = Tensor<1, 2, Number>;
      using Vec3 = Tensor<1, 3, Number>;

      Vec2 centre;
      centre[0]     = 0.5;
      centre[1]     = 0.5;
      const Vec3 x0 = slave.point(centre);
      const Vec3 n0 = slave.unit_normal(centre);
      const Vec3 t0 = slave.tangent(centre, 0);
      const Vec3 e1 = t0 / internal::sqrt_of(Number(t0 * t0));
      const Vec3 e2 = internal::cross(n0, e1);

      const auto to_plane = [&](const Vec3 &y) {
        const Vec3 dy = y - x0;
        Vec2       q;
        q[0] = dy * e1;
        q[1] = dy * e2;
        return q;
      };

      // Cyclic vertex order of a deal.II face.
      static constexpr std::array<unsigned int, 4> cyclic = {{0, 1, 3, 2}};
      std::vector<Vec2> slave_poly(4), master_poly(4);
      for (unsigned int i = 0; i < 4; ++i)
        {
          slave_poly[i]  = to_plane(slave.x[cyclic[i]]);
          master_poly[i] = to_plane(master.x[cyclic[i]]);
        }
      const double slave_area_value = value(internal::signed_area(slave_poly));
      if (slave_area_value < 0.)
        std::reverse(slave_poly.begin(), slave_poly.end());
      if (value(internal::signed_area(master_poly)) < 0.)
        std::reverse(master_poly.begin(), master_poly.end());
      const double slave_area = std::abs(slave_area_value);

      double diameter = 0.;
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = i + 1; j < 4; ++j)
          {
            const double dx = value(slave_poly[i][0]) - value(slave_poly[j][0]);
            const double dy = value(slave_poly[i][1]) - value(slave_poly[j][1]);
            diameter        = std::max(diameter, std::sqrt(dx * dx + dy * dy));
          }
      if (!(slave_area > 0.) || !(diameter > 0.))
        return {};

      // Sutherland-Hodgman: clip the master polygon against the edges of the
      // slave polygon.
      std::vector<Vec2> poly = master_poly, input;
      poly.reserve(16);
      input.reserve(16);
      std::vector<Number> side;
      side.reserve(16);
      const double tol_side = 1e-14 * diameter;
      for (unsigned int e = 0; e < slave_poly.size() && poly.size() > 0; ++e)
        {
          const Vec2  &a   = slave_poly[e];
          const Vec2  &b   = slave_poly[(e + 1) % slave_poly.size()];
          const Vec2   ab  = b - a;
          const Number lab = internal::sqrt_of(Number(ab * ab));
          input.swap(poly);
          poly.clear();
          side.clear();
          // signed distance of the vertices to the edge line, positive inside
          // (left)
          for (const Vec2 &p : input)
            side.push_back(internal::cross2(ab, Vec2(p - a)) / lab);
          const unsigned int n = input.size();
          for (unsigned int i = 0; i < n; ++i)
            {
              const unsigned int j = (i + 1) % n; // edge input[i] -> input[j]
              const bool         in_i = value(side[i]) >= -tol_side;
              const bool         in_j = value(side[j]) >= -tol_side;
              if (in_i)
                poly.push_back(input[i]);
              if (in_i != in_j)
                {
                  const Number t = side[i] / (side[i] - side[j]);
                  poly.push_back(input[i] + t * (input[j] - input[i]));
                }
            }
        }

      // Merge (nearly) coincident consecutive vertices.
      {
        const double      tol_merge = 1e-13 * diameter;
        std::vector<Vec2> merged;
        merged.reserve(poly.size());
        for (const Vec2 &p : poly)
          {
            if (!merged.empty())
              {
                const double dx = value(p[0]) - value(merged.back()[0]);
                const double dy = value(p[1]) - value(merged.back()[1]);
                if (std::sqrt(dx * dx + dy * dy) < tol_merge)
                  continue;
              }
            merged.push_back(p);
          }
        while (merged.size() > 1)
          {
            const double dx =
              value(merged.front()[0]) - value(merged.back()[0]);
            const double dy =
              value(merged.front()[1]) - value(merged.back()[1]);
            if (std::sqrt(dx * dx + dy * dy) < tol_merge)
              merged.pop_back();
            else
              break;
          }
        poly.swap(merged);
      }
      if (poly.size() < 3)
        return {};
      if (!(value(internal::signed_area(poly)) >= 1e-12 * slave_area))
        return {};

      // Triangulate from the vertex centroid.
      Vec2 c;
      for (const Vec2 &p : poly)
        c += p;
      c /= Number(static_cast<double>(poly.size()));

      const std::vector<internal::TrianglePoint> &rule =
        internal::triangle_rule(degree);
      std::vector<MortarPoint<Number>> result;
      result.reserve(poly.size() * rule.size());
      for (unsigned int i = 0; i < poly.size(); ++i)
        {
          const Vec2  &v1 = poly[i];
          const Vec2  &v2 = poly[(i + 1) % poly.size()];
          const Number area =
            0.5 * internal::cross2(Vec2(v1 - c), Vec2(v2 - c));
          // A sliver from collinear vertices contributes nothing.
          if (!(std::abs(value(area)) > 1e-15 * slave_area))
            continue;
          for (const internal::TrianglePoint &g : rule)
            {
              const Vec2          q = g.l0 * c + g.l1 * v1 + g.l2 * v2;
              const Vec3          X = x0 + q[0] * e1 + q[1] * e2;
              MortarPoint<Number> mp;
              Number              s;
              AssertThrow(
                slave.project_along(X, n0, mp.slave_xi, s),
                ExcMessage(
                  "segment_integration_points: projection onto the slave "
                  "face did not converge"));
              AssertThrow(
                master.project_along(X, n0, mp.master_xi, s),
                ExcMessage(
                  "segment_integration_points: projection onto the master "
                  "face did not converge"));
              mp.weight = g.w * area;
              result.push_back(mp);
            }
        }
      return result;
    }
  } // namespace contact
} // namespace evar
