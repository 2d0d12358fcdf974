#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/mapping.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Dirichlet conditions on boundary ids: fixed (zero) displacement
   * components, and one prescribed displacement function of (x, y, z, t)
   * evaluated at the reference position of each boundary node. They give the
   * target value of u at each constrained dof; the Newton solver turns the
   * difference to the current u into the inhomogeneity of the first
   * iteration of each step.
   */
  class DirichletConditions
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm);

    /** Add target values u_i(t) of every constrained dof this rank knows. */
    void
    collect(const double                               t,
            const Mapping<3>                          &mapping,
            const DoFHandler<3>                       &dof_handler,
            std::map<types::global_dof_index, double> &targets) const;

    /** Every constrained boundary id with the parameter that names it (for
     * checks against the mesh). */
    std::vector<std::pair<types::boundary_id, std::string>>
    constrained_surfaces() const;

  private:
    std::vector<std::pair<types::boundary_id, ComponentMask>> fixed;
    std::set<types::boundary_id>                              prescribed_ids;
    ComponentMask                                             prescribed_mask;
    std::shared_ptr<FunctionParser<3>> prescribed_function;
  };

  /** "xz" -> mask with x and z set; clear error naming @p parameter otherwise. */
  ComponentMask
  parse_component_mask(const std::string &letters,
                       const std::string &parameter);
} // namespace evar
