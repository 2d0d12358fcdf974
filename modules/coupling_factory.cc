#include <modules/coupling_factory.h>

namespace evar
{
  template <int dim>
  std::map<std::string, std::pair<typename CouplingFactory<dim>::Declare, typename CouplingFactory<dim>::Create>> &
  CouplingFactory<dim>::registry()
  {
    static std::map<std::string, std::pair<Declare, Create>> r;
    return r;
  }

  template <int dim>
  void
  CouplingFactory<dim>::register_kind(const std::string &kind, Declare declare, Create create)
  {
    registry()[kind] = {std::move(declare), std::move(create)};
  }

  template <int dim>
  void
  CouplingFactory<dim>::declare_parameters(ParameterHandler &prm)
  {
    std::string names;
    for (const auto &k : registry())
      names += (names.empty() ? "" : "|") + k.first;
    AssertThrow(!names.empty(),
                ExcMessage("No coupling kind is registered: the contact library is not linked."));
    prm.declare_entry("Kind", registry().begin()->first, Patterns::Selection(names),
                      "Which kind of coupling this is.");
    for (const auto &k : registry())
      k.second.first(prm);
  }

  template <int dim>
  std::unique_ptr<Coupling<dim>>
  CouplingFactory<dim>::create(ParameterHandler &prm)
  {
    const std::string kind = prm.get("Kind");
    AssertThrow(registry().count(kind), ExcMessage("Unknown coupling kind '" + kind + "'."));
    return registry().at(kind).second(prm);
  }

  template class CouplingFactory<3>;
} // namespace evar
