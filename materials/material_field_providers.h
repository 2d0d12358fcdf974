#pragma once

#include <deal.II/base/parameter_handler.h>

#include <deal.II/numerics/rtree.h>

#include <materials/vessel_centreline.h>
#include <modules/core/material_field_provider.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Fields from a vessel centreline (METHOD (E17), (E19)): at X with the frame
   * (t, e_r, e_theta) of VesselCentreline::frame(),
   * - fibre directions a_{1,2} = cos(gamma) e_theta +- sin(gamma) t (tangent to
   *   the wall, +-gamma from circumferential),
   * - vessel diameter d = 2 |X - P| (distance to the centreline) or the
   *   supplied per-point lumen diameter interpolated at P,
   * - blend weight lambda(d) = diameter_blend_weight(d, d_AA) (E19).
   */
  class CentrelineFieldProvider : public MaterialFieldProvider<3>
  {
  public:
    enum class DiameterSource
    {
      distance,
      centreline
    };

    struct Settings
    {
      /** gamma in rad. */
      double fibre_angle = 49.98 * numbers::PI / 180.;
      /** d_AA in mm. */
      double         healthy_diameter = 22.5;
      DiameterSource diameter_source  = DiameterSource::distance;
    };

    static void
    declare_parameters(ParameterHandler &prm);

    static Settings
    parse_settings(ParameterHandler &prm);

    CentrelineFieldProvider(VesselCentreline centreline,
                            const Settings  &settings);

    void
    fill(const Point<3> &X, MaterialPointFields<3> &fields) const override;

    const VesselCentreline &
    get_centreline() const
    {
      return centreline;
    }

  private:
    VesselCentreline centreline;
    Settings         settings;
  };

  /**
   * Values at scattered points read from a CSV file "x,y,z,value" (mm, value
   * in the field's unit), looked up by nearest point (R-tree). A lookup
   * farther than @p max_distance from every point throws: the file then does
   * not cover the body.
   */
  class PointCloudField
  {
  public:
    PointCloudField(
      const std::string &filename,
      const double max_distance = std::numeric_limits<double>::infinity());

    /** The value at the point nearest to @p X. */
    double
    value(const Point<3> &X) const;

    unsigned int
    size() const
    {
      return values.size();
    }

  private:
    std::string                              filename;
    double                                   max_distance;
    std::vector<double>                      values;
    RTree<std::pair<Point<3>, unsigned int>> tree;
  };

  /** Sets one member of MaterialPointFields from a PointCloudField. */
  class CsvFieldProvider : public MaterialFieldProvider<3>
  {
  public:
    enum class Target
    {
      hounsfield,         ///< MaterialPointFields::hounsfield, HU (E21)
      ilt_relative_depth, ///< MaterialPointFields::ilt_relative_depth, in [0,
                          ///< 1] (E20)
      vessel_diameter,    ///< MaterialPointFields::vessel_diameter, mm (E19)
      blend_weight ///< MaterialPointFields::blend_weight, in [0, 1] (E19)
    };

    /** "Hounsfield|ILT relative depth|vessel diameter|blend weight". */
    static Target
    parse_target(const std::string &name);

    CsvFieldProvider(
      const std::string &filename,
      Target             target,
      double max_distance = std::numeric_limits<double>::infinity());

    void
    fill(const Point<3> &X, MaterialPointFields<3> &fields) const override;

  private:
    PointCloudField field;
    Target          target;
  };
} // namespace evar
