// evar: staged quasi-static finite-strain solve driven by a parameter file.
//   evar case.prm                 run the case
//   evar case.prm --restart DIR   continue the run from the checkpoint DIR
//                                 (or the newest checkpoint in DIR)
//   evar --parse-only case.prm    read and check the parameters, then stop
//   evar --check case.prm [...]   also build the mesh, bodies, dofs and
//                                 observers, then stop without solving
//   evar --print-parameters [case.prm]   every parameter with default and
//                                 documentation, in .prm form (bodies, loads
//                                 and stages named in case.prm, else one of
//                                 each)
//   evar --help
#include <deal.II/base/mpi.h>

#include <modules/core/fatal_error.h>
#include <modules/solver/check_mode.h>
#include <modules/solver/simulation.h>

#include <iostream>
#include <sstream>

using namespace dealii;

namespace
{
  void
  print_help()
  {
    std::cout
      << "Usage: evar [--parse-only | --check | --print-parameters] [case.prm]\n"
         "  case.prm              run the case (MPI: mpirun -np N evar case.prm)\n"
         "  case.prm --restart DIR\n"
         "                        continue from the checkpoint DIR (or the newest checkpoint_<N>\n"
         "                        in DIR, e.g. the 'Checkpoint/Directory'), on any number of ranks\n"
         "  --parse-only case.prm check the parameter file and stop\n"
         "  --check case.prm [more.prm ...]\n"
         "                        check the parameters and the input files, build the\n"
         "                        mesh and the system (bodies, dofs, observers), stop\n"
         "                        before the first stage; several files: one line each\n"
         "                        ('ok' or the error), exit 1 if any is bad (one rank)\n"
         "  --print-parameters [case.prm]\n"
         "                        print all parameters, defaults and documentation\n"
         "Output goes to the case's 'Output directory' (solution.pvd, history.csv).\n"
         "Exit codes: 0 done, 1 error, 3 stopped by SIGTERM/SIGINT after writing a checkpoint.\n";
  }

  /**
   * --check of several files on one rank: for each file a line
   * "evar --check: <file>: checking", then "...: ok" or "...: error:" and the
   * message (the checking line names the file if the process dies on it).
   * Returns 1 if any file is bad.
   */
  int
  check_each(const std::vector<std::string> &files)
  {
    int exit_code = 0;
    for (const auto &file : files)
      {
        std::cout << "evar --check: " << file << ": checking" << std::endl;
        std::string error;
        try
          {
            evar::Simulation sim(MPI_COMM_WORLD, file);
            sim.setup();
          }
        catch (const ExceptionBase &e)
          {
            std::ostringstream message;
            e.print_info(message);
            error = message.str();
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
        if (error.empty())
          std::cout << "evar --check: " << file << ": ok" << std::endl;
        else
          {
            std::cout << "evar --check: " << file << ": error: " << error
                      << std::endl;
            exit_code = 1;
          }
      }
    return exit_code;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  // An exception on some ranks only must not hang the others (FatalError).
  const evar::FatalError errors(MPI_COMM_WORLD);
  // Kept outside the try block so that it is not destroyed while an
  // exception unwinds (its timers synchronise over MPI when destroyed).
  std::unique_ptr<evar::Simulation> sim;
  try
    {
      std::vector<std::string> args(argv + 1, argv + argc);
      if (args.empty() || args[0] == "--help" || args[0] == "-h")
        {
          if (root)
            print_help();
          return args.empty() ? 1 : 0;
        }
      if (args[0] == "--print-parameters")
        {
          ParameterHandler prm;
          if (args.size() > 1)
            {
              sim = std::make_unique<evar::Simulation>(MPI_COMM_WORLD, args[1]);
              if (root)
                sim->parameters().print_parameters(std::cout,
                                                   ParameterHandler::PRM);
            }
          else
            {
              evar::Simulation::declare_parameters(
                prm, evar::ParameterLists::examples());
              if (root)
                prm.print_parameters(std::cout, ParameterHandler::PRM);
            }
          return 0;
        }
      if (args[0] == "--parse-only")
        {
          AssertThrow(args.size() == 2,
                      ExcMessage("--parse-only needs one parameter file."));
          sim = std::make_unique<evar::Simulation>(MPI_COMM_WORLD, args[1]);
          if (root)
            std::cout << "evar: " << args[1] << " is a valid parameter file."
                      << std::endl;
          return 0;
        }
      if (args[0] == "--check")
        {
          AssertThrow(args.size() >= 2,
                      ExcMessage("--check needs at least one parameter file."));
          // A check leaves the Output directory's files of an earlier run
          // alone.
          evar::set_setup_starts_observers(false);
          if (args.size() == 2)
            {
              sim = std::make_unique<evar::Simulation>(MPI_COMM_WORLD, args[1]);
              sim->setup();
              if (root)
                std::cout
                  << "evar: " << args[1]
                  << " is a valid case (mesh and system built, nothing solved)."
                  << std::endl;
              return 0;
            }
          AssertThrow(
            Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 1,
            ExcMessage(
              "--check with several parameter files runs on one MPI rank."));
          return check_each(
            std::vector<std::string>(args.begin() + 1, args.end()));
        }
      // evar case.prm [--restart DIR]
      std::string restart;
      for (auto it = args.begin(); it != args.end();)
        if (*it == "--restart")
          {
            AssertThrow(it + 1 != args.end(),
                        ExcMessage("--restart needs a checkpoint directory."));
            restart = *(it + 1);
            it      = args.erase(it, it + 2);
          }
        else
          ++it;
      AssertThrow(args.size() == 1,
                  ExcMessage("Give exactly one parameter file (see --help)."));
      sim = std::make_unique<evar::Simulation>(MPI_COMM_WORLD, args[0]);
      if (!restart.empty())
        sim->restart_from(restart);
      sim->run();
    }
  catch (const evar::StopRequested &)
    {
      // Every rank together, after the checkpoint (Simulation::run()); the
      // message is printed.
      return evar::stop_exit_code;
    }
  catch (const ExceptionBase &e)
    {
      std::ostringstream message;
      e.print_info(message);
      return errors.end_run("\nevar stopped: ", message.str());
    }
  catch (const std::exception &e)
    {
      return errors.end_run("\nevar stopped: ", e.what());
    }
  return 0;
}
