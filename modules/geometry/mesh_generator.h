#pragma once

#include <deal.II/base/parameter_handler.h>

#include <deal.II/grid/tria.h>

#include <modules/geometry/model_geometry.h>

#include <memory>
#include <string>

namespace evar
{
  using namespace dealii;

  /**
   * Built-in meshes for verification cases and the Gmsh reader. Every rank
   * builds the same coarse mesh (deterministic), so the same code fills a
   * serial or a parallel::distributed triangulation.
   *
   * - "quarter cylinder": a quarter of a thick-walled tube, x,y >= 0, along z.
   *   Boundary ids: 0 inner (lumen), 1 outer, 2 plane x = 0, 3 plane y = 0,
   *   4 end z = 0, 5 end z = length. Vertices lie exactly on the circles.
   * - "block": [0,lx] x [0,ly] x [0,lz], ids 0/1 x = 0/lx, 2/3 y, 4/5 z.
   * - "gmsh": a hexahedral .msh file read by read_gmsh_mesh()
   *   (modules/geometry/gmsh_import.h, the one Gmsh path); physical volume
   *   tags become material (body) ids, physical surface tags boundary ids.
   * - "EVAR model": the vessel and stent-graft bodies of ModelGeometryBuilder
   *   (subsections Geometry, Synthetic AAA, Gmsh vessel, Stent-graft; ids in
   *   modules/geometry_ids.h).
   * All cells get material id 'Material id' except for Gmsh meshes.
   */
  class MeshGenerator
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    /** @p input_directory: the parameter file's directory, against which
     * the relative file names of the EVAR model's inputs are resolved (empty:
     * the current directory). */
    void
    parse_parameters(ParameterHandler  &prm,
                     const std::string &input_directory = "");

    void
    create(Triangulation<3> &tria) const;

    /** A quarter cylinder as described above. */
    static void
    quarter_cylinder(Triangulation<3>        &tria,
                     const double             inner_radius,
                     const double             outer_radius,
                     const double             length,
                     const unsigned int       n_radial,
                     const unsigned int       n_circumferential,
                     const unsigned int       n_axial,
                     const types::material_id material_id = 0);

    /** The EVAR model geometry (Type = EVAR model), else null. */
    std::shared_ptr<const ModelGeometry>
    model_geometry() const
    {
      return geometry;
    }

  private:
    /**
     * Refuses (naming @p origin, the parameters that set the size) a mesh of
     * @p coarse_cells cells, times 8^'Global refinements', whose memory would
     * exceed this machine's, before anything is allocated.
     */
    void
    check_memory(ParameterHandler  &prm,
                 const double       coarse_cells,
                 const std::string &origin) const;

    /** Hexes of the EVAR model the parameters ask for (0: a Gmsh vessel only).
     */
    static double
    model_coarse_cells(ParameterHandler &prm, std::string &origin);

    std::shared_ptr<const ModelGeometry> geometry;
    /** The mesh read at parse time (Type = gmsh), else null. */
    std::shared_ptr<const CoarseMesh> gmsh_mesh;
    std::string                       type;
    double       inner_radius = 1., outer_radius = 2., length = 1.;
    unsigned int n_radial = 4, n_circumferential = 8, n_axial = 1;
    double       lx = 1., ly = 1., lz = 1.;
    unsigned int nx = 2, ny = 2, nz = 2;
    std::string  file_name;
    unsigned int material_id        = 0;
    unsigned int global_refinements = 0;
  };
} // namespace evar
