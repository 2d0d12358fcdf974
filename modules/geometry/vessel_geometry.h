#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/centreline.h>
#include <modules/geometry/coarse_mesh.h>

#include <memory>
#include <string>
#include <vector>

namespace evar
{
  /**
   * Arc-length ranges (mm, along the vessel centreline from its first
   * point) of the named regions of a vessel, used to place C_T (METHOD
   * section 4) and to measure the geometry. A range with begin > end is
   * unknown (e.g. for an imported vessel without region parameters).
   */
  struct CentrelineRegions
  {
    struct Range
    {
      double begin = 1., end = 0.;
      bool
      valid() const
      {
        return begin <= end;
      }
      bool
      contains(const double s) const
      {
        return s >= begin && s <= end;
      }
    };
    /** Straight proximal segment (inlet and neck), defines the neck axis. */
    Range neck_straight;
    /** Straight sac segment between the two bends, defines the sac axis. */
    Range sac_straight;
    /** Straight distal (iliac) segment, defines the iliac axis. */
    Range iliac_straight;
    /** Proximal and distal landing zones of the SG. */
    Range proximal_landing, distal_landing;

    /**
     * Declare 'Proximal landing zone' and 'Distal landing zone' (each empty
     * or 'begin, end' in mm along the centreline) in the current subsection
     * of an imported vessel (Gmsh vessel, Surface vessel).
     */
    static void
    declare_landing_zones(dealii::ParameterHandler &prm);

    /** Read them; @p context names the subsection in messages. */
    void
    parse_landing_zones(const dealii::ParameterHandler &prm,
                        const std::string              &context);
  };

  /**
   * A vessel body (wall and ILT cells, METHOD section 1) ready to be put in
   * a triangulation, with what the solver needs besides the mesh: the
   * centreline (C_T is cut from it, section 4) and the Hounsfield field h(x)
   * that the calcification law (E21) reads.
   */
  struct VesselGeometry
  {
    CoarseMesh                         mesh;
    Centreline                         centreline;
    std::shared_ptr<const Function<3>> hounsfield;
    CentrelineRegions                  regions;
    /**
     * D_Ao, the healthy luminal diameter the oversizing D / D_Ao is measured
     * against (METHOD 5: 22.5 mm for the synthetic AAA), mm; 0 if unknown.
     */
    double reference_diameter = 0.;
    /**
     * Outer (abluminal) vessel diameter at each centreline point, mm: the
     * local vessel diameter d of the diameter blend (E19). Empty if the
     * model does not know it (an imported vessel).
     */
    std::vector<double> outer_diameters;
    /**
     * Relative depth in the ILT (E20) at a reference point: 0 on the luminal
     * and 1 on the abluminal ILT surface, measured along the mesh's radial
     * rays of the cross-section; 0 where the section has no ILT. Null if
     * the model does not know it.
     */
    std::shared_ptr<const Function<3>> ilt_relative_depth;
  };
} // namespace evar
