#pragma once
// Ending an MPI run after an exception, on whichever ranks it was thrown.
//
// An exception thrown on every rank at the same point of the program (a
// parameter error, a check on a reduced value) is caught by every rank: each
// can return from main() and the run ends cleanly. An exception thrown on
// one rank only (a check on a cell it owns, a file it failed to write) is
// caught there while the other ranks wait in the next collective operation:
// returning from main() on that rank alone hangs the job in MPI_Finalize, and
// printing only on rank 0 loses the message. FatalError::end_run() tells the
// two apart: every rank that caught an exception enters a non-blocking
// barrier on a communicator of its own (so that it cannot match a collective
// of the solve). If every rank arrives within the wait, rank 0 prints the
// messages once (each distinct message with the ranks it came from) and
// end_run() returns the exit code. If not, the error is local: the rank
// prints its message with its rank number and calls MPI_Abort, which ends
// every rank with that exit code (a non-zero exit, not a hang).
#include <deal.II/base/mpi.h>

#include <string>

namespace evar
{
  class FatalError
  {
  public:
    /**
     * Duplicates @p comm for the error protocol; to be created by every rank
     * before the work starts (a collective call). The wait for the other
     * ranks is @p wait_seconds, or the environment variable
     * EVAR_ERROR_WAIT_SECONDS if set.
     */
    explicit FatalError(MPI_Comm comm, double wait_seconds = 30.);
    ~FatalError();

    FatalError(const FatalError &) = delete;
    FatalError &
    operator=(const FatalError &) = delete;

    /**
     * After an exception with message @p message on this rank: returns
     * @p exit_code if every rank of the communicator also caught one
     * (rank 0 has printed the messages under @p prefix), else prints the
     * message on this rank and aborts all ranks with @p exit_code.
     */
    int
    end_run(const std::string &prefix,
            const std::string &message,
            int                exit_code = 1) const;

    /**
     * Test hook: throws on the ranks listed (comma-separated) in the
     * environment variable EVAR_FAIL_ON_RANK, naming @p where, so that a
     * test can make one rank of several fail; does nothing if it is unset.
     */
    static void
    injected_failure(MPI_Comm comm, const std::string &where);

  private:
    MPI_Comm comm;
    double   wait_seconds;
  };
} // namespace evar
