#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/vessel_geometry.h>

namespace evar
{
  /**
   * A straight vessel tube, the simplest vessel of the EVAR pipeline (tests,
   * shrink-fit checks, a short SG in a straight tube): along -z from z =
   * 'Inlet length' (inlet, s = 0) to z = -('Length' - 'Inlet length')
   * (outlet), so that the SG, built along -z from the origin, starts at the
   * arc length 'Inlet length' of its centreline. Wall only (body
   * BodyIds::wall), 'Wall layers' hexes through the constant 'Wall
   * thickness', 'Circumferential elements' around, hexes of about 'Axial
   * element size' along; the luminal nodes lie on the circle of 'Lumen
   * diameter'. Ids as the synthetic AAA: lumen, abluminal, inlet, outlet
   * (modules/core/geometry_ids.h). Regions: the whole tube after the inlet is
   * the proximal landing zone (C_T can start anywhere in it); no Hounsfield
   * spots (the background value everywhere). Subsection "Tube vessel".
   */
  class StraightTubeVessel
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm);

    VesselGeometry
    build() const;

    /** Luminal diameter (mm), D_Ao of the oversizing. */
    double
    lumen_diameter() const
    {
      return diameter;
    }

    /** Centreline length from the SG's proximal end (the origin) to the outlet
     * (mm). */
    double
    length_available_for_stent_graft() const
    {
      return length - inlet_length;
    }

  private:
    double diameter = 22.5, thickness = 1.5, length = 60., inlet_length = 10.,
           axial_size          = 2.5;
    double       hu_background = 40.;
    unsigned int n_circ = 32, wall_layers = 2;
  };
} // namespace evar
