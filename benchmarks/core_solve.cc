// Benchmark (not a test): cost of the core's Newton steps on the thick
// cylinder inflation for three mesh sizes, AMG-GMRES and direct (MUMPS).
// Prints CSV:
// solver,cells,dofs,ranks,newton_iterations,assembly_s_per_iteration,
// linear_solve_s_per_iteration,linear_iterations_per_newton_step
//   mpirun -np 2 build/benchmarks/core_solve
#include <deal.II/base/mpi.h>

#include <modules/solver/simulation.h>

#include <iostream>

using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  if (root)
    std::cout
      << "solver,cells,dofs,ranks,newton_iterations,assembly_s_per_iteration,"
         "linear_solve_s_per_iteration,linear_iterations_per_newton_step\n";
  for (const std::string solver : {"AMG-GMRES", "direct"})
    for (const unsigned int n : {8u, 16u, 32u})
      {
        const std::string text =
          "set Bodies = tube\nset Loads = lumen\nset Stages = inflate\nset Output interval = 0\n"
          "set Verbose = false\nset Output directory = benchmark_out\n"
          "subsection Mesh\n set Type = quarter cylinder\n set Inner radius = 10\n set Outer radius = 15\n"
          " set Length = 5\n set Radial cells = " +
          std::to_string(n / 2) +
          "\n set Circumferential cells = " + std::to_string(n) +
          "\n set Axial cells = " + std::to_string(n / 4) +
          "\nend\n"
          "subsection Body tube\n subsection neo-Hooke\n  set c = 0.05\n  set beta = 2\n end\nend\n"
          "subsection Load lumen\n set Boundary ids = 0\n set Value = 0.03*t\nend\n"
          "subsection Dirichlet boundary conditions\n set Fixed components = 2: x, 3: y, 4: z, 5: z\nend\n"
          "subsection Linear solver\n set Type = " +
          solver +
          "\n set Relative tolerance = 1e-8\nend\n"
          "subsection Stage inflate\n set Number of steps = 2\nend\n";
        evar::Simulation sim(MPI_COMM_WORLD, text, true);
        sim.run();
        unsigned int its = 0, lin = 0;
        for (const auto &r : sim.history())
          {
            its += r.newton_iterations;
            for (const auto l : r.linear_iterations)
              lin += l;
          }
        const auto times =
          sim.timer.get_summary_data(TimerOutput::total_wall_time);
        if (root)
          std::cout << solver << ','
                    << sim.system().triangulation.n_global_active_cells() << ','
                    << sim.system().dof_handler.n_dofs() << ','
                    << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) << ','
                    << its << ','
                    << times.at("assembly") / (its + sim.history().size())
                    << ',' << times.at("linear solve") / its << ','
                    << double(lin) / its << std::endl;
      }
  return 0;
}
