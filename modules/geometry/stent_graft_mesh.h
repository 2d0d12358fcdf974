#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/centreline.h>
#include <modules/geometry/coarse_mesh.h>

namespace evar
{
  /** Axial extent of one stent limb (mm, z_min < z_max). */
  struct LimbExtent
  {
    double z_min, z_max;
  };

  /**
   * The stent-graft bodies of METHOD section 5, built straight along the z
   * axis: proximal end at z = 0, distal end at z = -L (flow towards -z, as
   * in SyntheticAAA, whose proximal landing zone starts at the origin). The
   * SG centreline is the initial control curve C_I (section 2, 4).
   */
  struct StentGraftGeometry
  {
    /** Stent (BodyIds::stent) and graft (BodyIds::graft) cells; the two bodies
     * share no vertex. */
    CoarseMesh mesh;
    /** C_I: "Control curve points" equidistant points from (0,0,0) to (0,0,-L).
     */
    Centreline control_curve;
    /** Axial extent of every limb, k = 0 most proximal (the graft outer id
     * graft_outer_limb(k)). */
    std::vector<LimbExtent> limbs;
    /** Nominal diameter D = stent diameter = graft luminal diameter (mm). */
    double nominal_diameter = 0.;
    /** Modelled graft thickness (mm). */
    double graft_thickness = 0.;
  };

  /**
   * Stent-graft generator (METHOD section 5).
   *
   * Graft: a tube of luminal diameter D ("Nominal diameter"), length L and
   * modelled thickness t ("Modelled graft thickness"), one hex through the
   * thickness (solid shell), "Graft circumferential elements" around and
   * elements of about "Graft axial element size" along. METHOD section 3
   * models the graft with its thickness reduced tenfold and its modulus
   * raised tenfold; the table of section 5 lists 0.1 mm, which we read as
   * the thickness of the model. Whoever sets the graft modulus must use the
   * matching value (membrane stiffness E t is what is preserved).
   *
   * Stent: "Number of limbs" rings of sinusoidal wire, each of axial extent
   * "Limb height" (outer wire edges) with "Periods per limb" sine periods,
   * square cross-section "Wire width" x "Wire thickness", swept as hexes
   * with "Wire cross-section elements"^2 elements per cross-section and
   * "Wire segments per period" along each period; the segments are
   * distributed by equidistributing arc length plus "Crest refinement" x
   * turning angle, so the crests (curvature radius R^2/(A P^2)) get most of
   * them. The limbs are spaced evenly with "Stent end offset" between the
   * graft ends and the outermost wire edges.
   *
   * Tie interface (E3): the stent's exterior face nodes are placed exactly on
   * the planar facets of the graft's luminal surface (the graft's luminal
   * bilinear faces are planar rectangles): a node at angle phi lies at
   * distance R cos(dtheta/2)/cos(phi - theta_mid) from the axis. The
   * stent diameter therefore equals the graft luminal diameter D, as in
   * METHOD section 4 ("stent diameter = graft diameter = nominal D").
   */
  class StentGraftMesh
  {
  public:
    /** Declare the subsection "Stent-graft". */
    static void
    declare_parameters(ParameterHandler &prm);

    /** Read and validate the subsection "Stent-graft" (throws naming the bad
     * parameter). */
    void
    parse_parameters(ParameterHandler &prm);

    StentGraftGeometry
    build() const;

    double
    length() const
    {
      return graft_length;
    }

    double
    nominal_diameter() const
    {
      return diameter;
    }

    /** Graft outer diameter D + 2 t (mm). */
    double
    outer_diameter() const
    {
      return diameter + 2. * graft_thickness;
    }

    /** n_C of the control curves ('Control curve points' or the resolution
     * rule). */
    unsigned int
    control_curve_points() const
    {
      return n_control;
    }

    /** Modelled graft thickness t (mm). */
    double
    graft_thickness_value() const
    {
      return graft_thickness;
    }

    /** Number of stent limbs. */
    unsigned int
    number_of_limbs() const
    {
      return n_limbs;
    }

    /** Axial extents of the limbs (mm). */
    std::vector<LimbExtent>
    limb_extents() const;

  private:
    double diameter = 25., graft_length = 102.5, graft_thickness = 0.1,
           graft_axial_size = 0.5;
    unsigned int graft_circ = 84;
    unsigned int n_limbs = 5, periods = 10, segments = 22, wire_elements = 2,
                 n_control = 0;
    double limb_height = 16., wire_width = 0.33, wire_thickness = 0.33,
           end_offset = 0.5, crest_refinement = 1.;

    void
    validate() const;
  };
} // namespace evar
