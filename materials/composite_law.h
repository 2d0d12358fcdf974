#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/core/material_law.h>

#include <memory>
#include <string>
#include <type_traits>

namespace evar
{
  /**
   * For laws built from other registered laws (blended wall, calcification):
   * create law @p base with the number type of the caller, reading its
   * parameters from its own subsection, a sibling of the caller's subsection
   * @p own_name (the layout MaterialLawFactory::declare_parameters() makes).
   * Call from parse_parameters(); the current subsection is @p own_name
   * before and after.
   */
  template <int dim, typename Number>
  std::unique_ptr<MaterialLaw<dim, Number>>
  create_sibling_law(const std::string &own_name,
                     const std::string &base,
                     ParameterHandler  &prm)
  {
    AssertThrow(base != own_name,
                ExcMessage("Material law '" + own_name +
                           "' cannot be built on itself."));
    prm.leave_subsection();
    std::unique_ptr<MaterialLaw<dim, Number>> law;
    try
      {
        if constexpr (std::is_same_v<Number, double>)
          law = MaterialLawFactory<dim>::create(base, prm);
        else
          law = MaterialLawFactory<dim>::create_ad(base, prm);
      }
    catch (...)
      {
        prm.enter_subsection(own_name);
        throw;
      }
    prm.enter_subsection(own_name);
    return law;
  }
} // namespace evar
