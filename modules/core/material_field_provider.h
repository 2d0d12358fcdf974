#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <modules/core/material_point_fields.h>
#include <modules/core/plugins.h>

#include <functional>
#include <memory>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Computes material point fields (fibre directions, vessel diameter, blend
   * weight, ILT depth, Hounsfield value; METHOD section 3) at a point X of
   * the stress-free reference configuration, once at set-up. Each provider
   * sets the members it is responsible for and leaves the others, so
   * providers can be chained (CompositeFieldProvider). Implementations live
   * in materials/material_field_providers.h.
   * Its parameters are in subsection 'Field provider <name>'.
   */
  template <int dim>
  class MaterialFieldProvider : public plugins::InterfaceBase
  {
  public:
    virtual ~MaterialFieldProvider() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "material field provider";
    }

    virtual void
    fill(const Point<dim> &X, MaterialPointFields<dim> &fields) const = 0;
  };

  /** Applies several providers in order (a later one overrides an earlier one).
   */
  template <int dim>
  class CompositeFieldProvider : public MaterialFieldProvider<dim>
  {
  public:
    void
    add(std::shared_ptr<const MaterialFieldProvider<dim>> provider)
    {
      providers.push_back(std::move(provider));
    }

    void
    fill(const Point<dim> &X, MaterialPointFields<dim> &fields) const override
    {
      for (const auto &p : providers)
        p->fill(X, fields);
    }

  private:
    std::vector<std::shared_ptr<const MaterialFieldProvider<dim>>> providers;
  };
} // namespace evar

namespace evar
{
  /** The registry of material field providers (modules/core/plugins.h). */
  using MaterialFieldProviderList =
    plugins::PluginList<MaterialFieldProvider<3>>;

  /**
   * Field providers as a body selects them ("Field providers" in subsection
   * "Body <name>"); each reads its subsection "Field provider <name>".
   */
  class MaterialFieldProviderFactory
  {
  public:
    /** Declare "Field provider <name>" subsections for every registered
     * provider. */
    static void
    declare_parameters(ParameterHandler &prm)
    {
      for (const auto &name : MaterialFieldProviderList::names())
        {
          prm.enter_subsection("Field provider " + name);
          MaterialFieldProviderList::declare_parameters(name, prm);
          prm.leave_subsection();
        }
    }

    /**
     * Providers @p names (in order) from the current subsection of @p prm,
     * chained. @p initialize, if given, is called on each provider before it
     * parses its parameters (the Simulation connects providers that derive
     * from SimulatorAccess there, as ASPECT does).
     */
    static std::shared_ptr<CompositeFieldProvider<3>>
    create(
      const std::vector<std::string>                        &names,
      ParameterHandler                                      &prm,
      const std::function<void(MaterialFieldProvider<3> &)> &initialize = {})
    {
      auto composite = std::make_shared<CompositeFieldProvider<3>>();
      for (const auto &name : names)
        {
          std::shared_ptr<MaterialFieldProvider<3>> provider =
            MaterialFieldProviderList::create(name);
          if (initialize)
            initialize(*provider);
          prm.enter_subsection("Field provider " + name);
          provider->parse_parameters(prm);
          prm.leave_subsection();
          composite->add(provider);
        }
      return composite;
    }
  };
} // namespace evar

/** Register the material field provider class @p Class under @p name (bottom of its .cc). */
#define EVAR_REGISTER_FIELD_PROVIDER(Class, name, description) \
  EVAR_REGISTER_PLUGIN(::evar::MaterialFieldProviderList,      \
                       ::evar::MaterialFieldProvider<3>,       \
                       Class,                                  \
                       name,                                   \
                       description)
