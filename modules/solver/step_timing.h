#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>

#include <modules/solver/step_record.h>

#include <map>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Where the wall time of a run goes, per converged step: timing.csv in the
   * output directory and a line per stage on the screen.
   *
   * A step's row covers the time since the row before (its cutbacks, the
   * stage start and checkpoints included): wall time, the assembly split by
   * body (cells: element kernels and boundary loads) and by coupling (tying,
   * contact: search and evaluation), sparsity rebuilds, the linear solver's
   * set-up (AMG hierarchy or factorisation) and solve, the step observers'
   * output, and the rest; counts, differenced the same way: sparsity pattern
   * rebuilds, MUMPS analyses and factorisations, and solves that reused
   * old factors. Each part is the largest over the ranks (the rank
   * the others wait for). The work (cells and the couplings' assembly, no
   * communication inside) is also written as the largest rank's and the
   * ranks' mean: their ratio is the load balance. The peak memory (VmHWM)
   * is the largest and the sum over the ranks; the last column lists |R| of
   * every Newton iteration of the step (';'-separated, N: the convergence
   * rate). Two reductions of a few numbers per step.
   */
  class StepTiming
  {
  public:
    /** This rank's cumulative counters (s). */
    struct Counters
    {
      double                        wall = 0.;
      std::map<std::string, double> parts;
    };

    /**
     * @p parts: the part names in column order (e.g. "assembly",
     * "cells wall", "coupling graft vessel", "linear setup", "output"), written
     * as columns with spaces replaced by '_'; "other" is the wall time less
     * "assembly", "linear setup", "linear solve" and "output". Rank 0 writes
     * @p file (a header unless @p append).
     */
    StepTiming(const MPI_Comm                  comm,
               const std::string              &file,
               const std::vector<std::string> &parts,
               const bool                      append);

    /** Start counting from @p now (at the start of the first stage). */
    void
    mark(const Counters &now);

    /** The counters' wall clock was moved forward by @p seconds (a restart
     * continues the run's clock): the next row still covers only the time
     * since the row before (or mark()). */
    void
    shift_clock(const double seconds)
    {
      last.wall += seconds;
    }

    /** The row of step @p r (of stage @p stage, whose totals it adds to): the
     * counters since the last row (or mark()). Collective. */
    void
    write_row(const std::string &stage,
              const StepRecord  &r,
              const Counters    &now);

    /** The totals of the rows of stage @p stage on @p out. */
    void
    print_stage_summary(const std::string        &stage,
                        const ConditionalOStream &out) const;

  private:
    MPI_Comm                 comm;
    std::string              file;
    std::vector<std::string> parts;
    Counters                 last;
    bool                     marked = false;
    /** Per stage: the sums of its rows. */
    struct Totals
    {
      unsigned int        steps = 0, newton = 0, linear = 0, max_linear = 0;
      std::vector<double> seconds; // wall, parts..., output, other
      double              peak_mb = 0.;
    };
    std::map<std::string, Totals> totals;
  };
} // namespace evar
