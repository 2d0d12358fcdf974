#pragma once

#include <map>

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

    /**
     * Write step @p time (pseudo-time); returns the .pvtu name. Every step is
     * listed in <base name>.pvd; with a @p series name also in
     * <base name>_<series>.pvd (one series per stage; spaces become '_').
     */
    std::string
    write(const SolidSystem<3> &system, const double time, const std::string &series = "");

    const std::string directory;
    const std::string base_name;

  private:
    std::vector<std::pair<double, std::string>>                        records;
    std::map<std::string, std::vector<std::pair<double, std::string>>> series_records;
  };
} // namespace evar
