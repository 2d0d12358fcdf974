#pragma once

#include <deal.II/base/parameter_handler.h>

#include <deal.II/grid/tria.h>

#include <modules/geometry/gmsh_import.h>
#include <modules/geometry/mesh_statistics.h>
#include <modules/geometry/stent_graft_mesh.h>
#include <modules/geometry/straight_tube_vessel.h>
#include <modules/geometry/surface_vessel.h>
#include <modules/geometry/synthetic_aaa.h>

namespace evar
{
  /**
   * All bodies of an EVAR model (METHOD section 1) before they go into one
   * triangulation: the vessel (synthetic or imported) with its centreline
   * and Hounsfield field, and the stent-graft with its control curve C_I.
   */
  struct ModelGeometry
  {
    bool               has_vessel = false, has_stent_graft = false;
    VesselGeometry     vessel;
    StentGraftGeometry stent_graft;
    /** Hounsfield threshold of calcified tissue (HU) used by the measurements.
     */
    double calc_threshold = 130.;

    /** The bodies appended into one coarse mesh (vessel first). */
    CoarseMesh
    coarse_mesh() const;

    /** Fill an empty serial or parallel::distributed triangulation with all
     * bodies. */
    void
    create_triangulation(Triangulation<3> &tria) const;

    /**
     * C_T (METHOD section 4): the vessel centreline from the proximal landing
     * position over the SG length, with as many points as C_I. Needs a
     * synthetic vessel (or regions.proximal_landing set) and an SG.
     */
    Centreline
    target_control_curve() const;

    /** Inputs of measure_mesh() for this model. */
    MeshMeasurementInput
    measurement_input() const;
  };

  /**
   * Reads the geometry parameters and builds a ModelGeometry:
   * "Vessel source" (synthetic | tube | gmsh | surfaces | none) and
   * "Stent-graft" (true | false) in the subsection "Geometry", plus the
   * subsections of SyntheticAAA, GmshImport, SurfaceVessel and
   * StentGraftMesh. For a synthetic vessel it
   * checks that the SG fits: not longer than the vessel from the proximal
   * landing position, and its outer diameter narrower than the sac lumen
   * (METHOD 5: the SG, oversized by D / D_Ao, does not touch the sac).
   */
  class ModelGeometryBuilder
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler  &prm,
                     const std::string &base_directory = "");

    ModelGeometry
    build() const;

    std::string        vessel_source    = "synthetic";
    bool               with_stent_graft = true;
    SyntheticAAA       synthetic;
    StraightTubeVessel tube;
    GmshImport         gmsh;
    SurfaceVessel      surfaces;
    StentGraftMesh     stent_graft;
    double             calc_threshold = 130.;
  };
} // namespace evar
