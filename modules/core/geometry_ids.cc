#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <modules/core/geometry_ids.h>

#include <vector>

namespace evar
{
  std::string
  body_name(const dealii::types::material_id id)
  {
    switch (id)
      {
        case BodyIds::wall:
          return "wall";
        case BodyIds::ilt:
          return "ilt";
        case BodyIds::stent:
          return "stent";
        case BodyIds::graft:
          return "graft";
        default:
          return "body_" + std::to_string(id);
      }
  }

  std::string
  boundary_name(const dealii::types::boundary_id id)
  {
    using namespace BoundaryIds;
    switch (id)
      {
        case lumen:
          return "lumen";
        case lumen_covered:
          return "lumen_covered";
        case abluminal:
          return "abluminal";
        case inlet:
          return "inlet";
        case outlet:
          return "outlet";
        case graft_luminal:
          return "graft_luminal";
        case graft_outer:
          return "graft_outer";
        case graft_end:
          return "graft_end";
        case stent_exterior:
          return "stent_exterior";
        case stent_interior:
          return "stent_interior";
        case stent_lateral:
          return "stent_lateral";
        default:
          if (id >= graft_outer_limb_first &&
              id < graft_outer_limb_first + max_limbs)
            return "graft_outer_limb_" +
                   std::to_string(id - graft_outer_limb_first);
          return "boundary_" + std::to_string(id);
      }
  }

  dealii::types::material_id
  body_id_from_name(const std::string &name)
  {
    for (const auto id :
         {BodyIds::wall, BodyIds::ilt, BodyIds::stent, BodyIds::graft})
      if (body_name(id) == name)
        return id;
    AssertThrow(false,
                dealii::ExcMessage(
                  "Unknown body name '" + name +
                  "'; known bodies: wall, ilt, stent, graft."));
    return 0;
  }

  dealii::types::boundary_id
  boundary_id_from_name(const std::string &name)
  {
    using namespace BoundaryIds;
    for (const auto id : {lumen,
                          lumen_covered,
                          abluminal,
                          inlet,
                          outlet,
                          graft_luminal,
                          graft_outer,
                          graft_end,
                          stent_exterior,
                          stent_interior,
                          stent_lateral})
      if (boundary_name(id) == name)
        return id;
    const std::string prefix = "graft_outer_limb_";
    if (name.compare(0, prefix.size(), prefix) == 0)
      {
        const std::string digits = name.substr(prefix.size());
        AssertThrow(!digits.empty() && digits.size() <= 3 &&
                      digits.find_first_not_of("0123456789") ==
                        std::string::npos,
                    dealii::ExcMessage("Boundary name '" + name + "': '" +
                                       prefix + "' needs a limb number."));
        const unsigned int k = std::stoul(digits);
        AssertThrow(k < max_limbs,
                    dealii::ExcMessage("Limb index too large in '" + name +
                                       "'."));
        return graft_outer_limb(k);
      }
    AssertThrow(false,
                dealii::ExcMessage(
                  "Unknown boundary name '" + name +
                  "'; known: lumen, abluminal, inlet, outlet, graft_luminal, "
                  "graft_outer, graft_end, stent_exterior, stent_interior, "
                  "stent_lateral, graft_outer_limb_<k>."));
    return 0;
  }

  namespace
  {
    /** The named surfaces with fixed id sets. */
    const std::vector<
      std::pair<std::string, std::set<dealii::types::boundary_id>>> &
    named_surfaces()
    {
      using namespace BoundaryIds;
      static const auto table = []() {
        std::set<dealii::types::boundary_id> outer{graft_outer};
        for (unsigned int k = 0; k < max_limbs; ++k)
          outer.insert(graft_outer_limb(k));
        return std::vector<
          std::pair<std::string, std::set<dealii::types::boundary_id>>>{
          {"vessel lumen", {lumen, lumen_covered}},
          {"vessel lumen uncovered", {lumen}},
          {"vessel lumen covered", {lumen_covered}},
          {"vessel abluminal", {abluminal}},
          {"vessel inlet", {inlet}},
          {"vessel outlet", {outlet}},
          {"graft luminal", {graft_luminal}},
          {"graft outer", outer},
          {"graft ends", {graft_end}},
          {"stent exterior", {stent_exterior}},
          {"stent interior", {stent_interior}},
          {"stent lateral", {stent_lateral}}};
      }();
      return table;
    }
  } // namespace

  std::set<dealii::types::boundary_id>
  parse_surfaces(const std::string &list, const std::string &parameter)
  {
    std::set<dealii::types::boundary_id> ids;
    const std::string limb_prefix = "graft outer under limb ";
    for (const std::string &item : dealii::Utilities::split_string_list(list))
      {
        if (!item.empty() &&
            item.find_first_not_of("0123456789") == std::string::npos)
          {
            // At most 9 digits: std::stoul of more could overflow.
            AssertThrow(item.size() <= 9 &&
                          std::stoul(item) <
                            dealii::numbers::internal_face_boundary_id,
                        dealii::ExcMessage(parameter + ": boundary id " + item +
                                           " is too large."));
            ids.insert(
              static_cast<dealii::types::boundary_id>(std::stoul(item)));
            continue;
          }
        bool found = false;
        for (const auto &s : named_surfaces())
          if (s.first == item)
            {
              ids.insert(s.second.begin(), s.second.end());
              found = true;
            }
        if (!found && item.compare(0, limb_prefix.size(), limb_prefix) == 0)
          {
            const std::string k = item.substr(limb_prefix.size());
            AssertThrow(
              !k.empty() && k.size() <= 3 &&
                k.find_first_not_of("0123456789") == std::string::npos &&
                std::stoul(k) >= 1 && std::stoul(k) <= BoundaryIds::max_limbs,
              dealii::ExcMessage(parameter + ": '" + item +
                                 "' needs a limb number 1.." +
                                 std::to_string(BoundaryIds::max_limbs) + "."));
            ids.insert(BoundaryIds::graft_outer_limb(std::stoul(k) - 1));
            found = true;
          }
        AssertThrow(found,
                    dealii::ExcMessage(
                      parameter + ": unknown surface '" + item +
                      "'. Give boundary ids or surface names:\n" +
                      surface_names_documentation()));
      }
    return ids;
  }

  std::string
  surface_names_documentation()
  {
    std::string doc;
    for (const auto &s : named_surfaces())
      {
        doc += "  '" + s.first + "': ";
        if (s.first == "graft outer")
          doc += "11 and 100..199 (the limb regions)";
        else if (s.first == "vessel lumen")
          doc +=
            "1 and 5 (uncovered and covered by the SG after the pressure switch)";
        else
          doc += std::to_string(*s.second.begin());
        doc += "\n";
      }
    doc += "  'graft outer under limb k': 99 + k (k = 1 most proximal)\n";
    return doc;
  }
} // namespace evar
