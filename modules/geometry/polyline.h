#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * An orthonormal frame (t, n, b) at a point of a polyline: unit tangent t,
   * normal n and binormal b = t x n (right-handed). In a rotation-minimising
   * frame n and b are not the Frenet normal and binormal; they do not rotate
   * about t along the curve.
   */
  struct CurveFrame
  {
    Tensor<1, 3> tangent;
    Tensor<1, 3> normal;
    Tensor<1, 3> binormal;
  };

  /**
   * Unit tangents of a polyline (METHOD (E6)): t^j = (x^{j+1} - x^{j-1}) /
   * |x^{j+1} - x^{j-1}|, one-sided (the edge direction) at the two ends.
   * Throws if x^{j+1} = x^{j-1} (the curve folds back on itself); the
   * message starts with @p name.
   */
  std::vector<Tensor<1, 3>>
  curve_tangents(const std::vector<Point<3>> &points,
                 const std::string           &name = "Polyline");

  /**
   * A freely chosen orthonormal frame with tangent @p tangent (the frame at
   * the first point, E7): the normal is @p normal_hint with its tangential
   * part removed, normalised. If the hint is (nearly) parallel to the
   * tangent (its normal part below 1e-6 of its length) or zero, the
   * coordinate axis least aligned with the tangent is used instead (ties:
   * lowest axis index), so the result is always well defined.
   */
  CurveFrame
  initial_frame(const Tensor<1, 3> &tangent, const Tensor<1, 3> &normal_hint);

  /**
   * One step of the discrete rotation-minimising transport (Bloomenthal,
   * E7/E8): given the frame @p previous and the new unit tangent @p tangent,
   * n = (b_prev x t)/|b_prev x t|, b = (t x n)/|t x n|.
   * If b_prev is (nearly) parallel to t (|b_prev x t| < 1e-8; only when the
   * tangent turns by about 90 degrees in one step) the projection is
   * undefined and the previous frame is instead rotated by the minimal
   * rotation taking t_prev to t (also rotation-minimising).
   */
  CurveFrame
  transport_frame(const CurveFrame &previous, const Tensor<1, 3> &tangent);

  /**
   * Discrete rotation-minimising frames (E7) along a polyline with unit
   * tangents @p tangents (E6): the frame at point 0 is @p first (its tangent
   * must be tangents[0], checked to 1e-10), the others follow by
   * transport_frame() from their predecessor.
   */
  std::vector<CurveFrame>
  rotation_minimising_frames(const std::vector<Tensor<1, 3>> &tangents,
                             const CurveFrame                &first);

  /**
   * A polyline of points x^j (mm, j = 0..n-1) with its arc lengths
   * s^j (s^0 = 0) and unit tangents (E6). The one implementation of these
   * for the vessel and stent-graft centrelines (Centreline), the morphing
   * control curves (ControlCurve) and the material-field centreline
   * (VesselCentreline); the rotation-minimising frames (E7) follow from
   * frames().
   */
  class Polyline
  {
  public:
    Polyline() = default;

    /**
     * At least two points; consecutive points must differ by more than
     * 1e-12 of the total length and the tangents (E6) must exist. Error
     * messages start with @p name and give the point indices.
     */
    explicit Polyline(std::vector<Point<3>> points,
                      const std::string    &name = "Polyline");

    unsigned int
    n_points() const
    {
      return x.size();
    }

    const std::vector<Point<3>> &
    points() const
    {
      return x;
    }

    const Point<3> &
    point(const unsigned int j) const
    {
      return x[j];
    }

    /** Arc length s^j (mm) of point j from the first point. */
    double
    arc_length(const unsigned int j) const
    {
      return s[j];
    }

    const std::vector<double> &
    arc_lengths() const
    {
      return s;
    }

    /** Total length, mm (0 for an empty polyline). */
    double
    length() const
    {
      return s.empty() ? 0. : s.back();
    }

    /** Unit tangent t^j (E6). */
    const Tensor<1, 3> &
    tangent(const unsigned int j) const
    {
      return t[j];
    }

    const std::vector<Tensor<1, 3>> &
    tangents() const
    {
      return t;
    }

    /**
     * The point at arc length @p s_query (mm), linear between points:
     * (1 - a) x^{k-1} + a x^k, clamped to the end points outside [0, length()].
     */
    Point<3>
    point_at(const double s_query) const;

    /**
     * @p n_points (>= 2) points equidistant in arc length on this polyline,
     * from arc length @p start over @p sub_length (> 0) mm. Throws, naming
     * the range and the length, if the range leaves the polyline by more than
     * 1e-9 max(1, length()) mm.
     */
    std::vector<Point<3>>
    equidistant_points(const double       start,
                       const double       sub_length,
                       const unsigned int n_points) const;

    /** The nearest point on the polyline to a point X, see project(). */
    struct Projection
    {
      Point<3>     point; ///< the nearest point P on the polyline
      unsigned int segment =
        0;                    ///< P lies on the segment [segment, segment + 1]
      double fraction   = 0.; ///< P = x^k + fraction (x^{k+1} - x^k), in [0, 1]
      double distance   = 0.; ///< |X - P|, mm
      double arc_length = 0.; ///< arc length of P, mm
    };

    /**
     * The nearest point on the polyline to @p X (the first segment wins a
     * tie), by a search over all segments.
     */
    Projection
    project(const Point<3> &X) const;

    /**
     * Rotation-minimising frames (E7) at all points; the first frame is
     * initial_frame(tangent(0), @p first_normal_hint).
     */
    std::vector<CurveFrame>
    frames(const Tensor<1, 3> &first_normal_hint) const;

  private:
    std::string               name;
    std::vector<Point<3>>     x;
    std::vector<double>       s;
    std::vector<Tensor<1, 3>> t;
  };
} // namespace evar
