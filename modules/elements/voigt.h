#pragma once

// Shared by the analytic cell tangents (F-bar, EAS, solid-shell): Voigt
// forms of symmetric tensors, the condensation of the enhanced parameters,
// the 'Tangent' parameter. Voigt: a symmetric increment dC as the
// engineering vector b = (dC_11, dC_22, dC_33, 2 dC_12, 2 dC_13, 2 dC_23), a
// stress S as s = (S_11, S_22, S_33, S_12, S_13, S_23), the material tangent
// CC = 2 dS/dC as the 6x6 matrix D with D_ab = CC_{i_a j_a i_b j_b}; then
// S : dC = s . b and dC_1 : CC : dC_2 = b_1 . D b_2.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <deal.II/lac/full_matrix.h>

#include <string>

#include <Eigen/Dense>

namespace evar
{
  namespace voigt
  {
    /** The index pairs of the six components and their engineering weights. */
    inline constexpr unsigned int row[6]    = {0, 1, 2, 0, 0, 1};
    inline constexpr unsigned int column[6] = {0, 1, 2, 1, 2, 2};
    inline constexpr double       weight[6] = {1., 1., 1., 2., 2., 2.};
    /** The component of the pair (k, l). */
    inline constexpr unsigned int index[3][3] = {{0, 3, 4},
                                                 {3, 1, 5},
                                                 {4, 5, 2}};

    inline Eigen::Matrix<double, 6, 1>
    stress(const dealii::SymmetricTensor<2, 3> &S)
    {
      Eigen::Matrix<double, 6, 1> s;
      for (unsigned int a = 0; a < 6; ++a)
        s[a] = S[row[a]][column[a]];
      return s;
    }

    inline Eigen::Matrix<double, 6, 6>
    tangent(const dealii::SymmetricTensor<4, 3> &CC)
    {
      Eigen::Matrix<double, 6, 6> D;
      for (unsigned int a = 0; a < 6; ++a)
        for (unsigned int b = 0; b < 6; ++b)
          D(a, b) = CC[row[a]][column[a]][row[b]][column[b]];
      return D;
    }

    /** Engineering Voigt vector of f (x) G + G (x) f. */
    inline Eigen::Matrix<double, 6, 1>
    symmetric_product(const dealii::Tensor<1, 3> &f,
                      const dealii::Tensor<1, 3> &G)
    {
      Eigen::Matrix<double, 6, 1> b;
      for (unsigned int a = 0; a < 6; ++a)
        {
          const unsigned int i = row[a], j = column[a];
          b[a] = weight[a] * (f[i] * G[j] + G[i] * f[j]);
        }
      return b;
    }

    /**
     * The 6x6 map T from the tensor Voigt vector a = (A_11, A_22, A_33, A_12,
     * A_13, A_23) of a symmetric A to the engineering Voigt vector of
     * 2 M^T A M.
     */
    inline Eigen::Matrix<double, 6, 6>
    congruence(const dealii::Tensor<2, 3> &M)
    {
      Eigen::Matrix<double, 6, 6> T;
      for (unsigned int a = 0; a < 6; ++a)
        for (unsigned int b = 0; b < 6; ++b)
          {
            const unsigned int i = row[a], j = column[a], k = row[b],
                               l = column[b];
            double t             = M[k][i] * M[l][j];
            if (k != l)
              t += M[l][i] * M[k][j];
            T(a, b) = 2. * weight[a] * t;
          }
      return T;
    }
  } // namespace voigt

  /**
   * The material part K += f B^T D B of a cell matrix over (u, alpha) at one
   * point, B the engineering Voigt strain operator (6 x (n_dofs + n_modes)):
   * all of it, or (@p modes_only, the local Newton) the alpha-alpha block.
   */
  template <int n_dofs, int n_modes>
  void
  add_material_part(
    const Eigen::Matrix<double, 6, n_dofs + n_modes>          &B,
    const Eigen::Matrix<double, 6, 6>                         &D,
    const double                                               f,
    const bool                                                 modes_only,
    Eigen::Matrix<double, n_dofs + n_modes, n_dofs + n_modes> &K)
  {
    if (!modes_only)
      K.noalias() += (f * B.transpose()) * (D * B);
    else
      {
        const auto B_a = B.template rightCols<n_modes>();
        K.template bottomRightCorner<n_modes, n_modes>().noalias() +=
          (f * B_a.transpose()) * (D * B_a);
      }
  }

  /**
   * K += K_uu - K_ua K_aa^{-1} K_au of a cell matrix over (u, alpha) (the
   * n_dofs dofs first, then the n_modes enhanced parameters): the tangent of
   * the residual condensed at R_alpha = 0 (the analytic EAS and solid-shell
   * kernels; add_condensed() in static_condensation.h is the AD version).
   */
  template <int n_dofs, int n_modes>
  void
  add_condensed_matrix(
    const Eigen::Matrix<double, n_dofs + n_modes, n_dofs + n_modes> &Kc,
    dealii::FullMatrix<double>                                      &K)
  {
    const Eigen::Matrix<double, n_modes, n_dofs> Kaa_inv_Kau =
      Kc.template bottomRightCorner<n_modes, n_modes>().partialPivLu().solve(
        Kc.template bottomLeftCorner<n_modes, n_dofs>());
    const Eigen::Matrix<double, n_dofs, n_dofs> K_cond =
      Kc.template topLeftCorner<n_dofs, n_dofs>() -
      Kc.template topRightCorner<n_dofs, n_modes>() * Kaa_inv_Kau;
    for (unsigned int i = 0; i < n_dofs; ++i)
      for (unsigned int j = 0; j < n_dofs; ++j)
        K(i, j) += K_cond(i, j);
  }

  /**
   * The entry 'Tangent = analytic|AD' of a kernel with a hand-derived
   * tangent; @p analytic says what the analytic one is, @p ad what is
   * differentiated in the reference path.
   */
  inline void
  declare_tangent_parameter(dealii::ParameterHandler &prm,
                            const std::string        &analytic,
                            const std::string        &ad)
  {
    prm.declare_entry(
      "Tangent",
      "analytic",
      dealii::Patterns::Selection("analytic|AD"),
      "How the cell tangent is computed: 'analytic' (" + analytic +
        ", with the law's own stress and tangent) or 'AD' (Sacado forward AD of " +
        ad +
        ", several times slower; the reference the analytic tangent is tested "
        "against in tests/unit/analytic_kernel_tangents.cc).");
  }
} // namespace evar
