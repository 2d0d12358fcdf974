// Intraluminal thrombus (ILT): Gasser's law with a stiffness graded through
// the thrombus thickness, METHOD (E20), plus the Ogden volumetric term (E16).
#include <materials/ilt_stiffness.h>
#include <materials/isochoric_invariants.h>
#include <materials/ogden_volumetric.h>
#include <modules/core/material_law.h>
#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  /**
   * \f$\Psi = c_{ILT}(\bar I_1^2 - 2\bar I_2 - 3) + \Psi_{vol}\f$ (E20).
   * Since \f$I_1^2 - 2I_2 = \mathrm{tr}(C^2)\f$ the isochoric part is
   * \f$c_{ILT}(Y - 3)\f$ with \f$Y = J^{-4/3}\mathrm{tr}(C^2)\f$, which is what
   * stress and tangent use (strain_energy() keeps the literal form, so the
   * AD test checks the simplification):
   * \f$\partial Y/\partial C = 2J^{-4/3}C - \tfrac23 Y C^{-1} =: G\f$,
   * \f$\partial^2 Y/\partial C^2 = 2J^{-4/3}\mathbb{I} - \tfrac23(G\otimes
   * C^{-1}
   * + C^{-1}\otimes G) - \tfrac49 Y C^{-1}\otimes C^{-1} + \tfrac23 Y
   * C^{-1}\odot C^{-1}\f$. c_ILT from MaterialPointFields::ilt_relative_depth
   * by ilt_stiffness(). Small-strain shear modulus 8 c_ILT.
   */
  template <int dim, typename Number>
  class GasserILT : public MaterialLaw<dim, Number>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "c luminal",
        "0.00262",
        Patterns::Double(0.),
        "c_ILT at the luminal ILT surface (relative depth 0), (E20). "
        "Units: MPa. Range: > 0. Published: 2.62 kPa.");
      prm.declare_entry(
        "c medial",
        "0.00198",
        Patterns::Double(0.),
        "c_ILT in the middle of the ILT (relative depth 0.5), (E20). "
        "Units: MPa. Range: > 0. Published: 1.98 kPa.");
      prm.declare_entry(
        "c abluminal",
        "0.00173",
        Patterns::Double(0.),
        "c_ILT at the abluminal ILT surface (relative depth 1), (E20). "
        "Units: MPa. Range: > 0. Published: 1.73 kPa.");
      prm.declare_entry(
        "Bulk modulus",
        "1.041",
        Patterns::Double(0.),
        "Bulk modulus K of the volumetric term (E16), one value through "
        "the ILT thickness. Units: MPa. Range: > 0. Not published; "
        "default from a Poisson ratio of 0.49 against the stiffest "
        "(luminal) small-strain shear modulus 8 c_lum = 0.02096 MPa: "
        "K = 2 mu (1 + nu)/(3 (1 - 2 nu)) = 1.041 MPa (nu is then "
        "slightly above 0.49 in the softer medial and abluminal layers).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      c_lum = prm.get_double("c luminal");
      c_med = prm.get_double("c medial");
      c_abl = prm.get_double("c abluminal");
      K     = prm.get_double("Bulk modulus");
      AssertThrow(
        c_lum > 0. && c_med > 0. && c_abl > 0.,
        ExcMessage("Gasser ILT: 'c luminal', 'c medial' and 'c abluminal' must "
                   "all be greater than zero (MPa)."));
      AssertThrow(
        K > 0.,
        ExcMessage(
          "Gasser ILT: 'Bulk modulus' must be greater than zero (MPa)."));
    }

    Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim>        &fields) const override
    {
      using std::pow;
      using std::sqrt;
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1   = kin.bar_I1();
      const Number                           tr1  = trace(C);
      const Number                           tr2  = C * C;
      const Number                           Jm43 = kin.Jm23 * kin.Jm23;
      const Number                           I2 = Jm43 * (tr1 * tr1 - tr2) / 2.;
      return c_ilt(fields) * (I1 * I1 - 2. * I2 - 3.) +
             OgdenVolumetric::energy(K, Number(sqrt(kin.J2)));
    }

    SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(
      const SymmetricTensor<2, dim, Number> &C,
      const MaterialPointFields<dim>        &fields) const override
    {
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           Jm43 = kin.Jm23 * kin.Jm23;
      const Number                           Y    = Jm43 * (C * C);
      const Number                           f    = 2. * c_ilt(fields);
      return f * first_derivative(kin, Jm43, Y) +
             OgdenVolumetric::stress(K, kin.J2, kin.Cinv);
    }

    SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim> &fields) const override
    {
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           Jm43 = kin.Jm23 * kin.Jm23;
      const Number                           Y    = Jm43 * (C * C);
      const SymmetricTensor<2, dim, Number>  G = first_derivative(kin, Jm43, Y);
      const double                           f = 4. * c_ilt(fields);
      return f * second_derivative(kin, Jm43, Y, G) +
             OgdenVolumetric::tangent(K, kin.J2, kin.Cinv);
    }

    void
    stress_and_tangent(const SymmetricTensor<2, dim, Number> &C,
                       const MaterialPointFields<dim>        &fields,
                       SymmetricTensor<2, dim, Number>       &S,
                       SymmetricTensor<4, dim, Number>       &CC) const override
    {
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           Jm43 = kin.Jm23 * kin.Jm23;
      const Number                           Y    = Jm43 * (C * C);
      const SymmetricTensor<2, dim, Number>  G = first_derivative(kin, Jm43, Y);
      const double                           c = c_ilt(fields);
      S  = (2. * c) * G + OgdenVolumetric::stress(K, kin.J2, kin.Cinv);
      CC = (4. * c) * second_derivative(kin, Jm43, Y, G) +
           OgdenVolumetric::tangent(K, kin.J2, kin.Cinv);
    }

    double
    reference_shear_modulus(
      const MaterialPointFields<dim> &fields) const override
    {
      return 8. * c_ilt(fields);
    }

    double
    reference_bulk_modulus(const MaterialPointFields<dim> &) const override
    {
      return K;
    }

  private:
    double
    c_ilt(const MaterialPointFields<dim> &fields) const
    {
      return ilt_stiffness(fields.ilt_relative_depth, c_lum, c_med, c_abl);
    }

    static SymmetricTensor<2, dim, Number>
    first_derivative(const IsochoricKinematics<dim, Number> &kin,
                     const Number                           &Jm43,
                     const Number                           &Y)
    {
      const Number f1 = 2. * Jm43;
      const Number f2 = (-2. / 3.) * Y;
      return f1 * kin.C + f2 * kin.Cinv;
    }

    static SymmetricTensor<4, dim, Number>
    second_derivative(const IsochoricKinematics<dim, Number> &kin,
                      const Number                           &Jm43,
                      const Number                           &Y,
                      const SymmetricTensor<2, dim, Number>  &G)
    {
      const Number                          f1 = 2. * Jm43;
      const Number                          f2 = (-4. / 9.) * Y;
      const Number                          f3 = (2. / 3.) * Y;
      const SymmetricTensor<4, dim, Number> II = identity_tensor<dim, Number>();
      return f1 * II -
             (2. / 3.) *
               (outer_product(G, kin.Cinv) + outer_product(kin.Cinv, G)) +
             f2 * outer_product(kin.Cinv, kin.Cinv) +
             f3 * symmetric_product(kin.Cinv);
    }

    double c_lum = 0.00262;
    double c_med = 0.00198;
    double c_abl = 0.00173;
    double K     = 1.041;
  };

  EVAR_REGISTER_MATERIAL_LAW(
    GasserILT,
    "Gasser ILT",
    "Intraluminal thrombus, METHOD (E20)+(E16): Gasser, stiffness "
    "interpolated through the thickness from the ILT relative depth.")
} // namespace evar
