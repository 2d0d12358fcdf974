#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <modules/core/tensor_utilities.h>

#include <cmath>

namespace evar
{
  using namespace dealii;

  /**
   * Kinematic quantities of C shared by the isochoric-volumetric vessel laws
   * (METHOD section 3): J = sqrt(det C), C^{-1}, J^{-2/3}, and the first
   * and second derivatives of the isochoric invariants with respect to C:
   *
   * for \f$\bar I = J^{-2/3} X(C)\f$ with X linear in C and dX/dC = A
   * (A = I for bar-I1, A = a (x) a for bar-I4):
   * \f$\partial\bar I/\partial C = J^{-2/3}(A - \tfrac{X}{3}C^{-1})\f$ and
   * \f$\partial^2\bar I/\partial C^2 = -\tfrac13(G\otimes C^{-1} +
   * C^{-1}\otimes G)
   *   - \tfrac19\bar I\,C^{-1}\otimes C^{-1} + \tfrac13\bar I\,C^{-1}\odot
   * C^{-1}\f$.
   *
   * A law with \f$\Psi(\bar I_a)\f$ then has
   * \f$S = 2\sum_a \Psi_a G_a\f$ and
   * \f$\mathbb{C} = 4\sum_{a,b}\Psi_{ab} G_a\otimes G_b + 4\sum_a \Psi_a
   * H_a\f$.
   */
  template <int dim, typename Number>
  struct IsochoricKinematics
  {
    explicit IsochoricKinematics(const SymmetricTensor<2, dim, Number> &C)
      : C(C)
      , J2(determinant(C))
      , Cinv(invert(C))
    {
      using std::pow;
      Jm23 = pow(J2, -1. / 3.);
    }

    /** bar-I1 = J^{-2/3} tr C. */
    Number
    bar_I1() const
    {
      const Number I1 = trace(C);
      return Jm23 * I1;
    }

    /** bar-I4 = J^{-2/3} a.C a for a unit reference fibre direction a. */
    Number
    bar_I4(const Tensor<1, dim> &a) const
    {
      Number s = 0.;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          s += a[i] * C[i][j] * a[j];
      return Jm23 * s;
    }

    /** d bar-I/dC for dX/dC = A and bar-I = J^{-2/3} X. */
    SymmetricTensor<2, dim, Number>
    first_derivative(const SymmetricTensor<2, dim, Number> &A,
                     const Number                          &bar_I) const
    {
      const Number f = -bar_I / 3.;
      return Jm23 * A + f * Cinv;
    }

    /** d^2 bar-I/dC^2 given G = d bar-I/dC (see class documentation). */
    SymmetricTensor<4, dim, Number>
    second_derivative(const SymmetricTensor<2, dim, Number> &G,
                      const Number                          &bar_I) const
    {
      const Number f1 = -bar_I / 9.;
      const Number f2 = bar_I / 3.;
      return (-1. / 3.) * (outer_product(G, Cinv) + outer_product(Cinv, G)) +
             f1 * outer_product(Cinv, Cinv) + f2 * symmetric_product(Cinv);
    }

    /**
     * The tangent terms without second derivatives of Psi, summed over the
     * invariants, plus the Ogden volumetric tangent (E16) with bulk modulus
     * @p K, in one pass (one C^{-1} (.) C^{-1}):
     * \f$4\sum_a\Psi_a H_a + \mathbb{C}_{vol} = -\tfrac43(X\otimes C^{-1}
     * + C^{-1}\otimes X) + (K J^2 - \tfrac49 P) C^{-1}\otimes C^{-1}
     * + (\tfrac43 P - K(J^2 - 1)) C^{-1}\odot C^{-1}\f$
     * with \f$X = \sum_a\Psi_a G_a\f$ (so S_iso = 2X) and
     * \f$P = \sum_a\Psi_a\bar I_a\f$.
     */
    SymmetricTensor<4, dim, Number>
    first_order_tangent(const SymmetricTensor<2, dim, Number> &X,
                        const Number                          &P,
                        const double                           K) const
    {
      const Number a = K * J2 - (4. / 9.) * P;
      const Number b = (4. / 3.) * P - K * (J2 - 1.);
      return (-4. / 3.) * (outer_product(X, Cinv) + outer_product(Cinv, X)) +
             a * outer_product(Cinv, Cinv) + b * symmetric_product(Cinv);
    }

    const SymmetricTensor<2, dim, Number> C;
    Number                                J2;
    Number                                Jm23;
    SymmetricTensor<2, dim, Number>       Cinv;
  };

  /** The structure tensor a (x) a of a fibre direction, in the law's number
   * type. */
  template <int dim, typename Number>
  SymmetricTensor<2, dim, Number>
  structure_tensor(const Tensor<1, dim> &a)
  {
    SymmetricTensor<2, dim, Number> M;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        M[i][j] = a[i] * a[j];
    return M;
  }
} // namespace evar
