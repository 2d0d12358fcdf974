// Compressible neo-Hooke law of stent and graft, METHOD (E15).
#include <modules/core/material_law.h>
#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  /**
   * \f$\Psi = \frac{c}{\beta}(J^{-2\beta} - 1) + c(I_1 - 3)\f$ (E15), with
   * \f$S = 2c(I - J^{-2\beta} C^{-1})\f$ and
   * \f$\mathbb{C} = 4cJ^{-2\beta}(\beta C^{-1}\otimes C^{-1} + C^{-1}\odot
   * C^{-1})\f$. Small-strain shear modulus 2c, Poisson ratio beta/(1 + 2 beta).
   */
  template <int dim, typename Number>
  class CompressibleNeoHooke : public MaterialLaw<dim, Number>
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "c",
        "50.0",
        Patterns::Double(0.),
        "Material constant c of (E15), half the small-strain shear "
        "modulus. Units: MPa. Range: > 0. Published: stent 40.4e3 "
        "(40.4 GPa), graft 50.0 (0.050 GPa).");
      prm.declare_entry(
        "beta",
        "2.625",
        Patterns::Double(0.),
        "Volumetric exponent beta of (E15); Poisson ratio "
        "beta/(1 + 2 beta). Dimensionless. Range: > 0. Published: "
        "stent 0.75, graft 2.625.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      c    = prm.get_double("c");
      beta = prm.get_double("beta");
      AssertThrow(
        c > 0., ExcMessage("Neo-Hooke: 'c' must be greater than zero (MPa)."));
      AssertThrow(beta > 0.,
                  ExcMessage("Neo-Hooke: 'beta' must be greater than zero."));
    }

    Number
    strain_energy(const SymmetricTensor<2, dim, Number> &C,
                  const MaterialPointFields<dim> &) const override
    {
      using std::pow;
      using std::sqrt;
      const Number J = sqrt(determinant(C));
      return c / beta * (pow(J, -2. * beta) - 1.) +
             c * (trace(C) - double(dim));
    }

    SymmetricTensor<2, dim, Number>
    second_piola_kirchhoff(const SymmetricTensor<2, dim, Number> &C,
                           const MaterialPointFields<dim> &) const override
    {
      using std::pow;
      using std::sqrt;
      const Number J    = sqrt(determinant(C));
      const Number Jpow = pow(J, -2. * beta);
      return 2. * c * (unit_symmetric_tensor<dim, Number>() - Jpow * invert(C));
    }

    SymmetricTensor<4, dim, Number>
    material_tangent(const SymmetricTensor<2, dim, Number> &C,
                     const MaterialPointFields<dim> &) const override
    {
      using std::pow;
      using std::sqrt;
      const Number                          J    = sqrt(determinant(C));
      const SymmetricTensor<2, dim, Number> Cinv = invert(C);
      const Number                          f    = 4. * c * pow(J, -2. * beta);
      return f * (beta * outer_product(Cinv, Cinv) + symmetric_product(Cinv));
    }

    double
    reference_shear_modulus(const MaterialPointFields<dim> &) const override
    {
      return 2. * c;
    }

    double
    reference_bulk_modulus(const MaterialPointFields<dim> &) const override
    {
      return 4. * c * beta + 4. * c / 3.;
    }

  private:
    double c    = 50.;
    double beta = 2.625;
  };

  EVAR_REGISTER_MATERIAL_LAW(
    CompressibleNeoHooke,
    "neo-Hooke",
    "Compressible neo-Hooke law of METHOD (E15): stent and graft.")
} // namespace evar
