#include <deal.II/base/exceptions.h>

#include <modules/geometry/coarse_mesh.h>

#include <set>

namespace evar
{
  namespace
  {
    double
    det3(const Tensor<1, 3> &a, const Tensor<1, 3> &b, const Tensor<1, 3> &c)
    {
      return a * cross_product_3d(b, c);
    }

    double
    normalised_det(const Tensor<1, 3> &a,
                   const Tensor<1, 3> &b,
                   const Tensor<1, 3> &c)
    {
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      if (la == 0. || lb == 0. || lc == 0.)
        return 0.;
      return det3(a, b, c) / (la * lb * lc);
    }

    /** Jacobian columns at the centre of a lexicographic hex. */
    std::array<Tensor<1, 3>, 3>
    centre_derivatives(const std::array<Point<3>, 8> &v)
    {
      std::array<Tensor<1, 3>, 3> d;
      d[0] =
        0.25 * ((v[1] - v[0]) + (v[3] - v[2]) + (v[5] - v[4]) + (v[7] - v[6]));
      d[1] =
        0.25 * ((v[2] - v[0]) + (v[3] - v[1]) + (v[6] - v[4]) + (v[7] - v[5]));
      d[2] =
        0.25 * ((v[4] - v[0]) + (v[5] - v[1]) + (v[6] - v[2]) + (v[7] - v[3]));
      return d;
    }
  } // namespace

  double
  scaled_jacobian(const std::array<Point<3>, 8> &v)
  {
    double result = 1.;
    // Corner c = (i,j,k) bits; its neighbours along the three local
    // directions, with the sign that keeps a right-handed triple.
    for (unsigned int c = 0; c < 8; ++c)
      {
        std::array<Tensor<1, 3>, 3> e;
        double                      sign = 1.;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const unsigned int n = c ^ (1u << d);
            e[d]                 = v[n] - v[c];
            if (c & (1u << d))
              sign = -sign;
          }
        result = std::min(result, sign * normalised_det(e[0], e[1], e[2]));
      }
    const auto d = centre_derivatives(v);
    return std::min(result, normalised_det(d[0], d[1], d[2]));
  }

  unsigned int
  CoarseMesh::add_vertex(const Point<3> &p)
  {
    vertices.push_back(p);
    return vertices.size() - 1;
  }

  unsigned int
  CoarseMesh::add_hex(const std::array<unsigned int, 8> &v,
                      const types::material_id           body)
  {
    std::array<Point<3>, 8> x;
    for (unsigned int i = 0; i < 8; ++i)
      x[i] = vertices[v[i]];
    const auto   d = centre_derivatives(x);
    CellData<3>  cell;
    const double det = det3(d[0], d[1], d[2]);
    for (unsigned int i = 0; i < 8; ++i)
      cell.vertices[i] = v[det >= 0 ? i : (i ^ 1u)];
    cell.material_id = body;
    cells.push_back(cell);
    return cells.size() - 1;
  }

  void
  CoarseMesh::add_boundary_face(const std::array<unsigned int, 4> &v,
                                const types::boundary_id           id)
  {
    CellData<2> face;
    for (unsigned int i = 0; i < 4; ++i)
      face.vertices[i] = v[i];
    face.boundary_id = id;
    boundary_faces.push_back(face);
  }

  void
  CoarseMesh::append(const CoarseMesh &other)
  {
    const unsigned int offset = vertices.size();
    vertices.insert(vertices.end(),
                    other.vertices.begin(),
                    other.vertices.end());
    for (CellData<3> c : other.cells)
      {
        for (auto &v : c.vertices)
          v += offset;
        cells.push_back(c);
      }
    for (CellData<2> f : other.boundary_faces)
      {
        for (auto &v : f.vertices)
          v += offset;
        boundary_faces.push_back(f);
      }
  }

  unsigned int
  CoarseMesh::n_vertices_of_body(const types::material_id body) const
  {
    std::vector<bool> used(vertices.size(), false);
    for (const auto &c : cells)
      if (c.material_id == body)
        for (const auto v : c.vertices)
          used[v] = true;
    return std::count(used.begin(), used.end(), true);
  }

  void
  fill_triangulation(const CoarseMesh &mesh, Triangulation<3> &tria)
  {
    AssertThrow(tria.n_cells() == 0,
                ExcMessage(
                  "fill_triangulation() needs an empty triangulation."));
    AssertThrow(!mesh.cells.empty(),
                ExcMessage("fill_triangulation(): the mesh has no cells."));
    SubCellData subcell;
    subcell.boundary_quads = mesh.boundary_faces;
    tria.create_triangulation(mesh.vertices, mesh.cells, subcell);
  }

  CoarseMesh
  coarse_mesh_from_triangulation(const Triangulation<3> &tria)
  {
    CoarseMesh                   mesh;
    std::vector<unsigned int>    new_index(tria.n_vertices(),
                                        numbers::invalid_unsigned_int);
    const std::vector<Point<3>> &vertices = tria.get_vertices();
    const auto                   index    = [&](const unsigned int v) {
      if (new_index[v] == numbers::invalid_unsigned_int)
        new_index[v] = mesh.add_vertex(vertices[v]);
      return new_index[v];
    };
    for (const auto &cell : tria.cell_iterators_on_level(0))
      {
        CellData<3> c;
        AssertThrow(
          cell->n_vertices() == 8,
          ExcMessage(
            "evar meshes are hexahedral; the input mesh has a cell with " +
            std::to_string(cell->n_vertices()) + " vertices."));
        for (unsigned int v = 0; v < 8; ++v)
          c.vertices[v] = index(cell->vertex_index(v));
        c.material_id = cell->material_id();
        mesh.cells.push_back(c);
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              std::array<unsigned int, 4> fv;
              for (unsigned int v = 0; v < 4; ++v)
                fv[v] = index(cell->face(f)->vertex_index(v));
              mesh.add_boundary_face(fv, cell->face(f)->boundary_id());
            }
      }
    return mesh;
  }
} // namespace evar
