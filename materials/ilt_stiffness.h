#pragma once

#include <deal.II/base/exceptions.h>

#include <string>

namespace evar
{
  using namespace dealii;

  /**
   * c_ILT of (E20) at relative ILT depth @p depth (0 luminal, 0.5 medial,
   * 1 abluminal surface): piecewise linear through (0, c_lum), (0.5, c_med),
   * (1, c_abl), MPa. Continuous; as METHOD specifies a piecewise-linear
   * profile the slope changes at depth 0.5 (no C1 continuity there).
   * Depths outside [0, 1] by more than 1e-6 (rounding in the field
   * computation) are an input error.
   */
  inline double
  ilt_stiffness(const double depth,
                const double c_lum,
                const double c_med,
                const double c_abl)
  {
    AssertThrow(
      depth >= -1e-6 && depth <= 1. + 1e-6,
      ExcMessage(
        "ILT relative depth " + std::to_string(depth) +
        " outside [0, 1] (0 luminal, 1 abluminal ILT surface): check the "
        "ILT depth field."));
    if (depth <= 0.5)
      return c_lum + (c_med - c_lum) * (depth < 0. ? 0. : depth) / 0.5;
    return c_med + (c_abl - c_med) * ((depth > 1. ? 1. : depth) - 0.5) / 0.5;
  }
} // namespace evar
