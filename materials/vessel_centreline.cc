#include <deal.II/base/exceptions.h>

#include <materials/vessel_centreline.h>
#include <modules/core/point_csv.h>

#include <algorithm>
#include <limits>

namespace evar
{
  VesselCentreline::VesselCentreline(std::vector<Point<3>> points_in,
                                     std::vector<double>   diameters_in)
    : curve(std::move(points_in), "Vessel centreline")
    , diameters(std::move(diameters_in))
  {
    const unsigned int n = curve.n_points();
    AssertThrow(diameters.empty() || diameters.size() == n,
                ExcMessage(
                  "Vessel centreline: " + std::to_string(diameters.size()) +
                  " diameters for " + std::to_string(n) + " points."));
    for (const double d : diameters)
      AssertThrow(d > 0.,
                  ExcMessage(
                    "Vessel centreline: every diameter must be > 0 mm."));
  }

  VesselCentreline
  VesselCentreline::read_csv(const std::string &filename)
  {
    const PointCsv      csv = read_point_csv(filename, 0, 1);
    std::vector<double> d;
    if (!csv.values[0].empty())
      for (const auto &v : csv.values)
        d.push_back(v[0]);
    return VesselCentreline(csv.points, d);
  }

  VesselCentreline::Frame
  VesselCentreline::frame(const Point<3> &X) const
  {
    const Polyline::Projection p = curve.project(X);
    Frame                      f;
    f.nearest_point      = p.point;
    f.segment            = p.segment;
    f.s                  = p.fraction;
    f.distance           = p.distance;
    const Tensor<1, 3> t = (1. - f.s) * curve.tangent(f.segment) +
                           f.s * curve.tangent(f.segment + 1);
    AssertThrow(t.norm() > 1e-12,
                ExcMessage("Vessel centreline: tangent undefined on segment " +
                           std::to_string(f.segment) +
                           " (the curve reverses direction)."));
    f.tangent              = t / t.norm();
    const Tensor<1, 3> r   = X - f.nearest_point;
    const Tensor<1, 3> r_p = r - (r * f.tangent) * f.tangent;
    const double       scale =
      std::max(1., curve.points().front().distance(curve.points().back()));
    AssertThrow(
      r_p.norm() > 1e-10 * scale,
      ExcMessage(
        "Point (" + std::to_string(X[0]) + ", " + std::to_string(X[1]) + ", " +
        std::to_string(X[2]) +
        ") lies on the vessel centreline: no radial direction, so no fibre "
        "directions. Material points must lie in the vessel wall or ILT."));
    f.radial          = r_p / r_p.norm();
    f.circumferential = cross_product_3d(f.tangent, f.radial);
    return f;
  }

  double
  VesselCentreline::diameter(const Frame &f) const
  {
    AssertThrow(
      has_diameters(),
      ExcMessage(
        "This vessel centreline has no per-point diameters (a 4th CSV column)."));
    return (1. - f.s) * diameters[f.segment] + f.s * diameters[f.segment + 1];
  }

  double
  VesselCentreline::mean_proximal_diameter(const double length) const
  {
    AssertThrow(
      has_diameters(),
      ExcMessage(
        "This vessel centreline has no per-point diameters (a 4th CSV column)."));
    AssertThrow(length > 0.,
                ExcMessage("Proximal length for d_AA must be > 0 mm."));
    // Trapezoidal mean of the piecewise-linear diameter over arc length [0,
    // length].
    double      integral = 0., s = 0.;
    const auto &points = curve.points();
    for (unsigned int k = 0; k + 1 < points.size() && s < length; ++k)
      {
        const double h   = points[k].distance(points[k + 1]);
        const double use = std::min(h, length - s);
        const double d_end =
          diameters[k] + (diameters[k + 1] - diameters[k]) * use / h;
        integral += 0.5 * (diameters[k] + d_end) * use;
        s += use;
      }
    return integral / s;
  }
} // namespace evar
