#pragma once

#include <deal.II/base/tensor.h>

#include <modules/geometry/polyline.h>
#include <morphing/control_curve.h>

#include <vector>

namespace evar
{
  using namespace dealii;

  // CurveFrame, curve_tangents() (E6), initial_frame(), transport_frame()
  // (E7/E8) and rotation_minimising_frames() of a tangent list are those of
  // modules/geometry/polyline.h, shared with the centrelines.

  /**
   * Discrete rotation-minimising frames along @p curve (E6, E7): the frame at
   * point 0 is @p first (its tangent must be the tangent (E6) of the curve at
   * point 0, checked to 1e-10), the others follow by transport_frame() from
   * their predecessor (rotation_minimising_frames() of the curve's tangents).
   */
  std::vector<CurveFrame>
  rotation_minimising_frames(const ControlCurve &curve,
                             const CurveFrame   &first);

  /**
   * Discrete torsion of a frame field along a curve and its accumulation
   * (E14). Derivatives are taken with respect to the point index u = j,
   * consistently for the curve and the binormal: central differences
   * c'^j = (x^{j+1} - x^{j-1})/2, b'^j = (b^{j+1} - b^{j-1})/2, and the
   * one-sided differences x^1 - x^0, b^1 - b^0 (and likewise at the last
   * point) at the ends. The torsion with respect to arc length is then
   * tau^j = -n^j . b'^j / |c'^j| (1/mm), and
   * T = sum_j |tau^j| |c'^j| = sum_j |n^j . b'^j| (dimensionless: the
   * accumulated rotation of the frame about the tangent, rad).
   * For exact rotation-minimising frames tau = 0; for the discrete frames of
   * (E7) n^j . b^{j-1} = 0 by construction, so tau^j measures the twist
   * between the frames j and j+1, O(h^2) per point where the curve bends and
   * zero on straight parts, hence T = O(h).
   */
  struct DiscreteTorsion
  {
    std::vector<double> tau;
    double              accumulated = 0.;
  };

  DiscreteTorsion
  discrete_torsion(const ControlCurve            &curve,
                   const std::vector<CurveFrame> &frames);

  /**
   * Discrete curvature radii (E11), mm: r_kappa^j = 2 ds^j / |t^{j+1} -
   * t^{j-1}|, ds^j the mean of the two edge lengths adjacent to j, t from
   * (E6). The end points, where t^{j-1} or t^{j+1} does not exist, take the
   * value of their neighbour. Straight parts give +infinity.
   */
  std::vector<double>
  curvature_radii(const std::vector<Point<3>> &points);
} // namespace evar
