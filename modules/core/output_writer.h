#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/lac/vector.h>

#include <modules/core/cell_kernel.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace evar
{
  using namespace dealii;

  template <int dim>
  class SolidSystem;

  /**
   * Cell averages over the quadrature points of what the cell's kernel
   * reports (CellKernel::point_results()): Cauchy stress, Green-Lagrange
   * strain of the total F, det F. What the field output writes per cell.
   */
  class CellResults
  {
  public:
    explicit CellResults(const SolidSystem<3> &system);

    /** The averages on the locally owned @p cell. */
    void
    average(const DoFHandler<3>::active_cell_iterator &cell,
            SymmetricTensor<2, 3>                     &cauchy_stress,
            SymmetricTensor<2, 3>                     &green_lagrange_strain,
            double                                    &jacobian);

  private:
    const SolidSystem<3>       &system;
    Vector<double>              local_u;
    std::vector<PointResult<3>> results;
  };

  /** The largest cell-average von Mises Cauchy stress (MPa) of @p body over all ranks. Collective. */
  double
  largest_von_mises(const SolidSystem<3>    &system,
                    const types::material_id body);

  /**
   * Field output: one .pvtu (+ one .vtu per rank) per output step and a .pvd
   * collection over pseudo-time that ParaView opens. Fields: displacement
   * (nodal), and per cell (averaged over its quadrature points) Cauchy
   * stress, von Mises stress, maximum principal Green-Lagrange strain, det F,
   * body id, MPI rank and the material fields (vessel diameter, blend weight,
   * ILT relative depth, Hounsfield value, first fibre direction). Positions
   * are the stress-free reference
   * configuration; "Warp by vector" with the displacement shows the current
   * one.
   */
  class OutputWriter
  {
  public:
    OutputWriter(const std::string &directory,
                 const std::string &base_name = "solution");

    /**
     * Write step @p time (pseudo-time); returns the .pvtu name. Every step is
     * listed in <base name>.pvd; with a @p series name also in
     * <base name>_<series>.pvd (one series per stage; spaces become '_').
     */
    std::string
    write(const SolidSystem<3> &system,
          const double          time,
          const std::string    &series = "");

    const std::string directory;
    const std::string base_name;

    /** The steps written so far (a checkpoint keeps them so that the .pvd files
     * continue). */
    std::vector<std::pair<double, std::string>> records;
    std::map<std::string, std::vector<std::pair<double, std::string>>>
      series_records;
  };
} // namespace evar
