#include <deal.II/base/exceptions.h>

#include <modules/core/point_csv.h>

#include <morphing/control_curve.h>

#include <algorithm>
#include <cmath>

namespace evar
{
  ControlCurve::ControlCurve(std::vector<Point<3>> points)
    : curve_(std::move(points), "Control curve")
  {}



  ControlCurve
  ControlCurve::read_csv(const std::string &filename,
                         const unsigned int n_points)
  {
    const PointCsv csv = read_point_csv(filename, 0, 0);
    for (unsigned int i = 1; i < csv.points.size(); ++i)
      AssertThrow(csv.points[i].distance(csv.points[i - 1]) > 0.,
                  ExcMessage(csv_location(filename, csv.line_numbers[i]) +
                             ": point identical to the previous one; the "
                             "tangent is undefined there. Remove the "
                             "duplicate."));
    AssertThrow(csv.points.size() >= 2,
                ExcMessage("Control curve file '" + filename + "' holds " +
                           std::to_string(csv.points.size()) +
                           " point(s); a curve needs at least two."));
    return ControlCurve(csv.points).resample(n_points);
  }



  Point<3>
  ControlCurve::value(const double s) const
  {
    const double L   = length();
    const double tol = 1e-12 * std::max(1., L);
    AssertThrow(s >= -tol && s <= L + tol,
                ExcMessage("Arc length " + std::to_string(s) +
                           " mm outside the control curve [0, " +
                           std::to_string(L) + "] mm."));
    return curve_.point_at(s);
  }



  ControlCurve
  ControlCurve::resample(const unsigned int n_points) const
  {
    return sub_curve(0., length(), n_points);
  }



  ControlCurve
  ControlCurve::sub_curve(const double       start,
                          const double       sub_length,
                          const unsigned int n_points) const
  {
    return ControlCurve(curve_.equidistant_points(start, sub_length, n_points));
  }



  ControlCurve
  interpolate(const ControlCurve &initial,
              const ControlCurve &target,
              const double        s)
  {
    AssertThrow(initial.n_points() == target.n_points(),
                ExcMessage("Initial and target control curves need the same "
                           "number of points (correspondence by index, E10); "
                           "got " +
                           std::to_string(initial.n_points()) + " and " +
                           std::to_string(target.n_points()) + "."));
    std::vector<Point<3>> p(initial.n_points());
    for (unsigned int j = 0; j < p.size(); ++j)
      {
        p[j] = Point<3>((1. - s) * initial.point(j) + s * target.point(j));
        AssertThrow(j == 0 || p[j].distance(p[j - 1]) > 0.,
                    ExcMessage(
                      "Path interpolation (E10) at s = " + std::to_string(s) +
                      ": points " + std::to_string(j - 1) + " and " +
                      std::to_string(j) +
                      " coincide, the initial and target curves "
                      "run against each other there. Orient C_T so "
                      "that its tangents do not oppose those of "
                      "C_I."));
      }
    return ControlCurve(p);
  }
} // namespace evar
