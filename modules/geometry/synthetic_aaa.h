#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/hounsfield_field.h>
#include <modules/geometry/ring_mesh.h>
#include <modules/geometry/vessel_geometry.h>

namespace evar
{
  /**
   * Synthetic AAA of the METHOD reference case (section 5), all lengths in
   * mm, angles in degrees, Hounsfield values in HU.
   *
   * Centreline (planar, in the x-z plane, flow towards -z): a straight
   * inlet and proximal landing zone along -z; the proximal landing zone
   * starts at the origin, so the straight SG built along -z from the
   * origin (StentGraftMesh) starts exactly at the proximal landing position;
   * then the sac (centreline length "Sac length"): a circular neck bend of
   * "Neck angle" over "Neck bend length", a straight sac axis, a circular
   * bend back by "Iliac angle" over "Iliac bend length"; then the straight
   * distal landing zone and outlet. With the defaults the sac spans
   * 102.5 - 20 - 20 = 62.5 mm, so the 102.5 mm SG lands on 20 mm of healthy
   * neck proximally and distally.
   *
   * Cross-sections are built in the plane normal to the discrete centreline
   * tangent (E6) at every ring, in the rotation-minimising frame (E7),
   * n = +y. Along s, a C1 blend beta(s) in [0,1] (cosine ramps over
   * "Proximal transition length" and "Distal transition length") widens the
   * wall from the lumen diameter to the maximum outer diameter. The neck
   * bend lies on the proximal widening (the default lengths coincide, which
   * keeps the cells on the inner side of the bend well shaped) and the
   * iliac bend at the end of the distal one. The wall has constant
   * thickness measured normal to its luminal surface: the wall nodes lie on
   * the discrete normal nu of the luminal wall surface (central differences
   * of the luminal wall nodes) at distances t l / (wall layers), so wall
   * cells are orthogonal to the luminal surface even where it is inclined
   * against the cross-section; only where the wall is parallel to the axis
   * (sac plateau, neck, iliac part) do abluminal nodes lie in the ring plane.
   * The ILT is eccentric:
   * its abluminal side is the (offset) wall inner circle, its luminal side a
   * circle centred on the centreline, so the lumen centreline is the vessel
   * centreline; thickness "Maximum ILT thickness" on the +n side, the
   * value implied by "Sac lumen diameter" on the -n side.
   *
   * ILT ends (the meshing decision): the structured O-grid has ILT layers
   * only on rings where beta >= "ILT onset"; there the ILT thickness blends
   * from "ILT end thickness" (> 0) to its sac value. So no ILT cell is ever
   * degenerate; the price is a small annular step of "ILT end thickness" in
   * the lumen surface at the two ILT end rings, which lie where the lumen is
   * already wider than the SG (no SG contact there). Wall and ILT share the
   * interface nodes (conforming).
   *
   * Calcification (E21): "Number of calcification spots" spheres with
   * centres drawn from "Random seed" (std::mt19937_64, own uniform mapping,
   * so the same seed gives bit-identical spots on every rank and platform)
   * uniformly in the ILT+wall of the ILT region, separated by at least two
   * spot radii; the radius is then chosen on the mesh so that the part of
   * ILT+wall where h >= "Calcification threshold" is "Calcified volume
   * fraction" of the ILT+wall volume (Gauss 4x4x4 per cell).
   */
  class SyntheticAAA
  {
  public:
    /** Declare the subsection "Synthetic AAA". */
    static void
    declare_parameters(ParameterHandler &prm);

    /** Read and validate the subsection "Synthetic AAA" (throws naming the bad
     * parameter). */
    void
    parse_parameters(ParameterHandler &prm);

    /** Build mesh, centreline (one point per ring), Hounsfield field and
     * regions. */
    VesselGeometry
    build() const;

    /**
     * The cross-section rings of build() (one per point of the returned
     * @p centreline): wall nodes and, on ILT rings, the ILT luminal nodes.
     * The surfaces of the model (lumen: ILT luminal nodes or wall luminal
     * nodes; abluminal: outermost wall layer) are read off them.
     */
    std::vector<VesselRing>
    build_rings(Centreline &centreline) const;

    /** Arc length (mm) of the proximal landing position (start of C_T). */
    double
    landing_start_arc_length() const
    {
      return inlet_length;
    }

    /** Total centreline length (mm). */
    double
    centreline_length() const
    {
      return inlet_length + proximal_landing + sac_length + distal_landing +
             outlet_length;
    }

    /** Arc length available for the SG from the proximal landing position (mm).
     */
    double
    length_available_for_stent_graft() const
    {
      return centreline_length() - inlet_length;
    }

    /** Sac lumen diameter (mm), the narrowest lumen diameter in the sac. */
    double
    sac_lumen_diameter() const
    {
      return sac_lumen_diam;
    }

    /**
     * Smallest lumen diameter (mm) of the sac, i.e. where there is ILT
     * (sampled); the SG must stay clear of it.
     */
    double
    min_sac_lumen_diameter() const;

    /** Geometric data of the cross-section at arc length s. */
    struct Section
    {
      double lumen_radius, wall_inner_radius, eccentricity;
      bool   has_ilt;
    };

    Section
    section(const double s) const;

    /** Centreline point (mm) at arc length s, analytic. */
    Point<3>
    centreline_point(const double s) const;

  private:
    double inlet_length = 10, proximal_landing = 20, sac_length = 62.5,
           distal_landing = 20, outlet_length = 10;
    double neck_angle = 60, neck_bend_length = 30, iliac_angle = 15,
           iliac_bend_length = 10, transition_proximal = 30,
           transition_distal = 20;
    double lumen_diameter = 22.5, outer_diameter = 48, wall_thickness = 1.5,
           ilt_max = 12, sac_lumen_diam = 30, ilt_end_thickness = 0.2,
           ilt_onset  = 0.5;
    unsigned int seed = 1, n_spots = 5;
    double       calc_fraction = 0.05, hu_background = 40, hu_peak = 1000,
           hu_threshold     = 130;
    double       axial_size = 1.0;
    unsigned int n_circ = 36, wall_layers = 2, ilt_layers = 3;

    double
    blend(const double s) const;
    /** Arc lengths (mm) of the rings: 'Axial element size' rounded to an
     * integer number. */
    std::vector<double>
    ring_arc_lengths() const;
    void
    validate() const;
  };
} // namespace evar
