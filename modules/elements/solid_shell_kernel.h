#pragma once

#include <deal.II/base/point.h>

#include <array>

namespace evar
{
  using namespace dealii;

  /**
   * Thickness direction of a hexahedron for the solid-shell kernel: the
   * unit-cell axis d (0, 1, 2) whose four edges (vertex v to v + 2^d, deal.II
   * vertex numbering) have the shortest mean length in @p vertices.
   * Throws (AssertThrow, in every build) if the shortest mean edge length is
   * not clearly shorter than the second shortest, i.e. their ratio exceeds
   * @p max_ratio: such a cell is not thin and has no shell direction. The
   * message names the cell centre.
   */
  unsigned int
  solid_shell_thickness_axis(const std::array<Point<3>, 8> &vertices,
                             const double                   max_ratio = 0.7);

  /** The ratio shortest / second-shortest mean edge length of the axes (no
   * throw). */
  double
  solid_shell_thickness_ratio(const std::array<Point<3>, 8> &vertices);
} // namespace evar
