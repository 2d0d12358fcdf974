#pragma once

#include <deal.II/base/point.h>

#include <deal.II/grid/tria.h>

#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A hexahedral mesh of a straight tube wall (a stent-graft-like body):
   * axis along +z from z = 0 to z = @p length, radii @p inner_radius <
   * @p outer_radius (mm), @p n_circumferential x @p n_radial x @p n_axial
   * cells. Axial vertex layers at z_k = k length / n_axial. Cells are
   * positively oriented (reference axes: radial, circumferential, axial).
   * Vertices are not on a manifold: the circumference is a polygon.
   */
  void
  make_tube_mesh(Triangulation<3>  &tria,
                 const double       length,
                 const double       inner_radius,
                 const double       outer_radius,
                 const unsigned int n_circumferential,
                 const unsigned int n_radial,
                 const unsigned int n_axial);

  /**
   * The smallest Jacobian determinant of the trilinear map of any hex cell
   * of @p tria evaluated at the cell's 8 corners and its centre, with the
   * vertices moved to @p vertices (indexed like tria.get_vertices()), mm^3.
   * Negative: an inverted (or self-penetrating) element. Scaled by the
   * cell's reference-edge lengths: det [e_1, e_2, e_3] of the edge vectors
   * at a corner.
   */
  double
  min_corner_jacobian(const Triangulation<3>      &tria,
                      const std::vector<Point<3>> &vertices);
} // namespace evar
