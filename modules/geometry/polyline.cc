#include <deal.II/base/exceptions.h>

#include <modules/geometry/polyline.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evar
{
  std::vector<Tensor<1, 3>>
  curve_tangents(const std::vector<Point<3>> &x, const std::string &name)
  {
    const unsigned int n = x.size();
    AssertThrow(n >= 2,
                ExcMessage(name + " needs at least two points, got " +
                           std::to_string(n) + "."));
    std::vector<Tensor<1, 3>> t(n);
    for (unsigned int j = 0; j < n; ++j)
      {
        const unsigned int a = (j == 0 ? 0 : j - 1);
        const unsigned int b = (j == n - 1 ? n - 1 : j + 1);
        const Tensor<1, 3> d = x[b] - x[a];
        const double       l = d.norm();
        AssertThrow(
          l > 0.,
          ExcMessage(
            name + ": the tangent (E6) at point " + std::to_string(j) +
            " is undefined: its neighbours " + std::to_string(a) + " and " +
            std::to_string(b) +
            " coincide, the curve folds back on itself there (for an "
            "interpolated control curve (E10): the initial and target curves "
            "run against each other)."));
        t[j] = d / l;
      }
    return t;
  }



  CurveFrame
  initial_frame(const Tensor<1, 3> &tangent, const Tensor<1, 3> &normal_hint)
  {
    CurveFrame f;
    AssertThrow(tangent.norm() > 0.,
                ExcMessage("initial_frame(): zero tangent."));
    f.tangent           = tangent / tangent.norm();
    Tensor<1, 3> n      = normal_hint - (normal_hint * f.tangent) * f.tangent;
    const double h_norm = normal_hint.norm();
    if (h_norm == 0. || n.norm() < 1e-6 * h_norm)
      {
        unsigned int axis = 0;
        for (unsigned int d = 1; d < 3; ++d)
          if (std::abs(f.tangent[d]) < std::abs(f.tangent[axis]))
            axis = d;
        Tensor<1, 3> e;
        e[axis] = 1.;
        n       = e - (e * f.tangent) * f.tangent;
      }
    f.normal   = n / n.norm();
    f.binormal = cross_product_3d(f.tangent, f.normal);
    f.binormal /= f.binormal.norm();
    return f;
  }



  CurveFrame
  transport_frame(const CurveFrame &previous, const Tensor<1, 3> &tangent)
  {
    CurveFrame f;
    f.tangent             = tangent / tangent.norm();
    const Tensor<1, 3> bt = cross_product_3d(previous.binormal, f.tangent);
    if (bt.norm() >= 1e-8)
      {
        f.normal   = bt / bt.norm();
        f.binormal = cross_product_3d(f.tangent, f.normal);
        f.binormal /= f.binormal.norm();
        return f;
      }
    // Degenerate projection: minimal rotation t_prev -> t (Rodrigues).
    const Tensor<1, 3> &t0     = previous.tangent;
    const Tensor<1, 3>  k      = cross_product_3d(t0, f.tangent);
    const double        s      = k.norm();
    const double        c      = t0 * f.tangent;
    auto                rotate = [&](const Tensor<1, 3> &v) {
      if (s < 1e-14)
        return v;
      const Tensor<1, 3> a = k / s;
      return Tensor<1, 3>(v * c + cross_product_3d(a, v) * s +
                          a * (a * v) * (1. - c));
    };
    Tensor<1, 3> n = rotate(previous.normal);
    n -= (n * f.tangent) * f.tangent;
    f.normal   = n / n.norm();
    f.binormal = cross_product_3d(f.tangent, f.normal);
    f.binormal /= f.binormal.norm();
    return f;
  }



  std::vector<CurveFrame>
  rotation_minimising_frames(const std::vector<Tensor<1, 3>> &t,
                             const CurveFrame                &first)
  {
    AssertThrow(!t.empty() && (first.tangent - t[0]).norm() < 1e-10,
                ExcMessage("rotation_minimising_frames(): the first frame's "
                           "tangent is not the curve's tangent at point 0."));
    std::vector<CurveFrame> frames(t.size());
    frames[0] = first;
    for (unsigned int j = 1; j < t.size(); ++j)
      frames[j] = transport_frame(frames[j - 1], t[j]);
    return frames;
  }



  Polyline::Polyline(std::vector<Point<3>> points, const std::string &name_in)
    : name(name_in)
    , x(std::move(points))
  {
    const unsigned int n = x.size();
    AssertThrow(n >= 2,
                ExcMessage(name + " needs at least two points, got " +
                           std::to_string(n) + "."));
    s.resize(n);
    s[0] = 0.;
    for (unsigned int j = 1; j < n; ++j)
      s[j] = s[j - 1] + x[j].distance(x[j - 1]);
    for (unsigned int j = 1; j < n; ++j)
      AssertThrow(
        x[j].distance(x[j - 1]) > 1e-12 * s.back(),
        ExcMessage(
          name + ": points " + std::to_string(j - 1) + " and " +
          std::to_string(j) +
          " are identical (closer than 1e-12 of the curve length); the tangent "
          "(E6) is undefined there. Remove duplicate points."));
    t = curve_tangents(x, name);
  }



  Point<3>
  Polyline::point_at(const double s_query) const
  {
    if (s_query <= 0.)
      return x.front();
    if (s_query >= s.back())
      return x.back();
    // First point with arc length > s_query; the segment is [k-1, k].
    const auto         it = std::upper_bound(s.begin(), s.end(), s_query);
    const unsigned int k  = std::min<std::size_t>(it - s.begin(), x.size() - 1);
    const double       a  = (s_query - s[k - 1]) / (s[k] - s[k - 1]);
    return Point<3>((1. - a) * x[k - 1] + a * x[k]);
  }



  std::vector<Point<3>>
  Polyline::equidistant_points(const double       start,
                               const double       sub_length,
                               const unsigned int n_points) const
  {
    AssertThrow(n_points >= 2,
                ExcMessage(name + ": a piece needs at least two points; " +
                           std::to_string(n_points) + " requested."));
    AssertThrow(sub_length > 0.,
                ExcMessage(name +
                           ": the length of a piece must be positive (mm)."));
    const double L   = length();
    const double tol = std::max(1e-9, 1e-12 * L);
    AssertThrow(
      start >= -tol && start + sub_length <= L + tol,
      ExcMessage(
        name + ": the piece [" + std::to_string(start) + ", " +
        std::to_string(start + sub_length) +
        "] mm does not fit into the curve of " + "length " + std::to_string(L) +
        " mm (for C_T: check the landing position and the SG length)."));
    std::vector<Point<3>> p(n_points);
    for (unsigned int k = 0; k < n_points; ++k)
      p[k] = point_at(std::min(L, start + sub_length * k / (n_points - 1.)));
    return p;
  }



  Polyline::Projection
  Polyline::project(const Point<3> &X) const
  {
    Projection p;
    double     best = std::numeric_limits<double>::max();
    for (unsigned int k = 0; k + 1 < x.size(); ++k)
      {
        const Tensor<1, 3> d = x[k + 1] - x[k];
        const double a = std::clamp(((X - x[k]) * d) / d.norm_square(), 0., 1.);
        const Point<3> P  = x[k] + a * d;
        const double   r2 = (X - P).norm_square();
        if (r2 < best)
          {
            best       = r2;
            p.point    = P;
            p.segment  = k;
            p.fraction = a;
          }
      }
    p.distance = std::sqrt(best);
    p.arc_length =
      s[p.segment] + p.fraction * (s[p.segment + 1] - s[p.segment]);
    return p;
  }



  std::vector<CurveFrame>
  Polyline::frames(const Tensor<1, 3> &first_normal_hint) const
  {
    return rotation_minimising_frames(t,
                                      initial_frame(t[0], first_normal_hint));
  }
} // namespace evar
