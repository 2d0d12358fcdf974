#pragma once

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <modules/core/material_law.h>

namespace evar
{
  using namespace dealii;

  /**
   * Static condensation of element parameters (EAS modes) from residuals
   * differentiated by Sacado over (u, alpha): with r (size n_dofs) and r_a
   * (size n_modes) holding derivatives 0..n_dofs-1 by u and n_dofs.. by
   * alpha, adds R += r and K += K_uu - K_ua K_aa^{-1} K_au, the exact tangent
   * of the condensed residual at R_alpha = 0 (implicit function theorem).
   * Shared by the EAS and the solid-shell kernels.
   */
  template <typename ResidualU, typename ResidualA>
  void
  add_condensed(const ResidualU    &r,
                const ResidualA    &r_a,
                const unsigned int  n_dofs,
                const unsigned int  n_modes,
                Vector<double>     &R,
                FullMatrix<double> &K)
  {
    FullMatrix<double> K_aa(n_modes, n_modes), K_au(n_modes, n_dofs),
      K_aa_inv(n_modes, n_modes), K_aa_inv_K_au(n_modes, n_dofs);
    for (unsigned int k = 0; k < n_modes; ++k)
      {
        for (unsigned int l = 0; l < n_modes; ++l)
          K_aa(k, l) = r_a[k].fastAccessDx(n_dofs + l);
        for (unsigned int j = 0; j < n_dofs; ++j)
          K_au(k, j) = r_a[k].fastAccessDx(j);
      }
    K_aa_inv.invert(K_aa);
    K_aa_inv.mmult(K_aa_inv_K_au, K_au);
    for (unsigned int i = 0; i < n_dofs; ++i)
      {
        R[i] += r[i].val();
        for (unsigned int j = 0; j < n_dofs; ++j)
          {
            double k = r[i].fastAccessDx(j);
            for (unsigned int l = 0; l < n_modes; ++l)
              k -= r[i].fastAccessDx(n_dofs + l) * K_aa_inv_K_au(l, j);
            K(i, j) += k;
          }
      }
  }
} // namespace evar
