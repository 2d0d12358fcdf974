#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <deal.II/differentiation/ad.h>

#include <modules/core/ad_number.h>
#include <modules/core/material_point_fields.h>
#include <modules/core/plugins.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace evar
{
  using namespace dealii;

  /**
   * A hyperelastic constitutive law in terms of the right Cauchy-Green tensor
   * C = F^T F of the total deformation gradient F = (I + Grad u) F_p, measured
   * from the body's stress-free configuration (METHOD section 1).
   *
   * - strain_energy(): Psi(C), MPa (energy per unit stress-free volume).
   * - second_piola_kirchhoff(): S = 2 dPsi/dC, MPa.
   * - material_tangent(): CC = 2 dS/dC = 4 d^2Psi/dC^2, MPa.
   *
   * Templated on the number type so that Sacado can differentiate the energy
   * and the stress of every law and check the hand-written stress and tangent
   * (tests/unit/material_laws_ad.cc runs every registered law).
   * Sacado returns expression templates: store a scalar in a Number before
   * multiplying a tensor with it (`const Number f = pow(J, a); f * T`).
   * A law is one .cc file in materials/ with one EVAR_REGISTER_MATERIAL_LAW
   * line at the bottom.
   */
  template <int dim, typename Number = double>
  class MaterialLaw
  {
  public:
    virtual ~MaterialLaw() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "material law";
    }

    /** Read this law's parameters from its own subsection (already entered). */
    virtual void
    parse_parameters(ParameterHandler &prm) = 0;

    virtual Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim>        &fields) const = 0;

    virtual SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(const SymmetricTensor<2, dim, Number> &C,
                           const MaterialPointFields<dim> &fields) const = 0;

    virtual SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim>        &fields) const = 0;

    /**
     * S and CC together; laws override this when sharing intermediate
     * results pays off. This is what the element kernels call.
     */
    virtual void
    stress_and_tangent(const SymmetricTensor<2, dim, Number> &C,
                       const MaterialPointFields<dim>        &fields,
                       SymmetricTensor<2, dim, Number>       &S,
                       SymmetricTensor<4, dim, Number>       &CC) const
    {
      S  = second_piola_kirchhoff(C, fields);
      CC = material_tangent(C, fields);
    }

    /**
     * A representative small-strain shear modulus in MPa, used to scale
     * penalty parameters (contact) and for diagnostics.
     */
    virtual double
    reference_shear_modulus(const MaterialPointFields<dim> &fields) const = 0;

    /** A representative small-strain bulk modulus in MPa. */
    virtual double
    reference_bulk_modulus(const MaterialPointFields<dim> &fields) const = 0;
  };

  /** The two factories of a law: in double and in the AD number type. */
  struct MaterialLawFactories
  {
    std::function<std::unique_ptr<MaterialLaw<3>>()>           create;
    std::function<std::unique_ptr<MaterialLaw<3, ADNumber>>()> create_ad;
  };

  /** The registry of material laws (modules/core/plugins.h). */
  using MaterialLawList =
    plugins::PluginList<MaterialLaw<3>, MaterialLawFactories>;

  /**
   * Typed access to MaterialLawList: selection pattern, declaration of every
   * law's parameters (one subsection per law, named after it, inside the
   * current subsection) and creation with the parameters parsed.
   */
  template <int dim>
  class MaterialLawFactory
  {
    static_assert(dim == 3, "Material laws are registered for dim = 3.");

  public:
    /** Sorted names joined by '|', for Patterns::Selection. */
    static std::string
    pattern_names()
    {
      return MaterialLawList::pattern();
    }

    /** Sorted names of the registered laws. */
    static std::vector<std::string>
    names()
    {
      return MaterialLawList::names();
    }

    /** Declare, in the current subsection, one subsection per registered law.
     */
    static void
    declare_parameters(ParameterHandler &prm)
    {
      MaterialLawList::declare_parameters_in_subsections(prm);
    }

    /** Create law @p name and parse its subsection in the current subsection of @p prm. */
    static std::unique_ptr<MaterialLaw<dim>>
    create(const std::string &name, ParameterHandler &prm);

    static std::unique_ptr<MaterialLaw<dim, ADNumber>>
    create_ad(const std::string &name, ParameterHandler &prm);
  };
} // namespace evar

/**
 * Register a material law class template Law<dim, Number> (derived from
 * MaterialLaw<dim, Number>, with a static
 * declare_parameters(ParameterHandler&))
 * under @p name. Put it at the bottom of the law's .cc file, inside namespace evar.
 */
#define EVAR_REGISTER_MATERIAL_LAW(Law, name, description)                    \
  namespace                                                                   \
  {                                                                           \
    const ::evar::plugins::RegisterHelper<::evar::MaterialLawList>            \
      evar_material_law_registration_##Law(                                   \
        name,                                                                 \
        description,                                                          \
        &Law<3, double>::declare_parameters,                                  \
        ::evar::MaterialLawFactories{                                         \
          []() -> std::unique_ptr<::evar::MaterialLaw<3>> {                   \
            return std::make_unique<Law<3, double>>();                        \
          },                                                                  \
          []() -> std::unique_ptr<::evar::MaterialLaw<3, ::evar::ADNumber>> { \
            return std::make_unique<Law<3, ::evar::ADNumber>>();              \
          }});                                                                \
  }
