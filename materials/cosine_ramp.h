#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <cmath>

namespace evar
{
  using namespace dealii;

  /**
   * The smooth step of METHOD (E19) and (E21):
   * 0 for x < x0, (1 - cos(pi (x - x0)/(x1 - x0)))/2 for x0 <= x <= x1, 1 for
   * x > x1. Continuous with a continuous first derivative (zero at both
   * thresholds). Requires x0 < x1.
   */
  inline double
  cosine_ramp(const double x, const double x0, const double x1)
  {
    Assert(x0 < x1, ExcMessage("cosine_ramp needs x0 < x1."));
    if (x <= x0)
      return 0.;
    if (x >= x1)
      return 1.;
    return 0.5 * (1. - std::cos(numbers::PI * (x - x0) / (x1 - x0)));
  }

  /** d cosine_ramp/dx. */
  inline double
  cosine_ramp_derivative(const double x, const double x0, const double x1)
  {
    if (x <= x0 || x >= x1)
      return 0.;
    return 0.5 * numbers::PI / (x1 - x0) *
           std::sin(numbers::PI * (x - x0) / (x1 - x0));
  }

  /**
   * The blend weight lambda(d) of (E19) between healthy (lambda = 0) and
   * aneurysmatic (lambda = 1) wall for the local vessel diameter @p d (mm):
   * cosine_ramp(d, 1.2 d_AA, 1.5 d_AA), @p d_AA (mm) the mean diameter of the
   * most proximal, healthy region. The factors 1.2 and 1.5 are METHOD's
   * d0 = 1.2 d_AA and d1 = 1.5 d_AA.
   */
  inline double
  diameter_blend_weight(const double d,
                        const double d_AA,
                        const double d0_factor = 1.2,
                        const double d1_factor = 1.5)
  {
    AssertThrow(
      d_AA > 0.,
      ExcMessage(
        "Blend weight (E19): the healthy diameter d_AA must be > 0 mm."));
    return cosine_ramp(d, d0_factor * d_AA, d1_factor * d_AA);
  }
} // namespace evar
