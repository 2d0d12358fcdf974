#pragma once

#include <deal.II/base/function.h>

#include <modules/geometry/centreline.h>
#include <modules/geometry/coarse_mesh.h>

#include <memory>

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
  };
} // namespace evar
