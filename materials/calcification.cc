// Calcification superposed on a vessel law, METHOD (E21).
#include <materials/composite_law.h>
#include <materials/cosine_ramp.h>
#include <materials/isochoric_invariants.h>
#include <materials/ogden_volumetric.h>
#include <modules/core/material_law.h>
#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  /**
   * A registered base law plus a neo-Hooke calcification term (E21):
   * \f$\hat\Psi = \Psi_{base} + c_{calc}(h)(\bar I_1 - 3)
   *   + \frac{c_{calc}(h)}{\hat c}\Psi_{vol}(\hat K)\f$,
   * \f$c_{calc}(h) = \hat c\,\mathrm{ramp}(h; h_0, h_1)\f$ (cosine ramp of
   * (E21)), h = MaterialPointFields::hounsfield. The base law keeps its own
   * volumetric term; the superposed volumetric term (E21's "+ Psi_vol") is
   * scaled with the same ramp, so that the added material has the same
   * Poisson ratio (0.49 by default) wherever it is present, and the law
   * equals the base law exactly for h <= h0. Without it the stiff
   * calcification (shear modulus up to 2 c_hat = 17.9 MPa) on a base with
   * K ~ 10 MPa would have a negative Poisson ratio.
   *
   * The base law's parameters come from its own (sibling) subsection, so the
   * calcified and the plain law share them. One variant per base law below.
   */
  template <int dim, typename Number>
  class Calcified : public MaterialLaw<dim, Number>
  {
  public:
    Calcified(const std::string &own_name, const std::string &base_name)
      : own_name(own_name)
      , base_name(base_name)
    {}

    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "c hat",
        "8.929",
        Patterns::Double(0.),
        "Calcification stiffness c_hat of (E21), reached for h >= h1. "
        "Units: MPa. Range: > 0. Published: 8929.0 kPa.");
      prm.declare_entry(
        "h0",
        "130",
        Patterns::Double(),
        "Hounsfield value h0 below which no calcification is added (E21). "
        "Units: HU. Range: < h1. Not published; default 130 HU, the "
        "calcium threshold of the Agatston score (Agatston et al., "
        "J Am Coll Cardiol 15:827, 1990).");
      prm.declare_entry(
        "h1",
        "400",
        Patterns::Double(),
        "Hounsfield value h1 from which the full stiffness c_hat is used "
        "(E21). Units: HU. Range: > h0. Not published; default 400 HU, "
        "where the Agatston density weight reaches its maximum (factor 4 "
        "for >= 400 HU).");
      prm.declare_entry(
        "Bulk modulus",
        "886.9",
        Patterns::Double(0.),
        "Bulk modulus K_hat of the superposed volumetric term (E16) at "
        "full calcification, scaled by c_calc(h)/c_hat. Units: MPa. "
        "Range: > 0. Not published; default from a Poisson ratio of 0.49 "
        "against the shear modulus 2 c_hat = 17.858 MPa: "
        "K = 2 mu (1 + nu)/(3 (1 - 2 nu)) = 886.9 MPa.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      c_hat = prm.get_double("c hat");
      h0    = prm.get_double("h0");
      h1    = prm.get_double("h1");
      K_hat = prm.get_double("Bulk modulus");
      AssertThrow(c_hat > 0.,
                  ExcMessage("Calcification (" + own_name +
                             "): 'c hat' must be greater than zero (MPa)."));
      AssertThrow(h0 < h1,
                  ExcMessage("Calcification (" + own_name +
                             "): 'h0' must be smaller than 'h1' (HU)."));
      AssertThrow(K_hat > 0.,
                  ExcMessage(
                    "Calcification (" + own_name +
                    "): 'Bulk modulus' must be greater than zero (MPa)."));
      base = create_sibling_law<dim, Number>(own_name, base_name, prm);
    }

    /** c_calc(h) of (E21) in MPa. */
    double
    c_calc(const MaterialPointFields<dim> &fields) const
    {
      return c_hat * cosine_ramp(fields.hounsfield, h0, h1);
    }

    Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim>        &fields) const override
    {
      using std::sqrt;
      Number       psi = base->strain_energy(C, fields);
      const double cc  = c_calc(fields);
      if (cc > 0.)
        {
          const IsochoricKinematics<dim, Number> kin(C);
          psi +=
            cc * (kin.bar_I1() - 3.) +
            OgdenVolumetric::energy(K_hat * cc / c_hat, Number(sqrt(kin.J2)));
        }
      return psi;
    }

    SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(
      const SymmetricTensor<2, dim, Number> &C,
      const MaterialPointFields<dim>        &fields) const override
    {
      SymmetricTensor<2, dim, Number> S =
        base->second_piola_kirchhoff(C, fields);
      const double cc = c_calc(fields);
      if (cc > 0.)
        {
          const IsochoricKinematics<dim, Number> kin(C);
          const Number                           I1 = kin.bar_I1();
          S +=
            (2. * cc) *
              kin.first_derivative(unit_symmetric_tensor<dim, Number>(), I1) +
            OgdenVolumetric::stress(K_hat * cc / c_hat, kin.J2, kin.Cinv);
        }
      return S;
    }

    SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim> &fields) const override
    {
      SymmetricTensor<4, dim, Number> CC = base->material_tangent(C, fields);
      add_calcification(C, fields, nullptr, &CC);
      return CC;
    }

    void
    stress_and_tangent(const SymmetricTensor<2, dim, Number> &C,
                       const MaterialPointFields<dim>        &fields,
                       SymmetricTensor<2, dim, Number>       &S,
                       SymmetricTensor<4, dim, Number>       &CC) const override
    {
      base->stress_and_tangent(C, fields, S, CC);
      add_calcification(C, fields, &S, &CC);
    }

    double
    reference_shear_modulus(
      const MaterialPointFields<dim> &fields) const override
    {
      return base->reference_shear_modulus(fields) + 2. * c_calc(fields);
    }

    double
    reference_bulk_modulus(
      const MaterialPointFields<dim> &fields) const override
    {
      return base->reference_bulk_modulus(fields) +
             K_hat * c_calc(fields) / c_hat;
    }

  private:
    void
    add_calcification(const SymmetricTensor<2, dim, Number> &C,
                      const MaterialPointFields<dim>        &fields,
                      SymmetricTensor<2, dim, Number>       *S,
                      SymmetricTensor<4, dim, Number>       *CC) const
    {
      const double cc = c_calc(fields);
      if (!(cc > 0.))
        return;
      const IsochoricKinematics<dim, Number> kin(C);
      const Number                           I1 = kin.bar_I1();
      const SymmetricTensor<2, dim, Number>  G1 =
        kin.first_derivative(unit_symmetric_tensor<dim, Number>(), I1);
      const double K = K_hat * cc / c_hat;
      if (S)
        *S += (2. * cc) * G1 + OgdenVolumetric::stress(K, kin.J2, kin.Cinv);
      if (CC)
        {
          const SymmetricTensor<2, dim, Number> X = cc * G1;
          const Number                          P = cc * I1;
          *CC += kin.first_order_tangent(X, P, K);
        }
    }

    std::string                               own_name;
    std::string                               base_name;
    std::unique_ptr<MaterialLaw<dim, Number>> base;
    double                                    c_hat = 8.929;
    double                                    h0    = 130.;
    double                                    h1    = 400.;
    double                                    K_hat = 886.9;
  };

  /** Calcification (E21) on the blended vessel wall (E19). */
  template <int dim, typename Number>
  class CalcifiedWall : public Calcified<dim, Number>
  {
  public:
    CalcifiedWall()
      : Calcified<dim, Number>("calcified blended wall", "blended wall")
    {}
  };

  /** Calcification (E21) on the intraluminal thrombus (E20). */
  template <int dim, typename Number>
  class CalcifiedILT : public Calcified<dim, Number>
  {
  public:
    CalcifiedILT()
      : Calcified<dim, Number>("calcified Gasser ILT", "Gasser ILT")
    {}
  };

  EVAR_REGISTER_MATERIAL_LAW(
    CalcifiedWall,
    "calcified blended wall",
    "METHOD (E21) on (E19): blended wall plus c_calc(h) (bar-I1 - 3) "
    "with the Hounsfield cosine ramp; wall parameters from 'blended wall'.")
  EVAR_REGISTER_MATERIAL_LAW(
    CalcifiedILT,
    "calcified Gasser ILT",
    "METHOD (E21) on (E20): Gasser ILT plus c_calc(h) (bar-I1 - 3) with "
    "the Hounsfield cosine ramp; ILT parameters from 'Gasser ILT'.")
} // namespace evar
