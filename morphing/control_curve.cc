#include <deal.II/base/exceptions.h>
#include <deal.II/base/symmetric_tensor.h>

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

  namespace
  {
    /** Rotation by @p angle about the unit @p axis (Rodrigues). */
    Tensor<2, 3>
    rotation(const Tensor<1, 3> &axis, const double angle)
    {
      Tensor<2, 3> K;
      K[0][1] = -axis[2], K[0][2] = axis[1];
      K[1][0] = axis[2], K[1][2] = -axis[0];
      K[2][0] = -axis[1], K[2][1] = axis[0];
      Tensor<2, 3> R = unit_symmetric_tensor<3>();
      R += std::sin(angle) * K + (1. - std::cos(angle)) * (K * K);
      return R;
    }
  } // namespace

  ControlCurve
  curvature_scaled(const ControlCurve        &curve,
                   const std::vector<double> &factors)
  {
    const auto        &p = curve.points();
    const unsigned int n = p.size();
    AssertThrow(factors.size() == n,
                ExcMessage(
                  "curvature_scaled: one factor per curve point needed."));
    std::vector<Point<3>> q(n);
    q[0] = p[0];
    if (n > 1)
      q[1] = p[1];
    // M maps segment j-1 of the old curve onto segment j-1 of the new one.
    Tensor<2, 3> M = unit_symmetric_tensor<3>();
    for (unsigned int j = 1; j + 1 < n; ++j)
      {
        const Tensor<1, 3> a    = (p[j] - p[j - 1]) / p[j].distance(p[j - 1]);
        const Tensor<1, 3> b    = (p[j + 1] - p[j]) / p[j + 1].distance(p[j]);
        Tensor<1, 3>       axis = cross_product_3d(a, b);
        const double       s    = axis.norm();
        const double       phi  = std::atan2(s, a * b);
        Tensor<2, 3>       turn = unit_symmetric_tensor<3>(),
                     new_turn   = unit_symmetric_tensor<3>();
        if (s > 1e-14)
          {
            axis /= s;
            turn     = rotation(axis, phi);
            new_turn = rotation(M * axis, factors[j] * phi);
          }
        M        = new_turn * M * transpose(turn);
        q[j + 1] = q[j] + p[j + 1].distance(p[j]) * (M * b);
      }
    return ControlCurve(q);
  }
} // namespace evar
