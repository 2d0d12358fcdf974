#include <modules/core/material_law.h>

namespace evar
{
  namespace
  {
    template <typename Law>
    std::unique_ptr<Law>
    parsed(std::unique_ptr<Law> law,
           const std::string   &name,
           ParameterHandler    &prm)
    {
      prm.enter_subsection(name);
      law->parse_parameters(prm);
      prm.leave_subsection();
      return law;
    }
  } // namespace

  template <int dim>
  std::unique_ptr<MaterialLaw<dim>>
  MaterialLawFactory<dim>::create(const std::string &name,
                                  ParameterHandler  &prm)
  {
    return parsed(MaterialLawList::get(name).create.create(), name, prm);
  }

  template <int dim>
  std::unique_ptr<MaterialLaw<dim, ADNumber>>
  MaterialLawFactory<dim>::create_ad(const std::string &name,
                                     ParameterHandler  &prm)
  {
    return parsed(MaterialLawList::get(name).create.create_ad(), name, prm);
  }

  template class MaterialLawFactory<3>;
} // namespace evar
