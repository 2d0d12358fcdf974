// Vessel wall blended between healthy and aneurysmatic laws by the local
// vessel diameter, METHOD (E19).
#include <materials/composite_law.h>
#include <modules/core/material_law.h>

namespace evar
{
  /**
   * \f$\Psi_{wall} = (1 - \lambda)\Psi_{AA} + \lambda\Psi_{AAA}\f$ (E19), and
   * so S and CC, with lambda = MaterialPointFields::blend_weight in [0, 1]
   * (computed at set-up from the local diameter by diameter_blend_weight(),
   * materials/cosine_ramp.h). The two laws are registered laws read from
   * their own (sibling) parameter subsections; by default "GOH healthy wall"
   * (E17) and "Raghavan-Vorp AAA wall" (E18), each with its Ogden volumetric
   * term (E16), so the bulk modulus is blended as well.
   */
  template <int dim, typename Number>
  class BlendedWall : public MaterialLaw<dim, Number>
  {
  public:
    static constexpr const char *name = "blended wall";

    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Healthy wall law",
        "GOH healthy wall",
        Patterns::Anything(),
        "Registered material law of the healthy wall (lambda = 0), "
        "parameters from its own subsection. Default: the GOH law (E17).");
      prm.declare_entry(
        "Aneurysmatic wall law",
        "Raghavan-Vorp AAA wall",
        Patterns::Anything(),
        "Registered material law of the aneurysmatic wall (lambda = 1), "
        "parameters from its own subsection. Default: Raghavan-Vorp (E18).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      healthy =
        create_sibling_law<dim, Number>(name, prm.get("Healthy wall law"), prm);
      aneurysmatic =
        create_sibling_law<dim, Number>(name,
                                        prm.get("Aneurysmatic wall law"),
                                        prm);
    }

    Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim>        &fields) const override
    {
      const double l   = weight(fields);
      Number       psi = 0.;
      if (l < 1.)
        psi += (1. - l) * healthy->strain_energy(C, fields);
      if (l > 0.)
        psi += l * aneurysmatic->strain_energy(C, fields);
      return psi;
    }

    SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(
      const SymmetricTensor<2, dim, Number> &C,
      const MaterialPointFields<dim>        &fields) const override
    {
      const double                    l = weight(fields);
      SymmetricTensor<2, dim, Number> S;
      if (l < 1.)
        S += (1. - l) * healthy->second_piola_kirchhoff(C, fields);
      if (l > 0.)
        S += l * aneurysmatic->second_piola_kirchhoff(C, fields);
      return S;
    }

    SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim> &fields) const override
    {
      const double                    l = weight(fields);
      SymmetricTensor<4, dim, Number> CC;
      if (l < 1.)
        CC += (1. - l) * healthy->material_tangent(C, fields);
      if (l > 0.)
        CC += l * aneurysmatic->material_tangent(C, fields);
      return CC;
    }

    void
    stress_and_tangent(const SymmetricTensor<2, dim, Number> &C,
                       const MaterialPointFields<dim>        &fields,
                       SymmetricTensor<2, dim, Number>       &S,
                       SymmetricTensor<4, dim, Number>       &CC) const override
    {
      const double l = weight(fields);
      S              = SymmetricTensor<2, dim, Number>();
      CC             = SymmetricTensor<4, dim, Number>();
      SymmetricTensor<2, dim, Number> S_part;
      SymmetricTensor<4, dim, Number> CC_part;
      if (l < 1.)
        {
          healthy->stress_and_tangent(C, fields, S_part, CC_part);
          S += (1. - l) * S_part;
          CC += (1. - l) * CC_part;
        }
      if (l > 0.)
        {
          aneurysmatic->stress_and_tangent(C, fields, S_part, CC_part);
          S += l * S_part;
          CC += l * CC_part;
        }
    }

    double
    reference_shear_modulus(
      const MaterialPointFields<dim> &fields) const override
    {
      const double l = weight(fields);
      return (1. - l) * healthy->reference_shear_modulus(fields) +
             l * aneurysmatic->reference_shear_modulus(fields);
    }

    double
    reference_bulk_modulus(
      const MaterialPointFields<dim> &fields) const override
    {
      const double l = weight(fields);
      return (1. - l) * healthy->reference_bulk_modulus(fields) +
             l * aneurysmatic->reference_bulk_modulus(fields);
    }

  private:
    static double
    weight(const MaterialPointFields<dim> &fields)
    {
      const double l = fields.blend_weight;
      AssertThrow(l >= 0. && l <= 1.,
                  ExcMessage("Blended wall (E19): blend weight " +
                             std::to_string(l) +
                             " outside [0, 1]; check the blend-weight field."));
      return l;
    }

    std::unique_ptr<MaterialLaw<dim, Number>> healthy;
    std::unique_ptr<MaterialLaw<dim, Number>> aneurysmatic;
  };

  EVAR_REGISTER_MATERIAL_LAW(
    BlendedWall,
    "blended wall",
    "Vessel wall, METHOD (E19): (1 - lambda) healthy + lambda "
    "aneurysmatic law, lambda = blend weight of the material point.")
} // namespace evar
