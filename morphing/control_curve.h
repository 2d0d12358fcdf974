#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <modules/geometry/polyline.h>

#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A control curve of the morphing (METHOD section 2): a polyline with
   * n_C points x_C^j, j = 0..n_C-1 (0-based here; METHOD counts 1..n_C).
   * Coordinates in mm. Consecutive points must differ (the tangent (E6) is
   * undefined otherwise); the constructor checks it.
   *
   * The arc-length parameter s_j is the cumulative length of the polyline up
   * to point j, s_0 = 0, s_{n_C-1} = length(). Points, arc lengths,
   * tangents and interpolation are those of Polyline
   * (modules/geometry/polyline.h), shared with the centrelines.
   */
  class ControlCurve
  {
  public:
    ControlCurve() = default;

    /**
     * A curve through @p points (at least two, no two identical consecutive
     * points, no fold x^{j+1} = x^{j-1}; an error names the offending index).
     */
    explicit ControlCurve(std::vector<Point<3>> points);

    /**
     * Read the points of a curve from a CSV file (read_point_csv(),
     * modules/core/point_csv.h: one point per line, three numbers x, y, z in
     * mm separated by commas, semicolons or white space; empty lines and
     * lines starting with '#' ignored; one header line of non-numeric text
     * allowed as the first line) with any spacing and resample it to
     * @p n_points points equally spaced in arc length. Errors name the file
     * and the line.
     */
    static ControlCurve
    read_csv(const std::string &filename, const unsigned int n_points);

    /** Number of points n_C. */
    unsigned int
    n_points() const
    {
      return curve_.n_points();
    }

    /** The point x_C^j, mm. */
    const Point<3> &
    point(const unsigned int j) const
    {
      return curve_.point(j);
    }

    /** All points x_C^j, mm. */
    const std::vector<Point<3>> &
    points() const
    {
      return curve_.points();
    }

    /** Length of the polyline, mm. */
    double
    length() const
    {
      return curve_.length();
    }

    /** Arc-length parameter s_j of point j, mm. */
    double
    arc_length(const unsigned int j) const
    {
      return curve_.arc_length(j);
    }

    /** All arc-length parameters s_j, mm. */
    const std::vector<double> &
    arc_lengths() const
    {
      return curve_.arc_lengths();
    }

    /** The unit tangents t^j (E6) at all points. */
    const std::vector<Tensor<1, 3>> &
    tangents() const
    {
      return curve_.tangents();
    }

    /**
     * The point at arc length @p s in [0, length()] on the polyline (linear
     * between points), mm.
     */
    Point<3>
    value(const double s) const;

    /**
     * This curve resampled to @p n_points points equally spaced in the arc
     * length of this polyline (the new points lie on this polyline).
     */
    ControlCurve
    resample(const unsigned int n_points) const;

    /**
     * The part of this curve of arc length @p length starting at arc length
     * @p start (both mm), resampled to @p n_points points equally spaced in
     * arc length. Used to cut C_T, the vessel centreline over the SG's
     * landing span, from a centreline (METHOD section 4).
     */
    ControlCurve
    sub_curve(const double       start,
              const double       length,
              const unsigned int n_points) const;

  private:
    Polyline curve_;
  };

  /**
   * Linear path interpolation of the curve points (E10):
   * x_C^j(s) = (1 - s) x_{C,I}^j + s x_{C,T}^j, s in [0, 1] the normalised
   * curve parameter s = (t - t_I)/(t_T - t_I). Both curves must have the same
   * number of points (correspondence by index).
   */
  ControlCurve
  interpolate(const ControlCurve &initial,
              const ControlCurve &target,
              const double        s);

  /**
   * @p curve with its curvature scaled point by point: the same first point
   * and first segment, the same segment lengths (so the same arc lengths),
   * and at every inner point j the turn from segment j-1 to segment j by
   * @p factors[j] times the angle of @p curve, about the turning axis of
   * @p curve carried along by the rotation that maps the old segments onto
   * the new ones (a planar curve stays planar, in its plane; a factor 1
   * everywhere returns @p curve). The discrete curvature 2 sin(phi/2)/ds
   * scales by the factor to first order in the turning angle phi.
   * @p factors has one entry per point (the end entries are not used).
   */
  ControlCurve
  curvature_scaled(const ControlCurve        &curve,
                   const std::vector<double> &factors);
} // namespace evar
