// A test step observer (tests/restart/): at the end of the run every rank
// writes its owned nodes (body, mesh position, u, reference shift) and its
// owned cells (centre, F_p averaged over the quadrature points) to
// <output>/nodal_final_<rank>.csv and cells_final_<rank>.csv, with 17
// digits, so that a script can compare the final fields of two runs on any
// numbers of ranks (sorted by body and position).
#include <deal.II/base/mpi.h>

#include <modules/solver/step_observer.h>

#include <fstream>
#include <iomanip>

namespace evar::test_plugins
{
  class NodalDumpObserver : public StepObserver
  {
  public:
    void
    finish() override
    {
      const auto        &s = get_system();
      const unsigned int rank =
        Utilities::MPI::this_mpi_process(get_mpi_communicator());
      {
        std::ofstream out(get_output_directory() + "/nodal_final_" +
                          std::to_string(rank) + ".csv");
        out << "body,X,Y,Z,u_x,u_y,u_z,shift_x,shift_y,shift_z\n"
            << std::setprecision(17);
        for (const auto &n : s.nodes)
          if (n.owned)
            {
              out << static_cast<unsigned int>(n.body);
              for (unsigned int d = 0; d < 3; ++d)
                out << ',' << n.mesh_position[d];
              for (unsigned int d = 0; d < 3; ++d)
                out << ',' << s.solution[n.dofs[d]];
              for (unsigned int d = 0; d < 3; ++d)
                out << ',' << s.reference_shift[n.dofs[d]];
              out << '\n';
            }
      }
      std::ofstream out(get_output_directory() + "/cells_final_" +
                        std::to_string(rank) + ".csv");
      out
        << "body,X,Y,Z,Fp_00,Fp_01,Fp_02,Fp_10,Fp_11,Fp_12,Fp_20,Fp_21,Fp_22\n"
        << std::setprecision(17);
      for (const auto &cell : s.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            Tensor<2, 3> F;
            const auto   states = s.quadrature_point_states.get_data(cell);
            for (const auto &q : states)
              F += q->prestress_deformation_gradient /
                   static_cast<double>(states.size());
            const Point<3> c = cell->center();
            out << static_cast<unsigned int>(cell->material_id()) << ',' << c[0]
                << ',' << c[1] << ',' << c[2];
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                out << ',' << F[i][j];
            out << '\n';
          }
    }
  };

  EVAR_REGISTER_STEP_OBSERVER(
    NodalDumpObserver,
    "test nodal dump",
    "Test observer: at the end of the run, every rank's owned nodes (u, reference shift) "
    "and cells (mean F_p) in nodal_final_<rank>.csv and cells_final_<rank>.csv.")
} // namespace evar::test_plugins
