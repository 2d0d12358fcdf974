#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <modules/boundary_load.h>
#include <modules/dirichlet_conditions.h>
#include <modules/linear_solver.h>
#include <modules/mesh_generator.h>
#include <modules/output_writer.h>
#include <modules/solid_system.h>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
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

  /**
   * One stage of the quasi-static run (ARCHITECTURE "stages are data"): a
   * pseudo-time interval, a number of steps and what happens after each
   * converged step. "equilibrium": plain load stepping. "prestress": MULF
   * (METHOD 4.1): after every converged step F_p <- (I + Grad u) F_p and
   * u = 0 on the prestressed bodies; at the end the load is held and the
   * fold repeated until the displacement of a hold step is below the
   * tolerance, so the geometry stays the imaged one.
   */
  struct StageParameters
  {
    std::string                  name;
    std::string                  type = "equilibrium";
    double                       end_time = 1.;
    unsigned int                 n_steps  = 1;
    std::set<types::material_id> prestressed_bodies;
    unsigned int                 max_hold_steps         = 20;
    double                       prestress_tolerance    = 1e-10;
  };

  /** One converged step, one row of history.csv. */
  struct StepRecord
  {
    std::string         stage;
    unsigned int        step = 0;
    double              time = 0.;
    unsigned int        newton_iterations = 0;
    double              residual = 0.;
    double              wall_time = 0.;
    unsigned int        cutbacks = 0;
    double              max_displacement = 0.;
    std::vector<double> residual_history; // |R| of every Newton iteration
    std::vector<unsigned int> linear_iterations;
  };

  /**
   * The staged quasi-static finite-strain solve: reads every component's
   * parameters, builds mesh and bodies, and drives the stages with
   * Newton-Raphson and step cutback. Used by apps/evar and by the tests.
   */
  class Simulation
  {
  public:
    /**
     * Two-pass set-up from a parameter file (or text): first the lists of
     * bodies, loads and stages, then everything strictly.
     */
    Simulation(const MPI_Comm comm, const std::string &parameter_file_or_text, const bool is_text = false);

    /** Declare every parameter for the given body, load and stage names. */
    static void
    declare_parameters(ParameterHandler &              prm,
                       const std::vector<std::string> &bodies,
                       const std::vector<std::string> &loads,
                       const std::vector<std::string> &stages,
                       const std::vector<std::string> &couplings = {});

    /** Mesh, bodies, dofs and states; called by run() if not done before. */
    void
    setup();

    /** Run every stage; throws std::runtime_error when a step fails after the last cutback. */
    void
    run();

    /** Run one stage (setup() first). */
    void
    run_stage(const StageParameters &stage);

    /**
     * Newton-Raphson at pseudo-time t from the current state. Throws
     * NewtonFailure on divergence, NaN, inverted elements, a failed linear
     * solve or too many iterations.
     */
    StepRecord
    newton(const double t);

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
    const std::vector<StageParameters> &
    stages() const
    {
      return stage_list;
    }
    ParameterHandler &
    parameters()
    {
      return prm;
    }
    std::vector<BoundaryLoad> loads;
    LinearSolver              linear_solver;

    /** Extra prescribed displacements per dof (morphing maps), set per step. */
    std::function<void(double t, std::map<types::global_dof_index, double> &)> constraint_provider;

    /** Builds the mesh instead of subsection "Mesh" when set (before setup()). */
    std::function<void(Triangulation<3> &)> mesh_builder;

    /** Called after each converged step (observers: output, fixation forces, ...). */
    std::vector<std::function<void(const StepRecord &)>> step_observers;

  private:
    void
    write_history_row(const StepRecord &r);
    void
    converged_step(StepRecord &r);

    MPI_Comm                        mpi_communicator;
    ConditionalOStream              pcout;
    ParameterHandler                prm;
    std::vector<std::string>        body_names, load_names, stage_names, coupling_names;
    std::vector<StageParameters>    stage_list;
    std::unique_ptr<SolidSystem<3>> solid;
    MeshGenerator                   mesh;
    DirichletConditions             dirichlet;
    std::unique_ptr<OutputWriter>   output;
    std::string                     output_directory;
    unsigned int                    output_interval = 1;

    unsigned int max_newton_iterations = 20;
    double       residual_tolerance = 1e-9, increment_tolerance = 1e-9, absolute_tolerance = 1e-12;
    unsigned int max_cutbacks = 5;
    bool         verbose      = true;

    double                  current_time   = 0.;
    double                  residual_scale  = 0.; // largest |R|_ref of the run
    double                  increment_scale = 0.; // largest |du|_ref of the run
    std::vector<StepRecord> records;
    Timer                   wall_timer;
    bool                    is_set_up = false;

  public:
    TimerOutput timer;
  };
} // namespace evar
