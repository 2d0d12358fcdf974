#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <utility>
#include <vector>

namespace evar
{
  using namespace dealii;

  template <int dim>
  class SolidSystem;

  /**
   * Field output: one .pvtu (+ one .vtu per rank) per output step and a .pvd
   * collection over pseudo-time that ParaView opens. Fields: displacement
   * (nodal), and per cell (averaged over its quadrature points) Cauchy
   * stress, von Mises stress, maximum principal Green-Lagrange strain, det F,
   * body id, MPI rank and the material fields (vessel diameter, blend weight,
   * ILT relative depth, Hounsfield value, first fibre direction). Positions
   * are the stress-free reference
   * configuration; "Warp by vector" with the displacement shows the current one.
   */
  class OutputWriter
  {
  public:
    OutputWriter(const std::string &directory, const std::string &base_name = "solution");

    /** Write step @p time (pseudo-time); returns the .pvtu name. */
    std::string
    write(const SolidSystem<3> &system, const double time);

    const std::string directory;
    const std::string base_name;

  private:
    std::vector<std::pair<double, std::string>> records;
  };
} // namespace evar
