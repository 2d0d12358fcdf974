#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/vessel_geometry.h>

#include <map>
#include <string>

namespace evar
{
  /**
   * Vessel import from files (METHOD section 1 bodies from imaging): a Gmsh
   * mesh (.msh, format 2 or 4, read by dealii::GridIn::read_msh) whose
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
    parse_parameters(ParameterHandler &prm, const std::string &base_directory = "");

    /** Read the files; the same on every rank. */
    VesselGeometry
    build() const;

    std::string                                   mesh_file, centreline_file, hounsfield_file;
    double                                        background_hounsfield = 40.;
    std::map<unsigned int, types::material_id>    body_map;
    std::map<unsigned int, types::boundary_id>    boundary_map;
    /** Landing zones as arc-length ranges on the centreline (invalid if not given). */
    CentrelineRegions                             regions;
  };
} // namespace evar
