// Step observer "history": history.csv, one row per converged step.
#include <deal.II/base/mpi.h>

#include <modules/core/atomic_file.h>
#include <modules/solver/step_observer.h>

#include <fstream>
#include <iomanip>

namespace evar
{
  /**
   * history.csv in the output directory: stage, step, time,
   * newton_iterations, residual (N), wall_time (s), cutbacks,
   * max_displacement (mm), one row per converged step (rank 0 writes).
   */
  class HistoryObserver : public StepObserver
  {
  public:
    void
    initialize() override
    {
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) != 0)
        return;
      AtomicFile h(get_output_directory() + "/history.csv");
      h << "stage,step,time,newton_iterations,residual,wall_time,cutbacks,max_displacement\n";
    }

    void
    after_step(const StepRecord &r) override
    {
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) != 0)
        return;
      AtomicFile h(get_output_directory() + "/history.csv", AtomicFile::append);
      h << r.stage << ',' << r.step << ',' << std::setprecision(12) << r.time
        << ',' << r.newton_iterations << ',' << r.residual << ',' << r.wall_time
        << ',' << r.cutbacks << ',' << r.max_displacement << '\n';
    }
  };

  EVAR_REGISTER_STEP_OBSERVER(
    HistoryObserver,
    "history",
    "history.csv: stage, step, time, Newton iterations, residual, wall time, cutbacks "
    "and largest displacement of every converged step.")
} // namespace evar
