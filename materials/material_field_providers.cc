#include <boost/geometry/index/rtree.hpp>

#include <materials/cosine_ramp.h>
#include <materials/material_field_providers.h>
#include <modules/core/point_csv.h>

#include <cmath>

namespace evar
{
  void
  CentrelineFieldProvider::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Fibre angle",
      "49.98",
      Patterns::Double(0., 90.),
      "Angle gamma between each of the two collagen fibre families and the "
      "circumferential direction, in the wall's tangent plane (E17). Units: "
      "degrees. Range: [0, 90]. Not published for METHOD's healthy wall; "
      "default 49.98 deg, the value Gasser, Ogden, Holzapfel (J R Soc "
      "Interface 3:15, 2006) fitted together with their dispersion model "
      "for a human iliac adventitia. Measured angles differ between layers "
      "and vessels, so treat it as a sensitivity parameter.");
    prm.declare_entry(
      "Healthy diameter",
      "22.5",
      Patterns::Double(0.),
      "d_AA of (E19): mean diameter of the most proximal, healthy region, "
      "measured as the 'Diameter source' measures d. Blending starts at "
      "1.2 d_AA and is complete at 1.5 d_AA. Units: mm. Range: > 0. "
      "Default: the neck lumen diameter of the reference case (METHOD 5).");
    prm.declare_entry(
      "Diameter source",
      "distance to centreline",
      Patterns::Selection("distance to centreline|centreline diameters"),
      "Local vessel diameter d of (E19): twice the distance of the point to "
      "the centreline, or the per-point lumen diameter of the centreline "
      "(4th CSV column) interpolated at the nearest centreline point.");
  }

  CentrelineFieldProvider::Settings
  CentrelineFieldProvider::parse_settings(ParameterHandler &prm)
  {
    Settings s;
    s.fibre_angle      = prm.get_double("Fibre angle") * numbers::PI / 180.;
    s.healthy_diameter = prm.get_double("Healthy diameter");
    s.diameter_source  = prm.get("Diameter source") == "centreline diameters" ?
                           DiameterSource::centreline :
                           DiameterSource::distance;
    AssertThrow(s.fibre_angle >= 0. && s.fibre_angle <= numbers::PI / 2.,
                ExcMessage("'Fibre angle' must lie in [0, 90] degrees."));
    AssertThrow(s.healthy_diameter > 0.,
                ExcMessage("'Healthy diameter' must be > 0 mm."));
    return s;
  }

  CentrelineFieldProvider::CentrelineFieldProvider(
    VesselCentreline centreline_in,
    const Settings  &settings_in)
    : centreline(std::move(centreline_in))
    , settings(settings_in)
  {
    AssertThrow(
      settings.diameter_source == DiameterSource::distance ||
        centreline.has_diameters(),
      ExcMessage(
        "'Diameter source = centreline diameters' needs a centreline with a "
        "diameter per point (x,y,z,diameter in the centreline CSV file)."));
    AssertThrow(settings.healthy_diameter > 0.,
                ExcMessage("'Healthy diameter' must be > 0 mm."));
  }

  void
  CentrelineFieldProvider::fill(const Point<3>         &X,
                                MaterialPointFields<3> &fields) const
  {
    const VesselCentreline::Frame f  = centreline.frame(X);
    const double                  cg = std::cos(settings.fibre_angle);
    const double                  sg = std::sin(settings.fibre_angle);
    fields.fibre_directions          = {cg * f.circumferential + sg * f.tangent,
                                        cg * f.circumferential - sg * f.tangent};
    fields.vessel_diameter =
      settings.diameter_source == DiameterSource::distance ?
        2. * f.distance :
        centreline.diameter(f);
    fields.blend_weight =
      diameter_blend_weight(fields.vessel_diameter, settings.healthy_diameter);
  }

  PointCloudField::PointCloudField(const std::string &filename_in,
                                   const double       max_distance_in)
    : filename(filename_in)
    , max_distance(max_distance_in)
  {
    const PointCsv csv = read_point_csv(filename, 1, 1);
    std::vector<std::pair<Point<3>, unsigned int>> leaves;
    for (unsigned int i = 0; i < csv.points.size(); ++i)
      {
        leaves.emplace_back(csv.points[i], i);
        values.push_back(csv.values[i][0]);
      }
    tree = pack_rtree(leaves);
  }

  double
  PointCloudField::value(const Point<3> &X) const
  {
    namespace bgi = boost::geometry::index;
    std::vector<std::pair<Point<3>, unsigned int>> nearest;
    tree.query(bgi::nearest(X, 1), std::back_inserter(nearest));
    AssertThrow(nearest.size() == 1, ExcInternalError());
    const double d = nearest[0].first.distance(X);
    AssertThrow(d <= max_distance,
                ExcMessage("Field file '" + filename +
                           "': the nearest point to (" + std::to_string(X[0]) +
                           ", " + std::to_string(X[1]) + ", " +
                           std::to_string(X[2]) + ") is " + std::to_string(d) +
                           " mm away, more than the allowed " +
                           std::to_string(max_distance) +
                           " mm. Does the file cover this body?"));
    return values[nearest[0].second];
  }

  CsvFieldProvider::Target
  CsvFieldProvider::parse_target(const std::string &name)
  {
    if (name == "Hounsfield")
      return Target::hounsfield;
    if (name == "ILT relative depth")
      return Target::ilt_relative_depth;
    if (name == "vessel diameter")
      return Target::vessel_diameter;
    if (name == "blend weight")
      return Target::blend_weight;
    AssertThrow(
      false,
      ExcMessage(
        "Unknown material field '" + name +
        "'; choose Hounsfield|ILT relative depth|vessel diameter|blend weight."));
    return Target::hounsfield;
  }

  CsvFieldProvider::CsvFieldProvider(const std::string &filename,
                                     const Target       target,
                                     const double       max_distance)
    : field(filename, max_distance)
    , target(target)
  {}

  void
  CsvFieldProvider::fill(const Point<3>         &X,
                         MaterialPointFields<3> &fields) const
  {
    const double v = field.value(X);
    switch (target)
      {
        case Target::hounsfield:
          fields.hounsfield = v;
          break;
        case Target::ilt_relative_depth:
          fields.ilt_relative_depth = v;
          break;
        case Target::vessel_diameter:
          fields.vessel_diameter = v;
          break;
        case Target::blend_weight:
          fields.blend_weight = v;
          break;
      }
  }
} // namespace evar
