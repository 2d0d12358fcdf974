#pragma once

#include <deal.II/base/exceptions.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <modules/core/ad_number.h>
#include <modules/core/cell_kernel.h>
#include <modules/core/checkpoint.h>

#include <any>
#include <array>
#include <cmath>
#include <map>
#include <string>

namespace evar
{
  using namespace dealii;

  /**
   * The part of a cell kernel with element parameters condensed at cell
   * level (the EAS and the solid-shell kernels' enhanced modes alpha): the
   * alphas per CellId, their save/restore for cutbacks and checkpoints, and
   * the local Newton iteration R_alpha(u, alpha) = 0 at fixed u.
   *
   * alpha is kept per cell across Newton iterations and load steps as the
   * starting value of the local iteration; a cutback and Newton's step-length
   * control restore it with the state of the last accepted iterate
   * (save_state/restore_state), a checkpoint carries it (the map by CellId).
   */
  template <int dim, unsigned int n_modes>
  class EnhancedParameterKernel : public CellKernel<dim>
  {
  public:
    using Parameters = std::array<double, n_modes>;

    std::any
    save_state() const override
    {
      return alphas;
    }

    void
    restore_state(const std::any &state) override
    {
      alphas = std::any_cast<const std::map<CellId, Parameters> &>(state);
    }

    void
    save_checkpoint(CheckpointOut &out) const override
    {
      out.write_cell_map(alphas);
    }

    void
    load_checkpoint(CheckpointIn &in) override
    {
      in.read_cell_map(alphas);
    }

  protected:
    /** The stored alpha of a cell (zero the first time). */
    Parameters &
    stored_parameters(const CellId &cell)
    {
      const auto it = alphas.find(cell);
      if (it != alphas.end())
        return it->second;
      Parameters zero;
      zero.fill(0.);
      return alphas.emplace(cell, zero).first->second;
    }

    /**
     * alpha of the cell at the current u: the local Newton starts from the
     * stored alpha; if that fails (e.g. after a change of the reference
     * configuration, which leaves alpha of the old one behind, or a restored
     * state) it starts again from 0 before the cell counts as inverted (a
     * cutback restores the stored alpha, so a retry from it alone would fail
     * the same way again). On success the stored alpha is updated; on failure
     * it is reset to zero and false returned.
     */
    template <typename LocalResidual>
    bool
    condense(const CellId        &cell,
             const LocalResidual &local_residual,
             const double         tolerance,
             Parameters          &alpha)
    {
      Parameters &stored = stored_parameters(cell);
      alpha              = stored;
      if (!solve_local(local_residual, tolerance, alpha))
        {
          alpha.fill(0.);
          if (!solve_local(local_residual, tolerance, alpha))
            {
              stored.fill(0.);
              return false;
            }
        }
      stored = alpha;
      return true;
    }

    /**
     * Local Newton on R_alpha(alpha) = 0, alpha in/out. local_residual(a, r_a)
     * evaluates R_alpha with a carrying the n_modes derivatives by alpha
     * (ADNumber) and returns false if a point inverts (det <= 0). Converged
     * once the largest increment is below tolerance (in alpha's units); then
     * one more step is taken (quadratic convergence takes it to round-off),
     * so the condensed residual is a function of u to round-off, which the
     * finite-difference tangent tests need. A step that inverts a point is
     * halved back, up to max_local_backtracks times. False on a point
     * inverted at the start or no convergence in 25 steps.
     */
    template <typename LocalResidual>
    bool
    solve_local(const LocalResidual &local_residual,
                const double         tolerance,
                Parameters          &alpha) const
    {
      bool         converged = false;
      Parameters   step{};
      unsigned int backtracks = 0;
      for (unsigned int it = 0; it < 25 + max_local_backtracks; ++it)
        {
          std::array<ADNumber, n_modes> a_ad, r_a;
          for (unsigned int k = 0; k < n_modes; ++k)
            a_ad[k] = ADNumber(n_modes, k, alpha[k]);
          if (!local_residual(a_ad, r_a))
            {
              // The last local step took a point to det <= 0 (the enhanced
              // strain is additive): go back half of it.
              if (it == 0 || backtracks == max_local_backtracks)
                return false;
              ++backtracks;
              converged = false;
              for (unsigned int k = 0; k < n_modes; ++k)
                {
                  step[k] *= 0.5;
                  alpha[k] -= step[k];
                }
              continue;
            }
          LAPACKFullMatrix<double> K_aa(n_modes, n_modes);
          Vector<double>           rhs(n_modes);
          double                   r_norm = 0.;
          for (unsigned int k = 0; k < n_modes; ++k)
            {
              rhs[k] = -r_a[k].val();
              r_norm = std::max(r_norm, std::abs(rhs[k]));
              for (unsigned int l = 0; l < n_modes; ++l)
                K_aa(k, l) = r_a[k].fastAccessDx(l);
            }
          if (r_norm == 0.)
            return true; // e.g. homogeneous deformation at alpha = 0
          K_aa.compute_lu_factorization();
          K_aa.solve(rhs);
          double da = 0.;
          for (unsigned int k = 0; k < n_modes; ++k)
            {
              AssertThrow(
                std::isfinite(rhs[k]),
                ExcMessage(
                  "The local solve for the enhanced parameters produced NaN."));
              alpha[k] += rhs[k];
              step[k] = rhs[k];
              da      = std::max(da, std::abs(rhs[k]));
            }
          if (converged)
            return true;
          if (da <= tolerance)
            converged = true;
        }
      return converged;
    }

    /** Halvings of one local Newton step that inverted a point. */
    static constexpr unsigned int max_local_backtracks = 10;

  private:
    std::map<CellId, Parameters> alphas;
  };
} // namespace evar
