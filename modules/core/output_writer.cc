#include <deal.II/base/mpi.h>

#include <deal.II/numerics/data_out.h>

#include <modules/core/atomic_file.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/output_writer.h>
#include <modules/core/solid_system.h>
#include <modules/core/tensor_utilities.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace evar
{
  OutputWriter::OutputWriter(const std::string &dir, const std::string &name)
    : directory(dir)
    , base_name(name)
  {}

  CellResults::CellResults(const SolidSystem<3> &s)
    : system(s)
    , local_u(s.fe.dofs_per_cell)
  {}

  void
  CellResults::average(const DoFHandler<3>::active_cell_iterator &cell,
                       SymmetricTensor<2, 3>                     &cauchy_stress,
                       SymmetricTensor<2, 3> &green_lagrange_strain,
                       double                &jacobian)
  {
    cell->get_dof_values(system.solution, local_u);
    const auto     states = system.quadrature_point_states.get_data(cell);
    const Body<3> &b      = system.body(cell->material_id());
    CellContext<3> ctx;
    ctx.cell               = cell;
    ctx.local_displacement = &local_u;
    ctx.states             = &states;
    ctx.law                = b.law.get();
    ctx.law_ad =
      b.law_ad.get(); // EAS and solid-shell solve their local problem with it
    b.kernel->point_results(ctx, results);
    cauchy_stress         = 0.;
    green_lagrange_strain = 0.;
    jacobian              = 0.;
    for (const auto &r : results)
      {
        cauchy_stress += r.cauchy_stress / results.size();
        green_lagrange_strain += r.green_lagrange_strain / results.size();
        jacobian += r.jacobian / results.size();
      }
  }

  double
  largest_von_mises(const SolidSystem<3> &system, const types::material_id body)
  {
    CellResults cell_results(system);
    double      largest = 0.;
    for (const auto &cell : system.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == body)
        {
          SymmetricTensor<2, 3> sigma, E;
          double                J = 0.;
          cell_results.average(cell, sigma, E, J);
          largest = std::max(largest, von_mises(sigma));
        }
    return Utilities::MPI::max(largest, system.mpi_communicator);
  }

  std::string
  OutputWriter::write(const SolidSystem<3> &system,
                      const double          time,
                      const std::string    &series)
  {
    const MPI_Comm comm = system.mpi_communicator;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::filesystem::create_directories(directory);
    MPI_Barrier(comm);

    const unsigned int         n_cells = system.triangulation.n_active_cells();
    std::vector<Vector<float>> stress(6, Vector<float>(n_cells));
    Vector<float> vm(n_cells), e_max(n_cells), detF(n_cells), body(n_cells),
      rank(n_cells);
    // Material fields (METHOD section 3), cell averages.
    Vector<float> diameter(n_cells), blend(n_cells), depth(n_cells),
      hu(n_cells);
    // Vessel cells with a lumen face covered by the SG (after the pressure
    // switch, METHOD 4.4).
    Vector<float>              covered(n_cells);
    std::vector<Vector<float>> fibre(3, Vector<float>(n_cells));
    const char                *names[6]  = {"cauchy_xx",
                                            "cauchy_yy",
                                            "cauchy_zz",
                                            "cauchy_xy",
                                            "cauchy_xz",
                                            "cauchy_yz"};
    const unsigned int         idx[6][2] = {
              {0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};

    CellResults cell_results(system);
    for (const auto &cell : system.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto states = system.quadrature_point_states.get_data(cell);
          SymmetricTensor<2, 3> sigma, E;
          double                J = 0.;
          cell_results.average(cell, sigma, E, J);
          const unsigned int c = cell->active_cell_index();
          for (unsigned int k = 0; k < 6; ++k)
            stress[k][c] = sigma[idx[k][0]][idx[k][1]];
          for (const auto &st : states)
            {
              const double w = 1. / states.size();
              diameter[c] += w * st->fields.vessel_diameter;
              blend[c] += w * st->fields.blend_weight;
              depth[c] += w * st->fields.ilt_relative_depth;
              hu[c] += w * st->fields.hounsfield;
              if (!st->fields.fibre_directions.empty())
                for (unsigned int d = 0; d < 3; ++d)
                  fibre[d][c] += w * st->fields.fibre_directions[0][d];
            }
          vm[c]    = von_mises(sigma);
          e_max[c] = eigenvalues(E)[0];
          detF[c]  = J;
          body[c]  = cell->material_id();
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == BoundaryIds::lumen_covered)
              covered[c] = 1.;
          rank[c] = cell->subdomain_id();
        }

    DataOut<3> data_out;
    data_out.attach_dof_handler(system.dof_handler);
    std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      3, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(system.solution,
                             std::vector<std::string>(3, "displacement"),
                             DataOut<3>::type_dof_data,
                             vec);
    for (unsigned int k = 0; k < 6; ++k)
      data_out.add_data_vector(stress[k], names[k], DataOut<3>::type_cell_data);
    data_out.add_data_vector(vm, "von_mises", DataOut<3>::type_cell_data);
    data_out.add_data_vector(e_max,
                             "max_principal_green_lagrange",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(detF, "det_F", DataOut<3>::type_cell_data);
    data_out.add_data_vector(body, "body_id", DataOut<3>::type_cell_data);
    data_out.add_data_vector(rank, "mpi_rank", DataOut<3>::type_cell_data);
    data_out.add_data_vector(diameter,
                             "vessel_diameter",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(blend, "blend_weight", DataOut<3>::type_cell_data);
    data_out.add_data_vector(depth,
                             "ilt_relative_depth",
                             DataOut<3>::type_cell_data);
    data_out.add_data_vector(hu, "hounsfield", DataOut<3>::type_cell_data);
    data_out.add_data_vector(covered,
                             "covered_lumen",
                             DataOut<3>::type_cell_data);
    const char *fibre_names[3] = {"fibre_1_x", "fibre_1_y", "fibre_1_z"};
    for (unsigned int d = 0; d < 3; ++d)
      data_out.add_data_vector(fibre[d],
                               fibre_names[d],
                               DataOut<3>::type_cell_data);
    std::vector<typename Coupling<3>::OutputField> coupling_fields;
    for (const auto &c : system.couplings)
      c->output_fields(system, coupling_fields);
    for (const auto &f : coupling_fields)
      {
        std::vector<DataComponentInterpretation::DataComponentInterpretation>
          kind(3,
               f.component_names[0] == f.component_names[1] ?
                 DataComponentInterpretation::component_is_part_of_vector :
                 DataComponentInterpretation::component_is_scalar);
        data_out.add_data_vector(f.values,
                                 f.component_names,
                                 DataOut<3>::type_dof_data,
                                 kind);
      }
    data_out.build_patches(system.reference_mapping(), system.fe.degree);

    // Whole files or none (an interrupted run leaves no truncated file that
    // a reader takes for complete): the pieces and the .pvtu are written
    // into a hidden directory of their own, moved next to the others once
    // every rank has finished its piece (pieces first, the .pvtu last), and
    // the .pvd index is replaced in one piece (AtomicFile).
    const unsigned int counter = records.size();
    const bool         root    = Utilities::MPI::this_mpi_process(comm) == 0;
    const std::string  partial = directory + "/.partial_" + base_name + "_" +
                                Utilities::int_to_string(counter, 4);
    if (root)
      std::filesystem::create_directories(partial);
    MPI_Barrier(comm);
    const std::string pvtu = data_out.write_vtu_with_pvtu_record(
      partial + "/", base_name, counter, comm, 4, 8);
    MPI_Barrier(comm);
    if (root)
      {
        for (const auto &entry : std::filesystem::directory_iterator(partial))
          if (entry.path().filename() != pvtu)
            std::filesystem::rename(entry.path(),
                                    directory + "/" +
                                      entry.path().filename().string());
        std::filesystem::rename(partial + "/" + pvtu, directory + "/" + pvtu);
        std::filesystem::remove(partial);
      }
    records.emplace_back(time, pvtu);
    if (!series.empty())
      series_records[series].emplace_back(time, pvtu);
    if (root)
      {
        std::ostringstream pvd;
        DataOutBase::write_pvd_record(pvd, records);
        AtomicFile::write(directory + "/" + base_name + ".pvd", pvd.str());
        if (!series.empty())
          {
            std::string name = series;
            std::replace(name.begin(), name.end(), ' ', '_');
            std::ostringstream stage_pvd;
            DataOutBase::write_pvd_record(stage_pvd, series_records[series]);
            AtomicFile::write(directory + "/" + base_name + "_" + name + ".pvd",
                              stage_pvd.str());
          }
      }
    return pvtu;
  }
} // namespace evar
