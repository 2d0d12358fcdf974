#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/solid_system.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace evar
{
  /**
   * Registry of couplings between bodies (mortar tying, mortar contact) by
   * kind, so that the core's Simulation builds them from subsections
   * 'Coupling <name>' without depending on the contact library. A kind
   * declares its parameters into the current subsection and creates the
   * coupling from them.
   */
  template <int dim>
  class CouplingFactory
  {
  public:
    using Declare = std::function<void(ParameterHandler &)>;
    using Create  = std::function<std::unique_ptr<Coupling<dim>>(ParameterHandler &)>;

    static void
    register_kind(const std::string &kind, Declare declare, Create create);

    /** Declare 'Kind' and the parameters of every registered kind in the current subsection. */
    static void
    declare_parameters(ParameterHandler &prm);

    /** Create from the current subsection. */
    static std::unique_ptr<Coupling<dim>>
    create(ParameterHandler &prm);

  private:
    static std::map<std::string, std::pair<Declare, Create>> &
    registry();
  };
} // namespace evar
