#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/vessel_geometry.h>

#include <map>
#include <string>

namespace evar
{
  /**
   * Vessel import from files (METHOD section 1 bodies from imaging): a Gmsh
   * mesh (.msh, format 2 or 4, read by read_gmsh_mesh()) whose
   * physical groups are mapped to evar body and boundary ids
   * (modules/geometry_ids.h) by parameter maps, a centreline CSV
   * (Centreline::read_csv) and a Hounsfield field CSV (CsvHounsfieldField),
   * or a constant background value when no field file is given. The mesh
   * must be hexahedral; units mm.
   *
   * Every 3D physical group must appear in "Body map" and every boundary face
   * must belong to a physical surface listed in "Boundary map"; otherwise
   * the import stops naming the tag. Missing files stop with the file name
   * and the parameter that named it. Optional landing zones (arc-length
   * ranges on the centreline) give C_T (ModelGeometry::target_control_curve)
   * and the landing-zone lumen diameters of the mesh statistics.
   */
  /**
   * The one reader of Gmsh meshes (the vessel import below and the mesh type
   * "gmsh" of MeshGenerator): reads the .msh file @p mesh_file (format 2 or
   * 4, dealii::GridIn::read_msh) into a CoarseMesh (hexahedra only) and maps
   * its physical groups to evar ids. A @p body_map must list every
   * physical volume tag, a @p boundary_map every physical surface tag, and
   * with a boundary map every boundary face must belong to a physical
   * surface (tag 0 is an error). Without a map (nullptr) the tags are kept
   * as the ids (untagged boundary faces get boundary id 0, as GridIn gives
   * them). Errors start with @p context and name the file and the tag; a
   * missing or unreadable file also names @p parameter, the parameter that
   * gave it.
   */
  CoarseMesh
  read_gmsh_mesh(const std::string                                &mesh_file,
                 const std::map<unsigned int, types::material_id> *body_map,
                 const std::map<unsigned int, types::boundary_id> *boundary_map,
                 const std::string                                &context,
                 const std::string                                &parameter);

  class GmshImport
  {
  public:
    /** Declare the subsection "Gmsh vessel". */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection "Gmsh vessel". Relative file names are taken
     * relative to @p base_directory (e.g. the directory of the parameter file).
     */
    void
    parse_parameters(ParameterHandler  &prm,
                     const std::string &base_directory = "");

    /** Read the files; the same on every rank. */
    VesselGeometry
    build() const;

    std::string mesh_file, centreline_file, hounsfield_file;
    double      background_hounsfield = 40.;
    std::map<unsigned int, types::material_id> body_map;
    std::map<unsigned int, types::boundary_id> boundary_map;
    /** Landing zones as arc-length ranges on the centreline (invalid if not
     * given). */
    CentrelineRegions regions;
  };
} // namespace evar
