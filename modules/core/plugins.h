#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

/**
 * @file
 * The one plugin registry of evar (after ASPECT's include/aspect/plugins.h,
 * PluginList). Every kind of plugin (material laws, element kernels,
 * couplings, material field providers, stages, step observers) is a
 * PluginList<Interface> of named entries: a description, a function that
 * declares the plugin's parameters and a factory. A plugin is one .cc file
 * with one registration macro at its bottom, e.g.
 *
 *   EVAR_REGISTER_STAGE(EquilibriumStage, "equilibrium", "Load stepping ...")
 *
 * - A second registration of a name is refused with a message naming the
 *   kind and the name.
 * - The names are kept sorted; pattern() is the Patterns::Selection string.
 * - documentation() lists every plugin with its description; the selection
 *   entries use it, so `evar --print-parameters` shows each description
 *   under the entry that selects it.
 */
namespace evar
{
  namespace plugins
  {
    using namespace dealii;

    /**
     * The base of every plugin interface (ASPECT's Plugins::InterfaceBase):
     * a plugin's parameters, in its own subsection (entered by the caller).
     * A plugin with parameters hides declare_parameters() with its own
     * static function (the registry takes the plugin class's) and overrides
     * parse_parameters().
     */
    class InterfaceBase
    {
    public:
      virtual ~InterfaceBase() = default;

      static void
      declare_parameters(ParameterHandler &prm)
      {
        (void)prm;
      }

      virtual void
      parse_parameters(ParameterHandler &prm)
      {
        (void)prm;
      }
    };

    /**
     * Registry of one kind of plugin. @p Interface names the kind through a
     * static member function `static std::string plugin_kind()` (e.g.
     * "stage"). @p Factory is what creates an instance; the default is a
     * function returning a new Interface.
     */
    template <typename Interface,
              typename Factory = std::function<std::unique_ptr<Interface>()>>
    class PluginList
    {
    public:
      struct Entry
      {
        std::string                             name;
        std::string                             description;
        std::function<void(ParameterHandler &)> declare_parameters;
        Factory                                 create;
      };

      /** Register a plugin; throws if @p name is registered already for this kind. */
      static void
      register_plugin(const std::string                      &name,
                      const std::string                      &description,
                      std::function<void(ParameterHandler &)> declare,
                      Factory                                 create)
      {
        AssertThrow(!name.empty() &&
                      name.find_first_of("|,") == std::string::npos,
                    ExcMessage("A " + Interface::plugin_kind() +
                               " plugin name must be non-empty and contain "
                               "neither '|' nor ',': '" +
                               name + "'."));
        AssertThrow(entries().count(name) == 0,
                    ExcMessage(
                      "Two " + Interface::plugin_kind() +
                      " plugins are registered under the name '" + name +
                      "': plugin names must be unique within their kind."));
        entries()[name] =
          Entry{name, description, std::move(declare), std::move(create)};
      }

      /** The entry of @p name; throws naming the registered plugins otherwise. */
      static const Entry &
      get(const std::string &name)
      {
        const auto it = entries().find(name);
        AssertThrow(it != entries().end(),
                    ExcMessage("Unknown " + Interface::plugin_kind() + " '" +
                               name + "'. Registered: " + list(", ") + "."));
        return it->second;
      }

      static bool
      has(const std::string &name)
      {
        return entries().count(name) > 0;
      }

      /** Sorted names. */
      static std::vector<std::string>
      names()
      {
        std::vector<std::string> n;
        for (const auto &e : entries())
          n.push_back(e.first);
        return n;
      }

      /** Sorted names joined by '|', for Patterns::Selection. */
      static std::string
      pattern()
      {
        return list("|");
      }

      /**
       * @p intro followed by every plugin of this kind, its name and its
       * description (for the documentation of the entry that selects it).
       */
      static std::string
      documentation(const std::string &intro)
      {
        std::string doc = intro;
        for (const auto &e : entries())
          doc += "\n  '" + e.first + "': " + e.second.description;
        return doc;
      }

      /** Declare each plugin's parameters in a subsection named after the
       * plugin. */
      static void
      declare_parameters_in_subsections(ParameterHandler &prm)
      {
        for (const auto &e : entries())
          if (e.second.declare_parameters)
            {
              prm.enter_subsection(e.first);
              e.second.declare_parameters(prm);
              prm.leave_subsection();
            }
      }

      /** Declare the parameters of plugin @p name in the current subsection. */
      static void
      declare_parameters(const std::string &name, ParameterHandler &prm)
      {
        const Entry &e = get(name);
        if (e.declare_parameters)
          e.declare_parameters(prm);
      }

      /** A new instance of plugin @p name (default factory). */
      static std::unique_ptr<Interface>
      create(const std::string &name)
      {
        return get(name).create();
      }

    private:
      static std::string
      list(const std::string &separator)
      {
        std::string l;
        for (const auto &e : entries())
          l += (l.empty() ? "" : separator) + e.first;
        return l;
      }

      /** Function-local static: safe against the static initialisation order.
       */
      static std::map<std::string, Entry> &
      entries()
      {
        static std::map<std::string, Entry> e;
        return e;
      }
    };

    /**
     * Static registration object behind the EVAR_REGISTER_* macros. A failed
     * registration (a duplicate name) cannot be caught at static
     * initialisation: print the message and stop.
     */
    template <typename List>
    struct RegisterHelper
    {
      template <typename... Args>
      RegisterHelper(Args &&...args)
      {
        try
          {
            List::register_plugin(std::forward<Args>(args)...);
          }
        catch (const std::exception &e)
          {
            std::cerr << "evar: plugin registration failed: " << e.what()
                      << std::endl;
            std::abort();
          }
      }
    };

    /** Factory of the default kind: a new Class. */
    template <typename Interface, typename Class>
    std::function<std::unique_ptr<Interface>()>
    make_factory()
    {
      return []() -> std::unique_ptr<Interface> {
        return std::make_unique<Class>();
      };
    }
  } // namespace plugins
} // namespace evar

#define EVAR_PLUGIN_CONCAT_INNER(a, b) a##b
#define EVAR_PLUGIN_CONCAT(a, b) EVAR_PLUGIN_CONCAT_INNER(a, b)

/**
 * Register @p Class (with `static void declare_parameters(ParameterHandler&)`)
 * as a plugin of the kind whose registry is @p List, with the default
 * factory. The per-kind macros (EVAR_REGISTER_STAGE, ...) expand to this.
 */
#define EVAR_REGISTER_PLUGIN(List, Interface, Class, name, description) \
  namespace                                                             \
  {                                                                     \
    const ::evar::plugins::RegisterHelper<List> EVAR_PLUGIN_CONCAT(     \
      evar_plugin_registration_,                                        \
      __LINE__)(name,                                                   \
                description,                                            \
                &Class::declare_parameters,                             \
                ::evar::plugins::make_factory<Interface, Class>());     \
  }
