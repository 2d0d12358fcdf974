#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <modules/core/fatal_error.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <thread>
#include <vector>

namespace evar
{
  using namespace dealii;

  FatalError::FatalError(MPI_Comm c, const double wait)
    : wait_seconds(wait)
  {
    const int ierr = MPI_Comm_dup(c, &comm);
    AssertThrowMPI(ierr);
    if (const char *w = std::getenv("EVAR_ERROR_WAIT_SECONDS"))
      {
        char        *end   = nullptr;
        const double value = std::strtod(w, &end);
        AssertThrow(
          end != w && *end == '\0' && value >= 0.,
          ExcMessage(
            "EVAR_ERROR_WAIT_SECONDS must be a number of seconds >= 0, is '" +
            std::string(w) + "'."));
        wait_seconds = value;
      }
  }

  FatalError::~FatalError()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized)
      MPI_Comm_free(&comm);
  }

  int
  FatalError::end_run(const std::string &prefix,
                      const std::string &message,
                      const int          exit_code) const
  {
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    MPI_Request        request;
    MPI_Ibarrier(comm, &request);
    int        all_here = 0;
    const auto start    = std::chrono::steady_clock::now();
    while (true)
      {
        MPI_Test(&request, &all_here, MPI_STATUS_IGNORE);
        if (all_here)
          break;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                          start)
              .count() > wait_seconds)
          break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }

    if (!all_here)
      {
        // Only this rank (or some) stopped: the others wait in the solve.
        std::cerr << prefix << "[on rank " << rank << " of "
                  << Utilities::MPI::n_mpi_processes(comm)
                  << "; the other ranks did not stop with it within "
                  << wait_seconds << " s, so all are aborted]\n"
                  << message << std::endl;
        std::cerr.flush();
        MPI_Abort(MPI_COMM_WORLD, exit_code);
        std::abort(); // not reached
      }

    // Every rank caught an exception: print each distinct message once.
    const std::vector<std::string> messages =
      Utilities::MPI::gather(comm, message, 0);
    if (rank == 0)
      {
        std::map<std::string, std::vector<unsigned int>> by_message;
        for (unsigned int r = 0; r < messages.size(); ++r)
          by_message[messages[r]].push_back(r);
        for (const auto &m : by_message)
          {
            std::cerr << prefix;
            if (by_message.size() > 1)
              {
                std::cerr << "[on rank" << (m.second.size() > 1 ? "s" : "");
                for (unsigned int i = 0; i < m.second.size(); ++i)
                  std::cerr << (i ? ", " : " ") << m.second[i];
                std::cerr << "]\n";
              }
            std::cerr << m.first << std::endl;
          }
      }
    return exit_code;
  }

  void
  FatalError::injected_failure(MPI_Comm c, const std::string &where)
  {
    const char *r = std::getenv("EVAR_FAIL_ON_RANK");
    if (r == nullptr)
      return;
    const std::string me = std::to_string(Utilities::MPI::this_mpi_process(c));
    for (const auto &rank : Utilities::split_string_list(r, ','))
      AssertThrow(
        rank != me,
        ExcMessage(
          "failure injected on this rank by EVAR_FAIL_ON_RANK (a test hook) at " +
          where + "."));
  }
} // namespace evar
