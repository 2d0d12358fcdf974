// Tube demonstrator (METHOD section 2, verification property): a straight
// tube morphed along a straight initial curve onto a bent 3D target curve of
// arcs and straight segments; writes tube.pvd, markers.pvd and torsion.csv.
// Usage: tube_demonstrator [parameter file]  (default tube_demonstrator.prm)
//        tube_demonstrator --parse-only file  (check the parameter file and
//        stop)
#include <deal.II/base/mpi.h>

#include <morphing/tube_demonstrator.h>

#include <iostream>

int
main(int argc, char **argv)
{
  try
    {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      evar::TubeDemonstratorParameters         parameters;
      const std::string                        first = argc > 1 ? argv[1] : "";
      if (first == "--parse-only")
        {
          parameters.read(argc > 2 ? argv[2] : "");
          std::cout << "tube_demonstrator: " << argv[2]
                    << " is a valid parameter file." << std::endl;
          return 0;
        }
      parameters.read(argc > 1 ? argv[1] : "tube_demonstrator.prm");
      if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        evar::TubeDemonstrator(parameters).run();
    }
  catch (const std::exception &e)
    {
      std::cerr << "tube_demonstrator: " << e.what() << std::endl;
      return 1;
    }
  return 0;
}
