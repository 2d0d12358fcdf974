#pragma once

#include <deal.II/base/symmetric_tensor.h>

#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  using namespace dealii;

  /**
   * Ogden-type volumetric energy of every vessel constituent (E16):
   * \f$\Psi_{vol} = \frac{K}{4}(J^2 - 2\ln J - 1)\f$, K the small-strain bulk
   * modulus in MPa (d^2 Psi_vol/dJ^2 = K at J = 1), with
   * \f$S_{vol} = \frac{K}{2}(J^2 - 1) C^{-1}\f$ and
   * \f$\mathbb{C}_{vol} = K J^2 C^{-1}\otimes C^{-1} - K(J^2 - 1) C^{-1}\odot
   * C^{-1}\f$.
   *
   * Header-only so that every law keeps its number type.
   */
  namespace OgdenVolumetric
  {
    /**
     * The default bulk modulus for a small-strain shear modulus @p mu (MPa)
     * and a Poisson ratio @p nu: K = 2 mu (1 + nu) / (3 (1 - 2 nu)); about
     * 49.7 mu for nu = 0.49 (METHOD (E16): "a Poisson ratio of about 0.49").
     */
    inline double
    bulk_modulus_from_poisson(const double mu, const double nu = 0.49)
    {
      return 2. * mu * (1. + nu) / (3. * (1. - 2. * nu));
    }

    /** Psi_vol(J) in MPa for J = sqrt(det C). */
    template <typename Number>
    Number
    energy(const double K, const Number &J)
    {
      using std::log;
      return K / 4. * (J * J - 2. * log(J) - 1.);
    }

    /** S_vol = K/2 (J^2 - 1) C^{-1}, MPa; @p J2 = det C, @p Cinv = C^{-1}. */
    template <int dim, typename Number>
    SymmetricTensor<2, dim, Number>
    stress(const double                           K,
           const Number                          &J2,
           const SymmetricTensor<2, dim, Number> &Cinv)
    {
      const Number f = K / 2. * (J2 - 1.);
      return f * Cinv;
    }

    /** CC_vol = 2 dS_vol/dC, MPa; @p J2 = det C, @p Cinv = C^{-1}. */
    template <int dim, typename Number>
    SymmetricTensor<4, dim, Number>
    tangent(const double                           K,
            const Number                          &J2,
            const SymmetricTensor<2, dim, Number> &Cinv)
    {
      const Number f1 = K * J2;
      const Number f2 = -K * (J2 - 1.);
      return f1 * outer_product(Cinv, Cinv) + f2 * symmetric_product(Cinv);
    }
  } // namespace OgdenVolumetric
} // namespace evar
