#pragma once

#include <deal.II/base/symmetric_tensor.h>

namespace evar
{
  using namespace dealii;

  /**
   * The symmetric fourth-order tensor (A (.) A)_{ijkl} =
   * (A_ik A_jl + A_il A_jk)/2, i.e. -dA^{-1}/dB for A = B^{-1}.
   */
  template <int dim, typename Number>
  SymmetricTensor<4, dim, Number>
  symmetric_product(const SymmetricTensor<2, dim, Number> &A)
  {
    SymmetricTensor<4, dim, Number> out;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int l = k; l < dim; ++l)
            out[i][j][k][l] = 0.5 * (A[i][k] * A[j][l] + A[i][l] * A[j][k]);
    return out;
  }

  /**
   * Push-forward of a material tangent CC (= 2 dS/dC) with F to the spatial
   * Kirchhoff tangent: c_{ijkl} = F_iI F_jJ F_kK F_lL CC_{IJKL}.
   */
  template <int dim, typename Number>
  SymmetricTensor<4, dim, Number>
  push_forward(const SymmetricTensor<4, dim, Number> &CC,
               const Tensor<2, dim, Number>          &F)
  {
    // Two-step contraction: first over the first index pair, then the second.
    Tensor<4, dim, Number> tmp;
    for (unsigned int I = 0; I < dim; ++I)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int l = 0; l < dim; ++l)
            {
              Number s = 0.;
              for (unsigned int K = 0; K < dim; ++K)
                for (unsigned int L = 0; L < dim; ++L)
                  s += F[k][K] * F[l][L] * CC[I][J][K][L];
              tmp[I][J][k][l] = s;
            }
    SymmetricTensor<4, dim, Number> out;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int l = k; l < dim; ++l)
            {
              Number s = 0.;
              for (unsigned int I = 0; I < dim; ++I)
                for (unsigned int J = 0; J < dim; ++J)
                  s += F[i][I] * F[j][J] * tmp[I][J][k][l];
              out[i][j][k][l] = s;
            }
    return out;
  }

  /** Push-forward of S to the Kirchhoff stress tau = F S F^T. */
  template <int dim, typename Number>
  SymmetricTensor<2, dim, Number>
  push_forward(const SymmetricTensor<2, dim, Number> &S,
               const Tensor<2, dim, Number>          &F)
  {
    return symmetrize(
      Tensor<2, dim, Number>(F * Tensor<2, dim, Number>(S) * transpose(F)));
  }

  /** von Mises equivalent of a symmetric stress, sqrt(3/2 dev:dev). */
  template <int dim>
  double
  von_mises(const SymmetricTensor<2, dim> &sigma)
  {
    const SymmetricTensor<2, dim> s = deviator(sigma);
    return std::sqrt(1.5 * (s * s));
  }
} // namespace evar
