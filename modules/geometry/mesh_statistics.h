#pragma once

#include <deal.II/base/function.h>

#include <deal.II/grid/tria.h>

#include <modules/geometry/centreline.h>
#include <modules/geometry/vessel_geometry.h>

#include <string>
#include <utility>
#include <vector>

namespace evar
{
  /**
   * What measure_mesh() needs besides the mesh. Null pointers switch the
   * corresponding measurements off.
   */
  struct MeshMeasurementInput
  {
    /** Vessel centreline: its points are the cross-sections at which the vessel
     * is measured. */
    const Centreline *vessel_centreline = nullptr;
    /** Regions along the vessel centreline; invalid ranges switch their rows
     * off. */
    CentrelineRegions regions;
    /** A vessel node belongs to the cross-section nearest to it among those
     * within this distance (mm). */
    double section_search_radius = 40.;
    /** Hounsfield field (E21) and the value that bounds calcified tissue (HU).
     */
    const Function<3> *hounsfield     = nullptr;
    double             calc_threshold = 130.;
    /** The SG axis C_I (straight): graft diameter/length and the stent limbs
     * are measured about it. */
    const Centreline *sg_axis = nullptr;
  };

  /** Named measured quantities (mm, deg, counts), in the order they were
   * measured. */
  struct MeshStatistics
  {
    std::vector<std::pair<std::string, double>> rows;

    /** Value of the row @p name; throws if there is none. */
    double
    get(const std::string &name) const;

    bool
    has(const std::string &name) const;

    /** Write "quantity,value" lines (header included); call on one rank. */
    void
    write_csv(const std::string &filename) const;
  };

  /**
   * Measure a multi-body mesh (METHOD section 5 quantities), parallel-correct
   * on a parallel::distributed::Triangulation: every quantity is a sum, min
   * or max over locally owned cells (vertices are counted once, by the rank
   * owning their Q1 degree of freedom) reduced over the communicator of
   * @p tria; the result is the same on every rank and for every number of
   * ranks (up to the order of floating point sums).
   *
   * Rows (present when their input is given):
   * - dofs_<body>: 3 x the number of Q1 vertices of cells of that body.
   * - Vessel, at each centreline cross-section j, from the nodes assigned to
   *   it (Centreline::closest_section) in the frame (n^j, b^j): the extents of
   *   the lumen, wall-inner (wall faces on the lumen or on the ILT) and
   *   abluminal node sets.
   *   lumen_diameter_neck_mm / _iliac_mm: mean extent over the sections in the
   *   proximal / distal landing zone; lumen_diameter_sac_min_mm: smallest
   *   lumen extent of the sections with ILT (the sac); outer_diameter_max_mm:
   * max extent; wall_thickness_mm (mean, and _min, _max): distance of each
   * abluminal node from the wall's luminal bilinear faces (closest point; faces
   * from the coarse level, see tie_gap_max_mm); ilt_thickness_max_mm: largest
   * gap between lumen and wall-inner extremes in the four frame directions;
   * neck_angle_deg / iliac_angle_deg: angle between the lines through the lumen
   * node centroids of the first and last section of the straight neck, sac and
   * iliac segments.
   * - calc_volume_fraction: volume of wall+ILT where h >= threshold over the
   *   wall+ILT volume (Gauss 6^3 points per cell).
   * - graft_diameter_mm: mean of twice the distance of graft luminal nodes from
   *   the SG axis; graft_outer_diameter_mm likewise; graft_length_mm: axial
   * extent.
   * - stent_limbs: axially separated stent pieces; stent_periods_per_limb
   *   (_max): crests of the wire's proximal edge around the axis, min (max)
   *   over limbs; stent_wire_mm: stent volume / mean of exterior and interior
   *   face area (radial wire size); stent_wire_width_mm: mean radial face area
   *   / wire length, wire length = lateral area / (2 stent_wire_mm).
   * - min_scaled_jacobian (and _<body>): CoarseMesh's scaled_jacobian().
   * - tie_gap_max_mm: largest distance of a stent exterior node from the
   *   graft's luminal bilinear faces (closest-point projection). The graft
   *   faces are taken from the coarse level, which a
   *   parallel::distributed::Triangulation holds on every rank; nothing is
   *   communicated but the final max.
   */
  MeshStatistics
  measure_mesh(const Triangulation<3> &tria, const MeshMeasurementInput &input);
} // namespace evar
