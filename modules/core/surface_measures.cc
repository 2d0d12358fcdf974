#include <deal.II/base/mpi.h>

#include <modules/core/solid_system.h>
#include <modules/core/surface_measures.h>

#include <cmath>

namespace evar
{
  Point<3>
  current_vertex(const SolidSystem<3>                      &system,
                 const DoFHandler<3>::active_cell_iterator &cell,
                 const unsigned int                         v)
  {
    Point<3> x = cell->vertex(v);
    for (unsigned int d = 0; d < 3; ++d)
      {
        const auto dof = cell->vertex_dof_index(v, d);
        x[d] += system.reference_shift[dof] + system.solution[dof];
      }
    return x;
  }

  std::array<Point<3>, 4>
  current_face_vertices(const SolidSystem<3>                      &system,
                        const DoFHandler<3>::active_cell_iterator &cell,
                        const unsigned int                         f)
  {
    const auto              face = cell->face(f);
    std::array<Point<3>, 4> x;
    for (unsigned int i = 0; i < 4; ++i)
      {
        x[i] = face->vertex(i);
        for (unsigned int d = 0; d < 3; ++d)
          {
            const auto dof = face->vertex_dof_index(i, d);
            x[i][d] += system.reference_shift[dof] + system.solution[dof];
          }
      }
    return x;
  }

  double
  bilinear_area(const std::array<Point<3>, 4> &x)
  {
    // x(xi, eta) = sum_i N_i x_i, vertices (0,0), (1,0), (0,1), (1,1).
    const double g[2] = {0.5 - 0.5 / std::sqrt(3.), 0.5 + 0.5 / std::sqrt(3.)};
    double       area = 0.;
    for (const double xi : g)
      for (const double eta : g)
        {
          const Tensor<1, 3> d_xi =
            (1. - eta) * (x[1] - x[0]) + eta * (x[3] - x[2]);
          const Tensor<1, 3> d_eta =
            (1. - xi) * (x[2] - x[0]) + xi * (x[3] - x[1]);
          area += 0.25 * cross_product_3d(d_xi, d_eta).norm();
        }
    return area;
  }

  double
  current_surface_area(const SolidSystem<3>               &system,
                       const std::set<types::boundary_id> &ids)
  {
    double area = 0.;
    for (const auto &cell : system.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              ids.count(cell->face(f)->boundary_id()))
            area += bilinear_area(current_face_vertices(system, cell, f));
    return Utilities::MPI::sum(area, system.mpi_communicator);
  }
} // namespace evar
