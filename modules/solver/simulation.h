#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <modules/core/boundary_load.h>
#include <modules/core/checkpoint.h>
#include <modules/core/dirichlet_conditions.h>
#include <modules/core/solid_system.h>
#include <modules/geometry/mesh_generator.h>
#include <modules/solver/linear_solver.h>
#include <modules/solver/newton_solver.h>
#include <modules/solver/stage.h>
#include <modules/solver/step_observer.h>
#include <modules/solver/step_record.h>
#include <modules/solver/step_timing.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * The names a parameter file lists, read in a first pass because they
   * decide what else is declared: bodies, loads, stages (with their types),
   * couplings (with their types), step observers.
   */
  struct ParameterLists
  {
    std::vector<std::string> bodies, loads, stages, couplings, observers;
    std::map<std::string, std::string> stage_types, coupling_types;

    /** Read from a file or from text (first pass: every other entry ignored).
     */
    static ParameterLists
    read(const std::string &source, const bool is_text);

    /** One of each: a body, a load, a stage of every type, a coupling of every
     * type, every observer. */
    static ParameterLists
    examples();

    static void
    declare_parameters(ParameterHandler &prm);
  };

  /** Output and screen settings (top level of the parameter file). */
  struct OutputParameters
  {
    std::string  directory = "output";
    unsigned int interval  = 1;
    bool         verbose   = true;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /**
   * Subsection "Checkpoint" (doc/architecture.md, "Checkpoint and restart";
   * README "Checkpoints and restart").
   */
  struct CheckpointParameters
  {
    /** Where checkpoint_<NNNNNN>/ and stage_starts/ go; empty: no checkpoints.
     */
    std::string  directory;
    bool         at_stage_ends = true;
    unsigned int every_steps   = 0;
    unsigned int keep          = 2;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler  &prm,
                     const std::string &output_directory);
  };

  /**
   * The staged quasi-static finite-strain run: builds mesh, bodies,
   * couplings, stages and step observers from a parameter file and drives
   * the stages (each a Stage plugin) with the NewtonSolver and step cutback.
   * Used by apps/evar and by the tests.
   */
  class Simulation
  {
    // First, so that they are constructed before the timer that refers to them.
    MPI_Comm           mpi_communicator;
    ConditionalOStream pcout;

  public:
    /**
     * Two-pass set-up from a parameter file (or text): first the lists of
     * bodies, loads, stages, couplings and observers and the types of the
     * stages and couplings, then everything strictly.
     */
    Simulation(const MPI_Comm     comm,
               const std::string &parameter_file_or_text,
               const bool         is_text = false);

    ~Simulation();

    /** Declare every parameter for the given lists. */
    static void
    declare_parameters(ParameterHandler &prm, const ParameterLists &lists);

    /** Mesh, bodies, dofs, states, observers; called by run() if not done
     * before. */
    void
    setup();

    /**
     * Run every stage (after restart_from(): the rest of the run); throws
     * std::runtime_error when a step fails after the last cutback, and
     * StopRequested (modules/core/checkpoint.h) on every rank after a
     * SIGTERM/SIGINT on any rank, once the checkpoint after the current
     * step is written.
     */
    void
    run();

    /**
     * Set up, then go to the state of the checkpoint @p directory (a
     * checkpoint_<NNNNNN> directory, or a directory of them: the newest);
     * run() then continues from there. Throws, saying what differs, if the
     * checkpoint was written for another case (mesh, bodies, stages, dofs).
     * Collective.
     */
    void
    restart_from(const std::string &directory);

    /**
     * Write a checkpoint of the current state now (collective): @p in_stage
     * after a converged step of the current stage's step loop, else after
     * the end of the current stage. Returns its directory.
     */
    std::string
    write_checkpoint(const bool in_stage);

    /** What a checkpoint must match: (what, value) pairs; collective. */
    std::vector<std::pair<std::string, std::string>>
    fingerprint() const;

    /** Run stage @p index (set-up first); stages run in order, each once. */
    void
    run_stage(const unsigned int index);

    SolidSystem<3> &
    system()
    {
      return *solid;
    }
    const std::vector<StepRecord> &
    history() const
    {
      return records;
    }
    unsigned int
    n_stages() const
    {
      return stage_list.size();
    }
    const Stage &
    stage(const unsigned int index) const
    {
      return *stage_list.at(index);
    }
    ParameterHandler &
    parameters()
    {
      return prm;
    }
    /** The EVAR model geometry (Mesh/Type = EVAR model), else null. */
    std::shared_ptr<const ModelGeometry>
    model_geometry() const
    {
      return mesh.model_geometry();
    }

    std::vector<BoundaryLoad> loads;
    LinearSolver              linear_solver;

    /** Test hook: extra prescribed displacements per dof at pseudo-time t. */
    std::function<void(double t, std::map<types::global_dof_index, double> &)>
      constraint_provider;

    /** Builds the mesh instead of subsection "Mesh" when set (before setup()).
     */
    std::function<void(Triangulation<3> &)> mesh_builder;

    /**
     * Test hook (forcing failures): called for every attempt of a step, with
     * the stage, the step's pseudo-time t and whether the Newton solve has
     * run (true: it converged and nothing is recorded yet); throwing
     * NewtonFailure makes the step fail there and be cut back.
     */
    std::function<void(const Stage &, double t, bool after_solve)>
      fault_injection;

    /** Test hook: called after each converged step, after the step observers.
     */
    std::vector<std::function<void(const StepRecord &)>> step_callbacks;

    TimerOutput timer;

  private:
    /** Every body has cells; every load and support acts on faces of the mesh
     * (names the parameter). */
    void
    check_mesh_against_parameters() const;

    friend class SimulatorAccess;

    /** Magnitudes of the loads at pseudo-time t in the stage (its 'Load values'
     * or the held ones). */
    std::vector<double>
    load_values(const Stage &stage, const double t, const double xi) const;

    /** Targets of every prescribed dof at t: Dirichlet, held bodies, the stage,
     * the test hook. */
    std::map<types::global_dof_index, double>
    constraint_targets(Stage &stage, const double t, const double xi) const;

    /**
     * One Newton solve at t with the current stage's loads and constraints;
     * @p dxi the step's increment of xi (0: a step without the stage's
     * stabilisation, e.g. a hold step).
     */
    StepRecord
    solve(Stage       &stage,
          const double t,
          const double xi,
          const double dxi     = 0.,
          const bool   predict = false);
    /** Whether the stage's steps start from the linear predictor
     * ('Predictor'). */
    bool
    linear_predictor(const Stage &stage) const;

    /**
     * One more step of the current stage at the current pseudo-time, recorded
     * under @p label (no cutback); @p dxi > 0: with the stage's stabilisation
     * for a step of that size.
     */
    StepRecord
    solve_held_step(const std::string &label, const double dxi = 0.);

    /** Book-keeping of a converged step: record, couplings, stage, observers.
     */
    void
    converged_step(Stage &stage, StepRecord &r, const double xi);

    /** run_stage() in parts: the stage's set-up and start(), its steps, its
     * end. */
    void
    begin_stage(const unsigned int index);
    void
    run_steps(const unsigned int index);
    void
    finish_stage(const unsigned int index);

    /** After a converged step of a stage's step loop: checkpoint every N steps,
     * stop on a signal. */
    void
    after_loop_step();
    /** Stop on a signal received on any rank: checkpoint (unless @p written), message, StopRequested. */
    void
    stop_if_signalled(const bool written, const bool in_stage);

    /** The state of the Simulation and the system (vectors, quadrature points,
     * kernels, couplings). */
    void
    save_simulation_state(CheckpointOut &out) const;
    void
    load_simulation_state(CheckpointIn &in);
    /** The state at the start of stage @p index, before anything of it ran (a restart replays start() there). */
    void
    save_stage_start(const unsigned int index);

    CheckpointParameters checkpoint_parameters;
    /** The loop position of the current stage (run_steps()). */
    struct StageProgress
    {
      double       t_begin = 0., dt = 0.;
      unsigned int step = 0, cutbacks = 0;
    } progress;
    /** Per started stage: the directory of its start state
     * (save_stage_start()). */
    std::map<unsigned int, std::string> stage_start_dirs;
    unsigned int                        checkpoint_counter     = 0;
    unsigned int                        steps_since_checkpoint = 0;
    /** restart_from() stopped inside a stage: run() continues its steps first.
     */
    bool   resume_in_stage  = false;
    double wall_time_offset = 0.;
    /** The directory of the last checkpoint written or restarted from. */
    std::string last_checkpoint;

    ParameterHandler                           prm;
    ParameterLists                             lists;
    OutputParameters                           output;
    NewtonParameters                           newton_parameters;
    MeshGenerator                              mesh;
    DirichletConditions                        dirichlet;
    std::map<std::string, types::material_id>  body_ids;
    std::vector<std::unique_ptr<Stage>>        stage_list;
    std::vector<std::unique_ptr<StepObserver>> observers;
    std::unique_ptr<SolidSystem<3>>            solid;

    /** Per load: the stage expressions of 'Load values' (xi, t), by stage
     * index. */
    std::vector<std::map<unsigned int, std::shared_ptr<FunctionParser<2>>>>
      stage_load_functions;
    /** Per load: the value a stage set at its end, held until another stage
     * sets it. */
    std::vector<std::optional<double>> held_load_values;
    /** Per load: its value in the last converged step. */
    std::vector<double> current_load_values;

    double                                    current_time  = 0.;
    unsigned int                              current_stage = 0;
    unsigned int                              next_stage    = 0;
    std::map<types::global_dof_index, double> held_targets;
    ConvergenceScales                         scales;
    /** The linear predictor: the motion of the current configuration
     * (reference shift + u, owned dofs) over the last converged step of the
     * stage's step loop and that step's increment of xi (0: none yet; reset
     * at every stage start). */
    TrilinosWrappers::MPI::Vector predictor_motion;
    double                        predictor_dxi = 0.;
    /** The stage's stabilisation factor times the lumped volume per dof
     * (run_stage()). */
    TrilinosWrappers::MPI::Vector stabilisation_volume;
    std::map<std::string, double> published_results;
    std::vector<StepRecord>       records;
    Timer                         wall_timer;
    bool                          is_set_up = false;
    /** timing.csv and the stage summaries; this rank's time in the step
     * observers so far (s). */
    std::unique_ptr<StepTiming> step_timing;
    double                      output_seconds = 0.;
    /** This rank's cumulative time counters (assembly parts, linear solver,
     * output, wall). */
    StepTiming::Counters
    timing_counters() const;
  };
} // namespace evar
