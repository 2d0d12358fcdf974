#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <deal.II/dofs/dof_handler.h>

#include <array>
#include <set>

namespace evar
{
  using namespace dealii;

  template <int dim>
  class SolidSystem;

  /**
   * Current position x = X_mesh + shift + u of vertex @p v of @p cell (mm),
   * from the ghosted vectors (cell locally owned or ghost).
   */
  Point<3>
  current_vertex(const SolidSystem<3>                      &system,
                 const DoFHandler<3>::active_cell_iterator &cell,
                 const unsigned int                         v);

  /** The four current vertex positions of face @p f of @p cell, in deal.II's face vertex order. */
  std::array<Point<3>, 4>
  current_face_vertices(const SolidSystem<3>                      &system,
                        const DoFHandler<3>::active_cell_iterator &cell,
                        const unsigned int                         f);

  /** Area (mm^2) of the bilinear quadrilateral through @p x (face vertex order), 2x2 Gauss. */
  double
  bilinear_area(const std::array<Point<3>, 4> &x);

  /**
   * Area (mm^2) in the current configuration of the boundary faces with ids
   * @p ids, each face the bilinear patch of its current vertices (exact for
   * Q1), summed over the locally owned cells of all ranks. Collective.
   */
  double
  current_surface_area(const SolidSystem<3>               &system,
                       const std::set<types::boundary_id> &ids);
} // namespace evar
