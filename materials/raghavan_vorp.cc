// Aneurysmatic (AAA) wall: Raghavan-Vorp law, METHOD (E18), plus the Ogden
// volumetric term (E16).
#include <materials/isochoric_invariants.h>
#include <materials/ogden_volumetric.h>
#include <modules/core/material_law.h>
#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  /**
   * \f$\Psi = a(\bar I_1 - 3) + b(\bar I_1 - 3)^2 + \Psi_{vol}\f$ (E18), with
   * \f$S = 2\Psi_1\,\partial\bar I_1/\partial C + S_{vol}\f$,
   * \f$\Psi_1 = a + 2b(\bar I_1 - 3)\f$. Small-strain shear modulus 2a.
   */
  template <int dim, typename Number>
  class RaghavanVorp : public MaterialLaw<dim, Number>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "a",
        "0.174",
        Patterns::Double(0.),
        "Linear constant a of (E18); small-strain shear modulus 2 a. "
        "Units: MPa. Range: > 0. Published: 174.0 kPa.");
      prm.declare_entry(
        "b",
        "1.881",
        Patterns::Double(0.),
        "Quadratic constant b of (E18). Units: MPa. Range: >= 0. "
        "Published: 1881.0 kPa.");
      prm.declare_entry(
        "Bulk modulus",
        "17.28",
        Patterns::Double(0.),
        "Bulk modulus K of the volumetric term (E16). Units: MPa. "
        "Range: > 0. Not published; default from a Poisson ratio of "
        "0.49 against the shear modulus 2 a = 0.348 MPa: "
        "K = 2 mu (1 + nu)/(3 (1 - 2 nu)) = 17.28 MPa.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      a = prm.get_double("a");
      b = prm.get_double("b");
      K = prm.get_double("Bulk modulus");
      AssertThrow(
        a > 0.,
        ExcMessage(
          "Raghavan-Vorp AAA wall: 'a' must be greater than zero (MPa)."));
      AssertThrow(b >= 0.,
                  ExcMessage(
                    "Raghavan-Vorp AAA wall: 'b' must not be negative (MPa)."));
      AssertThrow(
        K > 0.,
        ExcMessage(
          "Raghavan-Vorp AAA wall: 'Bulk modulus' must be greater than zero (MPa)."));
    }

    Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim> &) const override
    {
      using std::sqrt;
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           x = kin.bar_I1() - 3.;
      return a * x + b * x * x +
             OgdenVolumetric::energy(K, Number(sqrt(kin.J2)));
    }

    SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(const SymmetricTensor<2, dim, Number> &C,
                           const MaterialPointFields<dim> &) const override
    {
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1 = kin.bar_I1();
      const Number                           f  = 2. * (a + 2. * b * (I1 - 3.));
      return f *
               kin.first_derivative(unit_symmetric_tensor<dim, Number>(), I1) +
             OgdenVolumetric::stress(K, kin.J2, kin.Cinv);
    }

    SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim> &) const override
    {
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1 = kin.bar_I1();
      const SymmetricTensor<2, dim, Number>  G1 =
        kin.first_derivative(unit_symmetric_tensor<dim, Number>(), I1);
      const Number f1  = 4. * (a + 2. * b * (I1 - 3.));
      const double f11 = 8. * b;
      return f11 * outer_product(G1, G1) + f1 * kin.second_derivative(G1, I1) +
             OgdenVolumetric::tangent(K, kin.J2, kin.Cinv);
    }

    void
    stress_and_tangent(const SymmetricTensor<2, dim, Number> &C,
                       const MaterialPointFields<dim> &,
                       SymmetricTensor<2, dim, Number> &S,
                       SymmetricTensor<4, dim, Number> &CC) const override
    {
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1 = kin.bar_I1();
      const SymmetricTensor<2, dim, Number>  G1 =
        kin.first_derivative(unit_symmetric_tensor<dim, Number>(), I1);
      const Number                          psi_1 = a + 2. * b * (I1 - 3.);
      const Number                          f1    = 2. * psi_1;
      const double                          f11   = 8. * b;
      const SymmetricTensor<2, dim, Number> X     = psi_1 * G1;
      const Number                          P     = psi_1 * I1;
      S  = f1 * G1 + OgdenVolumetric::stress(K, kin.J2, kin.Cinv);
      CC = f11 * outer_product(G1, G1) + kin.first_order_tangent(X, P, K);
    }

    double
    reference_shear_modulus(const MaterialPointFields<dim> &) const override
    {
      return 2. * a;
    }

    double
    reference_bulk_modulus(const MaterialPointFields<dim> &) const override
    {
      return K;
    }

  private:
    double a = 0.174;
    double b = 1.881;
    double K = 17.28;
  };

  EVAR_REGISTER_MATERIAL_LAW(
    RaghavanVorp,
    "Raghavan-Vorp AAA wall",
    "Aneurysmatic wall, METHOD (E18)+(E16): Raghavan-Vorp, isotropic.")
} // namespace evar
