// Healthy aortic wall: Gasser-Ogden-Holzapfel law with two dispersed fibre
// families, METHOD (E17), plus the Ogden volumetric term (E16).
#include <materials/isochoric_invariants.h>
#include <materials/ogden_volumetric.h>
#include <modules/core/material_law.h>
#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  /**
   * \f$\Psi = c(\bar I_1 - 3) + \frac{k_1}{2k_2}\sum_{i=4,6}
   * \left(e^{k_2 E_i^2} - 1\right) + \Psi_{vol}\f$,
   * \f$E_i = \kappa\bar I_1 + (1 - 3\kappa)\bar I_i - 1\f$ (E17), with
   * \f$\bar I_i = J^{-2/3} a_i\cdot C a_i\f$ for the two reference fibre
   * directions a_i of MaterialPointFields::fibre_directions.
   *
   * Tension-only switch, parameter "Fibre tension criterion":
   * - "isochoric fibre stretch" (default, METHOD (E17)): the term of family i
   *   is present only where \f$\bar I_i > 1\f$. With kappa > 0 the fibre
   *   energy is not zero at \f$\bar I_i = 1\f$ (E_i = kappa(bar-I1 - 3) >= 0),
   *   so energy and stress jump there (by 2 k1 E_i exp(k2 E_i^2) (kappa
   *   d bar-I1/dC + (1 - 3 kappa) d bar-I_i/dC) in S);
   * - "fibre strain": present only where E_i > 0 (Macaulay bracket on E_i);
   *   energy and stress are continuous, the tangent jumps; with dispersion
   *   a shortened family can then contribute when bar-I1 is large (see
   *   Holzapfel and Ogden, "On the tension-compression switch in soft fibrous
   *   solids", Eur J Mech A/Solids 49, 2015, for this trade-off).
   *
   * At C = I the fibres are off, so the small-strain shear modulus is 2c.
   */
  template <int dim, typename Number>
  class HolzapfelGasserOgden : public MaterialLaw<dim, Number>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "c",
        "0.1009",
        Patterns::Double(0.),
        "Matrix (neo-Hooke) constant c_AA of (E17); small-strain "
        "shear modulus of the matrix 2 c. Units: MPa. Range: > 0. "
        "Published: 100.9 kPa.");
      prm.declare_entry("k1",
                        "4.070",
                        Patterns::Double(0.),
                        "Fibre stiffness k1 of (E17). Units: MPa. Range: >= 0 "
                        "(0 = no fibres). Published: 4070.0 kPa.");
      prm.declare_entry(
        "k2",
        "166.5",
        Patterns::Double(0.),
        "Fibre exponential constant k2 of (E17). Dimensionless. "
        "Range: > 0. Published: 166.5.");
      prm.declare_entry(
        "kappa",
        "0.16",
        Patterns::Double(0., 1. / 3.),
        "Fibre dispersion kappa of (E17): 0 aligned fibres, 1/3 "
        "isotropic distribution. Dimensionless. Range: [0, 1/3]. "
        "Published: 0.16.");
      prm.declare_entry(
        "Fibre tension criterion",
        "isochoric fibre stretch",
        Patterns::Selection("isochoric fibre stretch|fibre strain"),
        "Where a fibre family carries load (E17): 'isochoric fibre "
        "stretch' = only where bar-I_i > 1 (METHOD; stress jumps at "
        "the switch when kappa > 0), 'fibre strain' = only where "
        "E_i = kappa bar-I1 + (1 - 3 kappa) bar-I_i - 1 > 0 (continuous "
        "stress).");
      prm.declare_entry(
        "Bulk modulus",
        "10.02",
        Patterns::Double(0.),
        "Bulk modulus K of the volumetric term (E16). Units: MPa. "
        "Range: > 0. Not published; default from a Poisson ratio "
        "of 0.49 against the matrix shear modulus 2 c = 0.2018 MPa (the "
        "fibres are switched off at C = I, so this is the small-strain "
        "shear modulus): K = 2 mu (1 + nu)/(3 (1 - 2 nu)) = 10.02 MPa.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      c                = prm.get_double("c");
      k1               = prm.get_double("k1");
      k2               = prm.get_double("k2");
      kappa            = prm.get_double("kappa");
      K                = prm.get_double("Bulk modulus");
      switch_on_strain = prm.get("Fibre tension criterion") == "fibre strain";
      AssertThrow(c > 0.,
                  ExcMessage(
                    "GOH healthy wall: 'c' must be greater than zero (MPa)."));
      AssertThrow(k1 >= 0.,
                  ExcMessage(
                    "GOH healthy wall: 'k1' must not be negative (MPa)."));
      AssertThrow(k2 > 0.,
                  ExcMessage(
                    "GOH healthy wall: 'k2' must be greater than zero."));
      AssertThrow(kappa >= 0. && kappa <= 1. / 3.,
                  ExcMessage(
                    "GOH healthy wall: 'kappa' must lie in [0, 1/3]."));
      AssertThrow(
        K > 0.,
        ExcMessage(
          "GOH healthy wall: 'Bulk modulus' must be greater than zero (MPa)."));
    }

    Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim>        &fields) const override
    {
      using std::exp;
      using std::sqrt;
      check_fields(fields);
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1 = kin.bar_I1();
      Number                                 psi =
        c * (I1 - 3.) + OgdenVolumetric::energy(K, Number(sqrt(kin.J2)));
      for (const auto &a : fields.fibre_directions)
        {
          const Number I4 = kin.bar_I4(a);
          const Number E  = kappa * I1 + (1. - 3. * kappa) * I4 - 1.;
          if (fibre_active(I4, E))
            psi += k1 / (2. * k2) * (exp(k2 * E * E) - 1.);
        }
      return psi;
    }

    SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(
      const SymmetricTensor<2, dim, Number> &C,
      const MaterialPointFields<dim>        &fields) const override
    {
      SymmetricTensor<2, dim, Number> S;
      SymmetricTensor<4, dim, Number> CC;
      evaluate(C, fields, S, CC, false);
      return S;
    }

    SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim> &fields) const override
    {
      SymmetricTensor<2, dim, Number> S;
      SymmetricTensor<4, dim, Number> CC;
      evaluate(C, fields, S, CC, true);
      return CC;
    }

    void
    stress_and_tangent(const SymmetricTensor<2, dim, Number> &C,
                       const MaterialPointFields<dim>        &fields,
                       SymmetricTensor<2, dim, Number>       &S,
                       SymmetricTensor<4, dim, Number>       &CC) const override
    {
      evaluate(C, fields, S, CC, true);
    }

    double
    reference_shear_modulus(const MaterialPointFields<dim> &) const override
    {
      return 2. * c;
    }

    double
    reference_bulk_modulus(const MaterialPointFields<dim> &) const override
    {
      return K;
    }

  private:
    /** The tension-only switch (see the class documentation). */
    bool
    fibre_active(const Number &I4, const Number &E) const
    {
      return switch_on_strain ? E > 0. : I4 > 1.;
    }

    void
    check_fields(const MaterialPointFields<dim> &fields) const
    {
      AssertThrow(
        fields.fibre_directions.size() == 2,
        ExcMessage(
          "GOH healthy wall (E17) needs two fibre directions at every "
          "quadrature point (MaterialPointFields::fibre_directions), got " +
          std::to_string(fields.fibre_directions.size()) +
          ". Set up the fields with a fibre field provider."));
    }

    void
    evaluate(const SymmetricTensor<2, dim, Number> &C,
             const MaterialPointFields<dim>        &fields,
             SymmetricTensor<2, dim, Number>       &S,
             SymmetricTensor<4, dim, Number>       &CC,
             const bool                             with_tangent) const
    {
      using std::exp;
      check_fields(fields);
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1 = kin.bar_I1();
      const SymmetricTensor<2, dim, Number>  G1 =
        kin.first_derivative(unit_symmetric_tensor<dim, Number>(), I1);

      // Derivatives of the isochoric energy with respect to bar-I1 and bar-I_i;
      // X = sum_a psi_a G_a, P = sum_a psi_a bar-I_a (see IsochoricKinematics).
      Number                          psi_1  = c;
      Number                          psi_11 = 0.;
      SymmetricTensor<2, dim, Number> X;
      Number                          P = 0.;
      if (with_tangent)
        CC = SymmetricTensor<4, dim, Number>();
      const double b = 1. - 3. * kappa;
      for (const auto &a : fields.fibre_directions)
        {
          const Number I4 = kin.bar_I4(a);
          const Number E  = kappa * I1 + b * I4 - 1.;
          if (!fibre_active(I4, E))
            continue;
          AssertThrow(
            k2 * E * E < 700.,
            ExcMessage(
              "GOH healthy wall: fibre strain so large that exp(k2 E^2) "
              "overflows (fibre stretch far beyond physiological, e.g. a "
              "diverging Newton iteration or a distorted element)."));
          const Number ex    = exp(k2 * E * E);
          const Number dpsi  = k1 * E * ex; // d/dE of the fibre energy
          const Number d2psi = k1 * ex * (1. + 2. * k2 * E * E); // d^2/dE^2
          const SymmetricTensor<2, dim, Number> G4 =
            kin.first_derivative(structure_tensor<dim, Number>(a), I4);
          psi_1 += kappa * dpsi;
          const Number psi_4 = b * dpsi;
          X += psi_4 * G4;
          P += psi_4 * I4;
          if (with_tangent)
            {
              psi_11 += (kappa * kappa) * d2psi;
              const Number f14 = (4. * kappa * b) * d2psi;
              const Number f44 = (4. * b * b) * d2psi;
              CC += f14 * (outer_product(G1, G4) + outer_product(G4, G1)) +
                    f44 * outer_product(G4, G4);
            }
        }
      X += psi_1 * G1;
      P += psi_1 * I1;
      S = 2. * X + OgdenVolumetric::stress(K, kin.J2, kin.Cinv);
      if (with_tangent)
        {
          const Number f11 = 4. * psi_11;
          CC += f11 * outer_product(G1, G1) + kin.first_order_tangent(X, P, K);
        }
    }

    double c                = 0.1009;
    double k1               = 4.070;
    double k2               = 166.5;
    double kappa            = 0.16;
    double K                = 10.02;
    bool   switch_on_strain = false;
  };

  EVAR_REGISTER_MATERIAL_LAW(
    HolzapfelGasserOgden,
    "GOH healthy wall",
    "Healthy aortic wall, METHOD (E17)+(E16): Gasser-Ogden-Holzapfel "
    "with two dispersed fibre families (fibre directions from the "
    "material point fields), tension-only fibres.")
} // namespace evar
