#pragma once

#include <map>
#include <string>
#include <vector>

namespace evar
{
  /** One converged step of a stage (one row of history.csv). */
  struct StepRecord
  {
    /** Name of the stage ("<name> hold" for the MULF hold steps). */
    std::string  stage;
    unsigned int step = 0;
    /** Pseudo-time t at the end of the step. */
    double time = 0.;
    /** The stage's own pseudo-time xi in [0, 1] at the end of the step. */
    double       xi                = 0.;
    unsigned int newton_iterations = 0;
    /** |R| of the last Newton iteration (N). */
    double residual = 0.;
    /** Wall time since the start of the run (s). */
    double wall_time = 0.;
    /** A step at the same pseudo-time as the one before (loads held, e.g. MULF
     * hold). */
    bool hold = false;
    /** Cutbacks before this step converged. */
    unsigned int cutbacks = 0;
    /** max |u| over all nodes after the step (before a MULF fold), mm. */
    double max_displacement = 0.;
    /** The force level f_e of the converged state
     * (SolidSystem::internal_force_norm(), N). */
    double force_level = 0.;
    /** |f_s| (N) and work (N mm) of the automatic stabilisation at convergence
     * (0: off). */
    double stabilisation_force = 0.;
    double stabilisation_work  = 0.;
    /** Prescribed dofs of the step per body (material id), over all ranks. */
    std::map<unsigned int, unsigned int> constrained_dofs;
    /** |R| of every Newton iteration. */
    std::vector<double> residual_history;
    /** |du| (all dofs, mm) of the increment that led to each Newton
     * iterate (0 for iterate 0; the first increment carries the prescribed
     * motion): |du_k+1| estimates the error of iterate k, so these measure
     * Newton's order where the residual norm cannot (a residual that turns
     * from a stiff into a soft mode). Not in checkpoints. */
    std::vector<double> increment_history;
    /** Linear solver iterations of every Newton iteration. */
    std::vector<unsigned int> linear_iterations;
  };
} // namespace evar
