#pragma once

#include <deal.II/base/point.h>

#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>

#include <array>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A coarse hexahedral mesh as plain data: vertices (mm), hex cells with
   * their body (material) id, and the boundary faces with their boundary id
   * (modules/geometry_ids.h). Every generator and importer produces one;
   * several are appended into one multi-body mesh and then handed to any
   * Triangulation<3> with fill_triangulation(). Because it is plain data
   * built deterministically, every MPI rank builds the same coarse mesh and
   * a parallel::distributed::Triangulation gets identical input everywhere
   * (METHOD section 1: one triangulation holds all bodies as disconnected
   * pieces).
   *
   * Cell vertices follow deal.II's lexicographic hex numbering; generators
   * call add_hex(), which makes the orientation right-handed.
   */
  struct CoarseMesh
  {
    std::vector<Point<3>>    vertices;
    std::vector<CellData<3>> cells;
    /** Boundary faces: four vertex indices each and the boundary id in
     * boundary_id. */
    std::vector<CellData<2>> boundary_faces;

    /** Add a vertex, return its index. */
    unsigned int
    add_vertex(const Point<3> &p);

    /**
     * Add a hex with vertices in deal.II lexicographic order; if its Jacobian
     * at the centre is negative, the cell is mirrored in its first local
     * direction so that every cell has positive orientation. Returns the
     * cell index.
     */
    unsigned int
    add_hex(const std::array<unsigned int, 8> &v,
            const types::material_id           body);

    /** Add a boundary quad (any vertex order around the face is accepted by
     * deal.II). */
    void
    add_boundary_face(const std::array<unsigned int, 4> &v,
                      const types::boundary_id           id);

    /** Append another mesh; its vertices are renumbered, no vertex is shared.
     */
    void
    append(const CoarseMesh &other);

    /** Number of distinct vertices used by cells of the given body. */
    unsigned int
    n_vertices_of_body(const types::material_id body) const;
  };

  /**
   * Fill @p tria (a serial Triangulation<3> or a
   * parallel::distributed::Triangulation<3>; it must be empty) with the
   * coarse mesh via create_triangulation(vertices, cells, SubCellData). No
   * manifolds are attached; the vertices are where the geometry is.
   */
  void
  fill_triangulation(const CoarseMesh &mesh, Triangulation<3> &tria);

  /**
   * Convert an existing coarse triangulation (e.g. read by GridIn) into a
   * CoarseMesh, keeping material ids and boundary ids of boundary faces.
   */
  CoarseMesh
  coarse_mesh_from_triangulation(const Triangulation<3> &tria);

  /**
   * Scaled Jacobian of a trilinear hex with the given vertices (lexicographic
   * order): the minimum over the eight corners and the centre of the
   * determinant of the three normalised edge (or centre-derivative) vectors.
   * 1 for a box, <= 0 for an inverted or degenerate hex (Verdict definition).
   */
  double
  scaled_jacobian(const std::array<Point<3>, 8> &v);
} // namespace evar
