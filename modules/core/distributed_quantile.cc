#include <modules/core/distributed_quantile.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evar
{
  std::vector<double>
  weighted_quantiles(
    const std::vector<std::vector<std::pair<double, double>>> &local_samples,
    const double                                               fraction,
    const MPI_Comm                                             comm)
  {
    using namespace dealii;
    AssertThrow(fraction > 0. && fraction <= 1.,
                ExcMessage(
                  "weighted_quantiles: the fraction must lie in (0, 1]."));
    const unsigned int  n   = local_samples.size();
    const double        big = std::numeric_limits<double>::max();
    std::vector<double> lo(n, big), hi(n, -big), total(n, 0.);
    for (unsigned int k = 0; k < n; ++k)
      for (const auto &s : local_samples[k])
        {
          lo[k] = std::min(lo[k], s.first);
          hi[k] = std::max(hi[k], s.first);
          total[k] += s.second;
        }
    {
      std::vector<double> g(n);
      Utilities::MPI::min(lo, comm, g);
      lo = g;
      Utilities::MPI::max(hi, comm, g);
      hi = g;
      Utilities::MPI::sum(total, comm, g);
      total = g;
    }
    // Weight at or below x for every set.
    const auto weight_below = [&](const std::vector<double> &x) {
      std::vector<double> local(n, 0.), global(n);
      for (unsigned int k = 0; k < n; ++k)
        for (const auto &s : local_samples[k])
          if (s.first <= x[k])
            local[k] += s.second;
      Utilities::MPI::sum(local, comm, global);
      return global;
    };
    std::vector<double> result(n, std::numeric_limits<double>::quiet_NaN());
    std::vector<bool>   open(n, false);
    std::vector<double> target(n, 0.);
    const auto          at_lo = weight_below(lo);
    for (unsigned int k = 0; k < n; ++k)
      {
        if (!(total[k] > 0.))
          continue;
        target[k] = fraction * total[k];
        if (at_lo[k] >= target[k])
          result[k] = lo[k]; // the smallest value already carries the fraction
        else
          open[k] = true; // invariant: W(lo) < target <= W(hi)
      }
    const auto converged = [&](const unsigned int k) {
      return hi[k] - lo[k] <=
             1e-14 * std::max(std::abs(lo[k]), std::abs(hi[k]));
    };
    for (unsigned int iteration = 0; iteration < 2000; ++iteration)
      {
        bool                any = false;
        std::vector<double> mid(hi);
        for (unsigned int k = 0; k < n; ++k)
          if (open[k] && !converged(k))
            {
              mid[k] = lo[k] + 0.5 * (hi[k] - lo[k]);
              any |= mid[k] > lo[k] && mid[k] < hi[k];
            }
        if (!any)
          break;
        const auto w = weight_below(mid);
        for (unsigned int k = 0; k < n; ++k)
          if (open[k] && !converged(k) && mid[k] > lo[k] && mid[k] < hi[k])
            (w[k] >= target[k] ? hi[k] : lo[k]) = mid[k];
      }
    // The smallest sample above lo (it lies in (lo, hi]).
    std::vector<double> local(n, big), global(n);
    for (unsigned int k = 0; k < n; ++k)
      if (open[k])
        for (const auto &s : local_samples[k])
          if (s.first > lo[k])
            local[k] = std::min(local[k], s.first);
    Utilities::MPI::min(local, comm, global);
    for (unsigned int k = 0; k < n; ++k)
      if (open[k])
        result[k] = global[k];
    return result;
  }
} // namespace evar
