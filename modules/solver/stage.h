#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <modules/core/plugin_state.h>
#include <modules/core/plugins.h>
#include <modules/solver/simulator_access.h>

#include <any>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * What every stage has (declared and parsed by the Simulation in each
   * subsection 'Stage <name>', beside the plugin's own parameters):
   * pseudo-time interval, steps, which couplings act, load values set by
   * the stage, bodies held in place.
   */
  struct StageSettings
  {
    std::string  name;
    std::string  type;
    double       end_time = 1.;
    unsigned int n_steps  = 1;
    /** Names of the couplings that act in the stage; unset: every coupling. */
    std::optional<std::set<std::string>> active_couplings;
    /** Load name -> its magnitude in the stage, an expression in xi and t (in
     * the load's unit). */
    std::map<std::string, std::string> load_values;
    /** Bodies whose every dof keeps the value it has at the stage start. */
    std::vector<std::string> held_bodies;
    /** The Newton step-length control of this stage; 0: 'Nonlinear
     * solver/Residual growth limit'. */
    double residual_growth_limit = 0.;
    /** 'Maximum iterations' of Newton in this stage; 0: 'Nonlinear
     * solver/Maximum iterations'. */
    unsigned int max_newton_iterations = 0;
    /** Adaptive steps: the largest step as a multiple of the nominal one
     * ((end time - start) / steps); 1: never above the nominal step. After
     * two consecutive steps that converged without a cutback in at most
     * step_growth_iterations Newton iterations the next one is 1.5 times
     * larger, up to this limit. */
    double       step_growth_limit      = 1.;
    unsigned int step_growth_iterations = 4;
    /** 'Tangent check' of Newton in this stage
     * (NewtonParameters::tangent_check). */
    bool tangent_check = false;
    /** 'Nonlinear solver/Predictor' in this stage: "default" (that one),
     * "constant" or "linear". */
    std::string predictor = "default";
    /** The linear solver of the stage: "default" ('Linear solver/Type'),
     * "AMG-GMRES" or "direct" (LinearSolver::select()). */
    std::string linear_solver = "default";
    /** Automatic stabilisation (SolidSystem::Stabilisation): the factor c
     * (MPa/mm); 0: off. */
    double stabilisation_factor = 0.;
    /** Bodies the stabilisation acts on; empty: every body. */
    std::vector<std::string> stabilised_bodies;
    /** "volume": damping (c / dxi) M_L; "stiffness": (c / dxi) |K_ii| of the
     * tangent at the step start (c dimensionless). */
    std::string stabilisation_scaling = "volume";
    /** Stabilised hold steps at the stage end before the equilibrium step, at
     * most; and their stop criterion. */
    unsigned int stabilisation_relaxation_steps     = 0;
    double       stabilisation_relaxation_tolerance = 0.01;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm, const std::string &name);
  };

  /**
   * A stage of the quasi-static run (METHOD section 4; doc/architecture.md
   * "A run"): a plugin selected with `set Type = <name>` in a subsection
   * `Stage <instance name>`. The Simulation drives every stage the same way:
   * pseudo-time t runs from where the stage before ended to 'End time' in
   * 'Number of steps' steps (halved on failure); the stage's own pseudo-time
   * is xi = (t - t_begin) / (t_end - t_begin) in [0, 1]. Hooks, in order:
   *
   *  - check_prerequisites(): once before the run, with the stages before
   *    this one (a stage that needs another throws naming it);
   *  - start(): at the stage start, seeing the state at that moment;
   *  - per step: save_state() (with the system's snapshot), before_step(xi)
   *    (set the stage's targets for xi, e.g. change a reference
   *    configuration), add_constraints(xi) (prescribed displacements),
   *    reactions_needed(xi)/set_reactions() and add_nodal_forces(xi) (dead
   *    nodal forces, e.g. released reactions ramped down), the Newton solve,
   * then after_step(xi) on success or restore_state() on a cutback (the
   * Simulation restores the system: displacement, reference configuration,
   * prestress, enhanced parameters, coupling history; the stage restores what
   * it owns, e.g. its morphing state);
   *  - end(): at the stage end (may solve held steps, e.g. the MULF hold).
   *
   * Each stage has its own convergence reference scales.
   */
  class Stage : public SimulatorAccess,
                public plugins::InterfaceBase,
                public RestorableState
  {
  public:
    virtual ~Stage() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "stage";
    }

    /** Throws (naming the parameter or the missing stage) if the run order
     * cannot work. */
    virtual void
    check_prerequisites(const std::vector<const Stage *> &stages_before) const
    {
      (void)stages_before;
    }

    virtual void
    start()
    {}

    virtual void
    before_step(const double xi)
    {
      (void)xi;
    }

    virtual void
    add_constraints(const double                               xi,
                    std::map<types::global_dof_index, double> &targets)
    {
      (void)xi;
      (void)targets;
    }

    /**
     * Locally owned dofs whose reaction the stage needs for the step to @p xi
     * (e.g. constraints this step releases, whose reactions are ramped down
     * as forces): the Simulation assembles R at the step start with the
     * step's constraints and passes R at these dofs to set_reactions().
     */
    virtual std::vector<types::global_dof_index>
    reactions_needed(const double xi) const
    {
      (void)xi;
      return {};
    }

    virtual void
    set_reactions(const std::map<types::global_dof_index, double> &reactions)
    {
      (void)reactions;
    }

    /** Dead nodal forces (N) at locally owned dofs during the step to @p xi. */
    virtual void
    add_nodal_forces(const double                               xi,
                     std::map<types::global_dof_index, double> &forces) const
    {
      (void)xi;
      (void)forces;
    }

    /** True if before_step() moves the current configuration towards the
     * step's solution itself: the linear predictor is not added to it. */
    virtual bool
    has_own_predictor() const
    {
      return false;
    }

    /** Values of xi where what drives the stage changes (e.g. placement's
     * crimp-and-move ends at xi = 1/2 and the re-expansion into contact
     * begins): the linear predictor does not carry a step's motion across
     * one. */
    virtual std::vector<double>
    path_kinks() const
    {
      return {};
    }

    virtual void
    after_step(const double xi)
    {
      (void)xi;
    }

    virtual void
    end()
    {}

    const StageSettings &
    settings() const
    {
      return settings_;
    }

    /** Set by the Simulation after parsing. */
    void
    set_settings(const StageSettings &s)
    {
      settings_ = s;
    }

  private:
    StageSettings settings_;
  };

  /** The last stage of type @p StageType in @p stages (e.g. get_stages_before()), or null. */
  template <typename StageType>
  const StageType *
  find_last_stage(const std::vector<const Stage *> &stages)
  {
    for (auto it = stages.rbegin(); it != stages.rend(); ++it)
      if (const auto *s = dynamic_cast<const StageType *>(*it))
        return s;
    return nullptr;
  }

  /**
   * check_prerequisites() helper: throws, naming @p stage and @p why, unless
   * a stage of type @p StageType is among @p before.
   */
  template <typename StageType>
  void
  require_stage_before(const std::vector<const Stage *> &before,
                       const Stage                      &stage,
                       const std::string                &why)
  {
    AssertThrow(find_last_stage<StageType>(before) != nullptr,
                ExcMessage("Stage " + stage.settings().name + " (" +
                           stage.settings().type + ") needs a " + why));
  }

  /** The registry of stage types (modules/core/plugins.h). */
  using StageList = plugins::PluginList<Stage>;
} // namespace evar

/** Register the stage class @p Class under @p name (bottom of its .cc). */
#define EVAR_REGISTER_STAGE(Class, name, description) \
  EVAR_REGISTER_PLUGIN(                               \
    ::evar::StageList, ::evar::Stage, Class, name, description)
