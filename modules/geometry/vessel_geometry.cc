#include <deal.II/base/utilities.h>

#include <modules/geometry/vessel_geometry.h>

namespace evar
{
  using namespace dealii;

  void
  CentrelineRegions::declare_landing_zones(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Proximal landing zone",
      "",
      Patterns::List(Patterns::Double(0.), 0, 2),
      "Arc-length range 'begin, end' (mm, along the centreline from its "
      "first point) of the proximal landing zone; its begin is the proximal "
      "landing position of the SG (start of C_T). Empty: unknown.");
    prm.declare_entry(
      "Distal landing zone",
      "",
      Patterns::List(Patterns::Double(0.), 0, 2),
      "Arc-length range 'begin, end' (mm) of the distal landing zone. Empty: "
      "unknown.");
  }

  void
  CentrelineRegions::parse_landing_zones(const ParameterHandler &prm,
                                         const std::string      &context)
  {
    for (const auto &[name, range] :
         {std::make_pair(std::string("Proximal landing zone"),
                         &proximal_landing),
          std::make_pair(std::string("Distal landing zone"), &distal_landing)})
      {
        const auto v = Utilities::string_to_double(
          Utilities::split_string_list(prm.get(name)));
        AssertThrow(v.empty() || (v.size() == 2 && v[0] <= v[1]),
                    ExcMessage(
                      context + ": parameter '" + name +
                      "' must be empty or 'begin, end' with begin <= end."));
        if (v.size() == 2)
          *range = {v[0], v[1]};
      }
  }
} // namespace evar
