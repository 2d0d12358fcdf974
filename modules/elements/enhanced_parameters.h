#pragma once

#include <deal.II/base/exceptions.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/lac/vector.h>

#include <modules/core/ad_number.h>
#include <modules/core/cell_kernel.h>
#include <modules/core/checkpoint.h>

#include <any>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include <Eigen/Dense>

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
     * it is reset to zero and false returned. @p local_residual as for
     * solve_local().
     */
    template <typename LocalResidual>
    bool
    condense(const CellId        &cell,
             const LocalResidual &local_residual,
             const double         tolerance,
             Parameters          &alpha)
    {
      return condense_with_jacobian(cell,
                                    jacobian_by_ad(local_residual),
                                    tolerance,
                                    alpha);
    }

    /** condense() with R_alpha and dR_alpha/dalpha evaluated by the kernel
     * (see solve_local_with_jacobian()). */
    template <typename LocalJacobian>
    bool
    condense_with_jacobian(const CellId        &cell,
                           const LocalJacobian &local_jacobian,
                           const double         tolerance,
                           Parameters          &alpha)
    {
      Parameters &stored = stored_parameters(cell);
      alpha              = stored;
      if (!solve_local_with_jacobian(local_jacobian, tolerance, alpha))
        {
          alpha.fill(0.);
          if (!solve_local_with_jacobian(local_jacobian, tolerance, alpha))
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
     * (ADNumber) and returns false if a point inverts (det <= 0).
     */
    template <typename LocalResidual>
    bool
    solve_local(const LocalResidual &local_residual,
                const double         tolerance,
                Parameters          &alpha) const
    {
      return solve_local_with_jacobian(jacobian_by_ad(local_residual),
                                       tolerance,
                                       alpha);
    }

    /** The square matrix dR_alpha/dalpha of the local Newton. */
    using LocalMatrix = Eigen::Matrix<double, n_modes, n_modes>;

    /**
     * Local Newton on R_alpha(alpha) = 0, alpha in/out, with
     * local_jacobian(alpha, r_a, K_aa) evaluating R_alpha and K_aa =
     * dR_alpha/dalpha at alpha (false if a point inverts, det <= 0).
     * Converged once the largest increment is below tolerance (in alpha's
     * units); then one more step is taken (quadratic convergence takes it to
     * round-off), so the condensed residual is a function of u to round-off,
     * which the finite-difference tangent tests need. A step that inverts a
     * point is halved back, up to max_local_backtracks times. False on a
     * point inverted at the start or no convergence in 25 steps.
     */
    template <typename LocalJacobian>
    bool
    solve_local_with_jacobian(const LocalJacobian &local_jacobian,
                              const double         tolerance,
                              Parameters          &alpha) const
    {
      bool         converged = false;
      Parameters   step{};
      unsigned int backtracks = 0;
      for (unsigned int it = 0; it < 25 + max_local_backtracks; ++it)
        {
          Parameters  r_a;
          LocalMatrix K_aa;
          if (!local_jacobian(alpha, r_a, K_aa))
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
          Eigen::Matrix<double, n_modes, 1> rhs;
          double                            r_norm = 0.;
          for (unsigned int k = 0; k < n_modes; ++k)
            {
              rhs[k] = -r_a[k];
              r_norm = std::max(r_norm, std::abs(rhs[k]));
            }
          if (r_norm == 0.)
            return true; // e.g. homogeneous deformation at alpha = 0
          const Eigen::Matrix<double, n_modes, 1> d =
            K_aa.partialPivLu().solve(rhs);
          double da = 0.;
          for (unsigned int k = 0; k < n_modes; ++k)
            {
              AssertThrow(
                std::isfinite(d[k]),
                ExcMessage(
                  "The local solve for the enhanced parameters produced NaN."));
              alpha[k] += d[k];
              step[k] = d[k];
              da      = std::max(da, std::abs(d[k]));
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
    /** R_alpha and K_aa from an AD residual (a seeded with the n_modes
     * derivatives by alpha). */
    template <typename LocalResidual>
    static auto
    jacobian_by_ad(const LocalResidual &local_residual)
    {
      return [&local_residual](const Parameters &alpha,
                               Parameters       &r_a,
                               LocalMatrix      &K_aa) {
        std::array<ADNumber, n_modes> a_ad, r_ad;
        for (unsigned int k = 0; k < n_modes; ++k)
          a_ad[k] = ADNumber(n_modes, k, alpha[k]);
        if (!local_residual(a_ad, r_ad))
          return false;
        for (unsigned int k = 0; k < n_modes; ++k)
          {
            r_a[k] = r_ad[k].val();
            for (unsigned int l = 0; l < n_modes; ++l)
              K_aa(k, l) = r_ad[k].fastAccessDx(l);
          }
        return true;
      };
    }

    std::map<CellId, Parameters> alphas;
  };
} // namespace evar
