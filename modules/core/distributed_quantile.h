#pragma once

#include <deal.II/base/mpi.h>

#include <utility>
#include <vector>

namespace evar
{
  /**
   * Weighted quantiles of samples distributed over the ranks, without
   * gathering them: for every set k of samples (value v_i, weight w_i > 0;
   * @p local_samples[k] holds this rank's, every rank passes the same number
   * of sets) the smallest sample value q with
   * \f$ \sum_{v_i \le q} w_i \ge f \sum_i w_i \f$, f = @p fraction in (0, 1]
   * (f = 0.95: the 95th percentile; unit weights: per sample, volumes:
   * per volume). Bisection on the value, all sets together: one reduction
   * of one double per set and iteration until the bracket is 1e-14
   * relative, then the smallest sample value in the bracket (so q is one
   * of the samples up to that tolerance). NaN for a set without samples.
   * Collective.
   */
  std::vector<double>
  weighted_quantiles(
    const std::vector<std::vector<std::pair<double, double>>> &local_samples,
    const double                                               fraction,
    const MPI_Comm                                             comm);
} // namespace evar
