#include <deal.II/base/exceptions.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <morphing/tube_mesh.h>

#include <cmath>
#include <limits>

namespace evar
{
  void
  make_tube_mesh(Triangulation<3>  &tria,
                 const double       length,
                 const double       inner_radius,
                 const double       outer_radius,
                 const unsigned int n_circumferential,
                 const unsigned int n_radial,
                 const unsigned int n_axial)
  {
    AssertThrow(length > 0. && inner_radius > 0. && outer_radius > inner_radius,
                ExcMessage("Tube mesh: need length > 0 and 0 < inner radius < "
                           "outer radius (mm)."));
    AssertThrow(n_circumferential >= 3 && n_radial >= 1 && n_axial >= 1,
                ExcMessage("Tube mesh: need >= 3 circumferential, >= 1 radial "
                           "and >= 1 axial cells."));
    const unsigned int nr = n_radial + 1, nc = n_circumferential;
    auto vertex_index = [&](unsigned int q, unsigned int c, unsigned int k) {
      return (k * nc + (c % nc)) * nr + q;
    };
    std::vector<Point<3>> vertices(nr * nc * (n_axial + 1));
    for (unsigned int k = 0; k <= n_axial; ++k)
      for (unsigned int c = 0; c < nc; ++c)
        for (unsigned int q = 0; q < nr; ++q)
          {
            const double r =
              inner_radius + (outer_radius - inner_radius) * q / n_radial;
            const double phi                = 2. * numbers::PI * c / nc;
            vertices[vertex_index(q, c, k)] = Point<3>(r * std::cos(phi),
                                                       r * std::sin(phi),
                                                       length * k / n_axial);
          }
    std::vector<CellData<3>> cells;
    for (unsigned int k = 0; k < n_axial; ++k)
      for (unsigned int c = 0; c < nc; ++c)
        for (unsigned int q = 0; q < n_radial; ++q)
          {
            CellData<3> cell;
            for (unsigned int v = 0; v < 8; ++v)
              cell.vertices[v] = vertex_index(q + (v & 1),
                                              c + ((v >> 1) & 1),
                                              k + ((v >> 2) & 1));
            cells.push_back(cell);
          }
    tria.create_triangulation(vertices, cells, SubCellData());
  }



  double
  min_corner_jacobian(const Triangulation<3>      &tria,
                      const std::vector<Point<3>> &vertices)
  {
    double result = std::numeric_limits<double>::infinity();
    for (const auto &cell : tria.active_cell_iterators())
      {
        Point<3> x[8];
        for (unsigned int v = 0; v < 8; ++v)
          x[v] = vertices[cell->vertex_index(v)];
        // Corner (i, j, k): edges along the three reference directions.
        for (unsigned int v = 0; v < 8; ++v)
          {
            const unsigned int i = v & 1, j = (v >> 1) & 1, k = (v >> 2) & 1;
            const Tensor<1, 3> e1 =
              x[1 | (j << 1) | (k << 2)] - x[0 | (j << 1) | (k << 2)];
            const Tensor<1, 3> e2 = x[i | 2 | (k << 2)] - x[i | 0 | (k << 2)];
            const Tensor<1, 3> e3 = x[i | (j << 1) | 4] - x[i | (j << 1) | 0];
            result = std::min(result, e1 * cross_product_3d(e2, e3));
          }
        // Centre: averaged edge vectors.
        Tensor<1, 3> e1, e2, e3;
        for (unsigned int a = 0; a < 2; ++a)
          for (unsigned int b = 0; b < 2; ++b)
            {
              e1 += 0.25 *
                    (x[1 | (a << 1) | (b << 2)] - x[0 | (a << 1) | (b << 2)]);
              e2 += 0.25 * (x[a | 2 | (b << 2)] - x[a | (b << 2)]);
              e3 += 0.25 * (x[a | (b << 1) | 4] - x[a | (b << 1)]);
            }
        result = std::min(result, e1 * cross_product_3d(e2, e3));
      }
    return result;
  }
} // namespace evar
