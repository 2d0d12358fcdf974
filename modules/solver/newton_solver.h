#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <modules/core/boundary_load.h>
#include <modules/core/solid_system.h>
#include <modules/solver/linear_solver.h>
#include <modules/solver/step_record.h>

#include <map>
#include <stdexcept>
#include <vector>

namespace evar
{
  using namespace dealii;

  /** A Newton step that did not converge (the step is cut back). */
  class NewtonFailure : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /** Subsection "Nonlinear solver". */
  struct NewtonParameters
  {
    unsigned int max_iterations      = 20;
    double       residual_tolerance  = 1e-9;
    double       increment_tolerance = 1e-9;
    double       absolute_tolerance  = 1e-12;
    /** Accept a step whose residual has converged and whose next correction,
     * estimated from the residual's rate, passes the increment test (see the
     * parameter 'Correction estimate'). */
    bool correction_estimate = true;
    /** The initial guess of a step: "constant" (the last converged state) or
     * "linear" (that state plus the last step's motion, scaled to this step's
     * length); used by the stage loop (see the parameter 'Predictor'). */
    std::string predictor = "linear";
    /** How often a failed step is halved before the run stops (used by the
     * stage loop). */
    unsigned int max_cutbacks = 5;
    /** Step-length control: halvings of a Newton increment that inverts an
     * element or explodes. */
    unsigned int max_step_halvings = 0;
    /** A Newton iterate whose residual exceeds this times the previous one is
     * halved back. */
    double residual_growth_limit = 0.;
    /** Diagnosis: after every linear solve, R(u + a du) against (1 - a) R(u)
     * (see the parameter). */
    bool tangent_check = false;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /**
   * The reference sizes of the convergence test, |R|_ref and |du|_ref: the
   * largest residual and increment norms seen so far in the stage (each
   * stage starts with its own, so a stage with large residuals does not
   * loosen the test of the next one).
   */
  struct ConvergenceScales
  {
    double residual  = 0.;
    double increment = 0.;
    /**
     * The largest increment of the stages before: used only once the
     * residual has stalled at round-off, so that a stage that starts in
     * equilibrium (its own increments are round-off) can converge.
     */
    double previous_increment = 0.;
  };

  /**
   * Newton-Raphson on the multibody system at fixed loads and prescribed
   * displacements (lethe's non-linear solver strategy: the solver asks the
   * system for residual and tangent and knows nothing of the physics).
   *
   * Prescribed dofs: @p targets gives u at every constrained dof; each
   * iteration constrains the increment to target - u, so the prescribed
   * increment enters in the first iteration and later iterations keep it.
   * Converged when |R| <= max(tol_R max(|R|_ref, f_e), tol_abs) and |du| <=
   * tol_du |du|_ref (f_e the force level of the state,
   * SolidSystem::internal_force_norm()) and every constraint holds; a residual
   * that stalls below 1000 tol_R |R|_ref once the increment has converged
   * counts as converged (the round-off floor of near-incompressible bodies),
   * and then the increment may also be measured against the earlier stages'
   * increments. Throws NewtonFailure on divergence, NaN, an inverted element, a
   * failed linear solve or too many iterations.
   *
   * Step-length control: an iterate that inverts an element, gives NaN or a
   * residual more than 'Residual growth limit' times the previous one is
   * not accepted; the increment is halved (up to 'Maximum step halvings'
   * times) before the step counts as failed. A converging Newton iteration
   * never triggers it, so its iterations are unchanged.
   */
  class NewtonSolver
  {
  public:
    NewtonSolver(const NewtonParameters   &parameters,
                 LinearSolver             &linear_solver,
                 TimerOutput              &timer,
                 const ConditionalOStream &pcout,
                 const bool                verbose);

    StepRecord
    solve(SolidSystem<3>                                  &system,
          const std::map<types::global_dof_index, double> &targets,
          const std::vector<BoundaryLoad>                 &loads,
          const std::vector<double>                       &load_values,
          ConvergenceScales                               &scales) const;

  private:
    const NewtonParameters   &parameters;
    LinearSolver             &linear_solver;
    TimerOutput              &timer;
    const ConditionalOStream &pcout;
    const bool                verbose;
  };
} // namespace evar
