// evar_mesh: builds or reads every body of an EVAR model (METHOD section 1, 5)
// into one parallel::distributed::Triangulation<3>, writes it for ParaView
// (body id, Hounsfield field, boundary ids) and mesh_stats.csv with the
// measured geometry.
//   mpirun -np N evar_mesh case.prm
// With --write-surfaces it writes instead, for a synthetic vessel, the files
// a clinical user would bring (lumen.stl, outer.stl, centreline.csv,
// hounsfield.vtk: the inputs of 'Vessel source = surfaces', doc/patient.md):
//   evar_mesh --write-surfaces DIR [--noise MM] [--seed N] [--voxel-size MM]
//   [--ascii] case.prm
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_dgq.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_out_faces.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>
#include <modules/geometry/model_geometry.h>
#include <modules/geometry/vessel_surface_export.h>

#include <filesystem>
#include <fstream>
#include <iostream>

using namespace dealii;
using namespace evar;

namespace
{
  /** Boundary id of the face being written by DataOutFaces. */
  class BoundaryIdPostprocessor : public DataPostprocessorScalar<3>
  {
  public:
    BoundaryIdPostprocessor()
      : DataPostprocessorScalar<3>("boundary_id", update_default)
    {}

    void
    evaluate_scalar_field(const DataPostprocessorInputs::Scalar<3> &inputs,
                          std::vector<Vector<double>> &computed) const override
    {
      const auto   cell = inputs.template get_cell<3>();
      const double id   = cell->face(inputs.get_face_number())->boundary_id();
      for (auto &c : computed)
        c(0) = id;
    }
  };
} // namespace

int
main(int argc, char **argv)
{
  try
    {
      Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      const MPI_Comm                   comm = MPI_COMM_WORLD;
      const bool        root = Utilities::MPI::this_mpi_process(comm) == 0;
      const std::string usage =
        "usage: evar_mesh case.prm | evar_mesh --parse-only case.prm | evar_mesh "
        "--write-surfaces DIR [--noise MM] [--seed N] [--voxel-size MM] [--ascii] case.prm";
      const bool parse_only =
        argc == 3 && std::string(argv[1]) == "--parse-only";
      std::string         surfaces_dir;
      VesselExportOptions export_options;
      if (argc >= 4 && std::string(argv[1]) == "--write-surfaces")
        {
          surfaces_dir = argv[2];
          for (int i = 3; i + 1 < argc; ++i)
            {
              const std::string a = argv[i];
              if (a == "--ascii")
                export_options.binary = false;
              else
                {
                  AssertThrow(i + 2 < argc &&
                                (a == "--noise" || a == "--seed" ||
                                 a == "--voxel-size"),
                              ExcMessage("unknown or incomplete option '" + a +
                                         "'; " + usage));
                  const std::string v = argv[++i];
                  if (a == "--noise")
                    export_options.noise = std::stod(v);
                  else if (a == "--seed")
                    export_options.seed = std::stoul(v);
                  else
                    export_options.voxel_size = std::stod(v);
                }
            }
        }
      AssertThrow(argc == 2 || parse_only || !surfaces_dir.empty(),
                  ExcMessage(usage));
      const std::string prm_file = argv[parse_only ? 2 : argc - 1];
      AssertThrow(std::filesystem::exists(prm_file),
                  ExcMessage("Parameter file '" + prm_file + "' not found."));

      ParameterHandler prm;
      prm.declare_entry(
        "Output directory",
        ".",
        Patterns::DirectoryName(),
        "Where the mesh output and mesh_stats.csv go (relative to the current "
        "directory).");
      ModelGeometryBuilder::declare_parameters(prm);
      // Any evar case: the entries of its bodies, stages and solvers are
      // not the mesh's and are skipped.
      parse_input_file(prm, prm_file, true);
      if (parse_only)
        {
          ModelGeometryBuilder check;
          check.parse_parameters(
            prm, std::filesystem::path(prm_file).parent_path().string());
          if (root)
            std::cout << "evar_mesh: " << prm_file
                      << " is a valid parameter file." << std::endl;
          return 0;
        }
      if (!surfaces_dir.empty())
        {
          ModelGeometryBuilder builder;
          builder.parse_parameters(
            prm, std::filesystem::path(prm_file).parent_path().string());
          AssertThrow(
            builder.vessel_source == "synthetic",
            ExcMessage(
              "--write-surfaces needs 'Vessel source = synthetic' in '" +
              prm_file + "'."));
          if (root)
            write_synthetic_vessel_files(builder.synthetic,
                                         surfaces_dir,
                                         export_options);
          MPI_Barrier(comm);
          if (root)
            std::cout
              << "evar_mesh: wrote lumen.stl, outer.stl, centreline.csv, hounsfield.vtk "
                 "into "
              << surfaces_dir << std::endl;
          return 0;
        }
      const std::string out_dir = prm.get("Output directory");
      if (root)
        std::filesystem::create_directories(out_dir);
      MPI_Barrier(comm);

      ModelGeometryBuilder builder;
      builder.parse_parameters(
        prm, std::filesystem::path(prm_file).parent_path().string());
      const ModelGeometry geometry = builder.build();

      parallel::distributed::Triangulation<3> tria(comm);
      geometry.create_triangulation(tria);
      const MeshStatistics stats =
        measure_mesh(tria, geometry.measurement_input());

      // Cell data: body id, Hounsfield value at the cell centre, MPI rank.
      Vector<float> body(tria.n_active_cells()), hu(tria.n_active_cells()),
        rank(tria.n_active_cells());
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            body(cell->active_cell_index()) = cell->material_id();
            rank(cell->active_cell_index()) = cell->subdomain_id();
            if (geometry.has_vessel && (cell->material_id() == BodyIds::wall ||
                                        cell->material_id() == BodyIds::ilt))
              hu(cell->active_cell_index()) =
                geometry.vessel.hounsfield->value(cell->center());
          }
      {
        DataOut<3> data_out;
        data_out.attach_triangulation(tria);
        data_out.add_data_vector(body, "body_id", DataOut<3>::type_cell_data);
        data_out.add_data_vector(hu, "hounsfield", DataOut<3>::type_cell_data);
        data_out.add_data_vector(rank, "subdomain", DataOut<3>::type_cell_data);
        data_out.build_patches();
        const std::string pvtu = data_out.write_vtu_with_pvtu_record(
          out_dir + "/", "mesh", 0, comm, 4);
        if (root)
          {
            std::ofstream pvd(out_dir + "/mesh.pvd");
            DataOutBase::write_pvd_record(pvd, {{0., pvtu}});
          }
      }
      {
        DoFHandler<3>   dof_handler(tria);
        const FE_DGQ<3> fe(0);
        dof_handler.distribute_dofs(fe);
        Vector<double>          dummy(dof_handler.n_dofs());
        BoundaryIdPostprocessor postprocessor;
        DataOutFaces<3>         data_out(true);
        data_out.attach_dof_handler(dof_handler);
        data_out.add_data_vector(dummy, postprocessor);
        data_out.build_patches();
        const std::string pvtu = data_out.write_vtu_with_pvtu_record(
          out_dir + "/", "boundary", 0, comm, 4);
        if (root)
          {
            std::ofstream pvd(out_dir + "/boundary.pvd");
            DataOutBase::write_pvd_record(pvd, {{0., pvtu}});
          }
      }

      if (root)
        {
          stats.write_csv(out_dir + "/mesh_stats.csv");
          if (geometry.has_vessel)
            geometry.vessel.centreline.write_csv(out_dir +
                                                 "/vessel_centreline.csv");
          if (geometry.has_stent_graft)
            geometry.stent_graft.control_curve.write_csv(
              out_dir + "/sg_control_curve.csv");
          for (const auto &[name, value] : stats.rows)
            std::cout << name << ',' << value << '\n';
        }
    }
  catch (const std::exception &e)
    {
      std::cerr << "evar_mesh: " << e.what() << std::endl;
      return 1;
    }
  return 0;
}
