#pragma once

#include <deal.II/base/parameter_handler.h>

#include <deal.II/grid/tria.h>

#include <morphing/arc_line_curve.h>
#include <morphing/control_curve.h>
#include <morphing/morpher.h>
#include <morphing/morphing_schedule.h>

#include <memory>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Parameters of the tube demonstrator (METHOD section 2, verification
   * property): a straight tube on a straight initial curve C_I (the z axis
   * from the origin, length of the tube) morphed onto a bent target curve C_T
   * of arcs and straight segments (ArcLineCurve, same length).
   */
  struct TubeDemonstratorParameters
  {
    double       length                  = 1.;
    double       inner_radius            = 0.045;
    double       outer_radius            = 0.05;
    unsigned int n_circumferential_cells = 24;
    unsigned int n_radial_cells          = 1;
    unsigned int n_axial_cells           = 100;

    std::string  output_directory = ".";
    unsigned int output_steps     = 20;
    double       marker_length    = 0.1;
    unsigned int marker_stride    = 4;

    MorpherParameters morpher;
    /** n_C of C_I and C_T (subsection Morphing, "Number of curve points"). */
    unsigned int                  n_curve_points = 160;
    MorphingSchedule              schedule;
    std::shared_ptr<ArcLineCurve> target;

    std::vector<unsigned int> torsion_n_curve_points;
    std::vector<double>       torsion_pseudo_times;
    unsigned int              torsion_steps = 100;

    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm);

    /** Declare, read @p filename, parse. */
    void
    read(const std::string &filename);
  };

  /**
   * The tube demonstrator: builds curves, tube and Morpher; run() writes the
   * pvd/vtu series of the morph (tube with node data, centreline and n^j
   * markers) and torsion.csv (columns n_C, t, T of (E14)).
   */
  class TubeDemonstrator
  {
  public:
    explicit TubeDemonstrator(const TubeDemonstratorParameters &parameters);

    /** C_I with @p n_points points: the z axis from 0 to the tube length. */
    ControlCurve
    initial_curve(const unsigned int n_points) const;

    /** C_T with @p n_points points, sampled equally in arc length. */
    ControlCurve
    target_curve(const unsigned int n_points) const;

    /** The tube's vertices as morphing nodes (ids = vertex indices). */
    const Triangulation<3> &
    tube() const
    {
      return tube_;
    }

    /** A Morpher of the tube's vertices with @p n_points curve points. */
    Morpher
    make_morpher(const unsigned int n_points) const;

    struct TorsionRow
    {
      unsigned int n_points;
      double       xi;
      double       t; ///< curve parameter s(xi) of (E10)
      double       accumulated_torsion;
      unsigned int guard_sweeps;
    };

    /**
     * T (E14) for every n_C and pseudo-time of the parameters, each n_C run
     * through 'Pseudo-time steps' steps (plus the requested pseudo-times)
     * with the first-frame transport (E8).
     */
    std::vector<TorsionRow>
    torsion_study() const;

    /** Write the series and torsion.csv into the output directory. */
    void
    run() const;

  private:
    TubeDemonstratorParameters parameters_;
    Triangulation<3>           tube_;
  };
} // namespace evar
