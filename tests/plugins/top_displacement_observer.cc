// A step observer added from tests/ with one registration line (architecture
// issue): writes <output>/<File name> with the largest u_z of every step.
#include <deal.II/base/mpi.h>

#include <modules/solver/step_observer.h>

#include <fstream>
#include <iomanip>

#include "plugin_log.h"

namespace evar::test_plugins
{
  class TopDisplacementObserver : public StepObserver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("File name",
                        "top.csv",
                        Patterns::Anything(),
                        "CSV file in the output directory.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      file = prm.get("File name");
    }

    void
    initialize() override
    {
      log().push_back("observer initialize");
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) == 0)
        std::ofstream(get_output_directory() + "/" + file)
          << "stage,step,xi,max_uz\n";
    }

    void
    after_step(const StepRecord &r) override
    {
      double uz = -1e300;
      for (const auto &n : get_system().nodes)
        if (n.owned)
          uz = std::max(uz, get_system().solution[n.dofs[2]]);
      uz = Utilities::MPI::max(uz, get_mpi_communicator());
      log().push_back("observer step " + std::to_string(r.step));
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) == 0)
        std::ofstream(get_output_directory() + "/" + file, std::ios::app)
          << r.stage << ',' << r.step << ',' << std::setprecision(17) << r.xi
          << ',' << uz << '\n';
    }

  private:
    std::string file;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    TopDisplacementObserver,
    "test top displacement",
    "Test observer: the largest u_z of every converged step in a CSV file.")
} // namespace evar::test_plugins
