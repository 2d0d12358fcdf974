#include <deal.II/base/utilities.h>

#include <deal.II/numerics/vector_tools.h>

#include <modules/core/dirichlet_conditions.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>

namespace evar
{
  ComponentMask
  parse_component_mask(const std::string &letters, const std::string &parameter)
  {
    std::vector<bool> mask(3, false);
    for (const char c : letters)
      {
        AssertThrow(c == 'x' || c == 'y' || c == 'z',
                    ExcMessage("Parameter '" + parameter +
                               "': components must be letters of "
                               "'xyz' (e.g. 'xz'), not '" +
                               letters + "'."));
        mask[c - 'x'] = true;
      }
    AssertThrow(!letters.empty(),
                ExcMessage("Parameter '" + parameter +
                           "': no component given."));
    return ComponentMask(mask);
  }

  void
  DirichletConditions::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Dirichlet boundary conditions");
    prm.declare_entry(
      "Fixed components",
      "",
      Patterns::Anything(),
      "Zero displacement components per surface (a boundary id or a surface name), "
      "as 'surface: components', e.g. '2: x, 3: y, vessel inlet: xyz'.");
    prm.declare_entry(
      "Prescribed boundary ids",
      "",
      Patterns::Anything(),
      "Boundary ids or surface names whose displacement follows 'Prescribed "
      "displacement'.");
    prm.declare_entry(
      "Prescribed components",
      "xyz",
      Patterns::Anything(),
      "Components of 'Prescribed displacement' that are imposed (letters of xyz).");
    prm.declare_entry(
      "Prescribed displacement",
      "0; 0; 0",
      Patterns::Anything(),
      "Displacement u(x, y, z, t) in mm: three ';'-separated muparser expressions "
      "of the reference position (mm) and the pseudo-time t.");
    prm.leave_subsection();
  }

  void
  DirichletConditions::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Dirichlet boundary conditions");
    fixed.clear();
    for (const auto &entry :
         Utilities::split_string_list(prm.get("Fixed components")))
      {
        const auto kv = Utilities::split_string_list(entry, ':');
        AssertThrow(
          kv.size() == 2,
          ExcMessage("Dirichlet boundary conditions/Fixed components: expected "
                     "'id: components', got '" +
                     entry + "'."));
        for (const auto id :
             parse_surfaces(kv[0],
                            "Dirichlet boundary conditions/Fixed components"))
          fixed.emplace_back(id,
                             parse_component_mask(kv[1], "Fixed components"));
      }
    prescribed_ids =
      parse_surfaces(prm.get("Prescribed boundary ids"),
                     "Dirichlet boundary conditions/Prescribed boundary ids");
    prescribed_mask     = parse_component_mask(prm.get("Prescribed components"),
                                           "Prescribed components");
    prescribed_function = make_space_time_function(
      prm.get("Prescribed displacement"),
      3,
      "Dirichlet boundary conditions/Prescribed displacement");
    prm.leave_subsection();
  }

  void
  DirichletConditions::collect(
    const double                               t,
    const Mapping<3>                          &mapping,
    const DoFHandler<3>                       &dof_handler,
    std::map<types::global_dof_index, double> &targets) const
  {
    for (const auto &f : fixed)
      VectorTools::interpolate_boundary_values(mapping,
                                               dof_handler,
                                               f.first,
                                               Functions::ZeroFunction<3>(3),
                                               targets,
                                               f.second);
    if (!prescribed_ids.empty())
      {
        prescribed_function->set_time(t);
        for (const auto id : prescribed_ids)
          VectorTools::interpolate_boundary_values(mapping,
                                                   dof_handler,
                                                   id,
                                                   *prescribed_function,
                                                   targets,
                                                   prescribed_mask);
      }
  }
  std::vector<std::pair<types::boundary_id, std::string>>
  DirichletConditions::constrained_surfaces() const
  {
    std::vector<std::pair<types::boundary_id, std::string>> out;
    for (const auto &f : fixed)
      out.emplace_back(f.first,
                       "Dirichlet boundary conditions/Fixed components");
    for (const auto id : prescribed_ids)
      out.emplace_back(id,
                       "Dirichlet boundary conditions/Prescribed boundary ids");
    return out;
  }
} // namespace evar
