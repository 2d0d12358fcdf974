// Issue 16, acceptance: the MULF prestress result of the vessel rebuilt from
// the synthetic model's own surfaces, centreline and volume matches that of
// the synthetic model (largest displacement, largest von Mises stress, 3 %).
// prm/vessel_prestress.prm (wall and ILT, F-bar, tissue springs, 80 mmHg) on
// a coarse mesh (5 mm rings, 32 elements around, one wall and one ILT layer;
// two load steps, holds to 1e-4 mm as prm/evar_demo.prm) so that both runs
// take about a minute on 2 ranks. With 16 elements around the rebuilt model
// differs by 3.3 % in max |u|: its nodes lie on the rays from the centreline,
// the synthetic sac wall's on the rays from its eccentric centre, so the
// rebuilt polygon cuts the corners of the synthetic 16-gon (sagitta 0.46 mm
// at the 24 mm sac radius; 0.12 mm with 32 around).
#include <deal.II/base/mpi.h>

#include <deal.II/fe/fe_values.h>

#include <gtest/gtest.h>
#include <modules/core/tensor_utilities.h>
#include <modules/geometry/vessel_surface_export.h>
#include <modules/solver/simulation.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "../test_utilities.h"
#include "../unit/mesh_test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  const std::string work =
    std::filesystem::absolute("surface_vessel_prestress_output").string();

  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  /** prm/vessel_prestress.prm with the coarse resolution and @p extra appended. */
  std::string
  case_file(const std::string &name, const std::string &extra)
  {
    const std::string file = work + "/" + name + ".prm";
    if (root())
      {
        std::ifstream      in(mesh_testing::preset("vessel_prestress"));
        std::ostringstream text;
        text << in.rdbuf();
        std::ofstream out(file);
        out
          << text.str() << "\n# surface_vessel_prestress: coarse, quiet\n"
          << "set Output directory = " << work << "/output_" << name << "\n"
          << "set Output interval = 0\nset Verbose = false\nset Step observers = history\n"
          << "subsection Synthetic AAA\n set Axial element size = 5\n"
          << " set Circumferential elements = 32\n set Wall layers = 1\n set ILT layers = 1\nend\n"
          << "subsection Stage prestress\n set Number of steps = 2\n"
          << " set Prestress displacement tolerance = 1e-4\nend\n"
          << extra;
      }
    MPI_Barrier(MPI_COMM_WORLD);
    return file;
  }

  struct MulfResult
  {
    double       max_displacement = 0., max_von_mises = 0.;
    unsigned int cells = 0;
  };

  /**
   * Largest max |u| over the prestress steps (load and hold steps: the
   * displacement each step solves for before it is folded into F_p), and the
   * largest von Mises stress of the cell-averaged Cauchy stress (as the field
   * output and the 'vessel stress' observer) at the end.
   */
  MulfResult
  run_mulf(const std::string &prm_file)
  {
    Simulation sim(MPI_COMM_WORLD, prm_file);
    sim.run();
    MulfResult r;
    for (const auto &record : sim.history())
      r.max_displacement =
        std::max(r.max_displacement, record.max_displacement);
    SymmetricTensor<2, 3> sum;
    unsigned int          n = 0;
    Point<3>              last_cell_point;
    // for_each_point visits the quadrature points cell by cell.
    const unsigned int n_q = sim.system().quadrature.size();
    test_tools::for_each_point(
      sim.system(), [&](const SymmetricTensor<2, 3> &sigma, const Point<3> &) {
        sum += sigma;
        if (++n == n_q)
          {
            r.max_von_mises =
              std::max(r.max_von_mises,
                       von_mises(SymmetricTensor<2, 3>(sum / double(n_q))));
            sum = SymmetricTensor<2, 3>();
            n   = 0;
            ++r.cells;
          }
      });
    r.max_von_mises = Utilities::MPI::max(r.max_von_mises, MPI_COMM_WORLD);
    r.cells         = Utilities::MPI::sum(r.cells, MPI_COMM_WORLD);
    return r;
  }
} // namespace

TEST(SurfaceVesselPrestress, RoundTripMatchesTheSyntheticModel)
{
  if (root())
    {
      std::filesystem::remove_all(work);
      std::filesystem::create_directories(work);
    }
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string synthetic_prm = case_file("synthetic", "");
  // The synthetic model's files (rank 0), then the same case from them.
  const std::string files = work + "/files";
  if (root())
    {
      // The geometry subsections of the case file (the rest skipped).
      ParameterHandler prm;
      ModelGeometryBuilder::declare_parameters(prm);
      prm.parse_input(synthetic_prm, "", true);
      ModelGeometryBuilder builder;
      builder.parse_parameters(prm, work);
      write_synthetic_vessel_files(builder.synthetic, files);
    }
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string rebuilt_prm = case_file(
    "rebuilt",
    "subsection Geometry\n set Vessel source = surfaces\nend\n"
    "subsection Surface vessel\n"
    " set Lumen surface file = " +
      files +
      "/lumen.stl\n"
      " set Outer surface file = " +
      files +
      "/outer.stl\n"
      " set Centreline file = " +
      files +
      "/centreline.csv\n"
      " set Hounsfield volume file = " +
      files +
      "/hounsfield.vtk\n"
      " set Axial element size = 5\n set Circumferential elements = 32\n"
      " set Wall layers = 1\n set ILT layers = 1\n set Wall thickness = 1.5\n"
      " set Proximal landing zone = 10, 30\n set Distal landing zone = 92.5, 112.5\nend\n");

  const MulfResult a   = run_mulf(synthetic_prm);
  const MulfResult b   = run_mulf(rebuilt_prm);
  const auto       rel = [](const double x, const double y) {
    return std::abs(x - y) / std::abs(y);
  };
  if (root())
    std::cout << "quantity,synthetic,rebuilt,difference_percent\n"
              << "cells," << a.cells << ',' << b.cells << ",\n"
              << "mulf_max_displacement_mm," << a.max_displacement << ','
              << b.max_displacement << ','
              << 100. * rel(b.max_displacement, a.max_displacement) << '\n'
              << "mulf_max_von_mises_MPa," << a.max_von_mises << ','
              << b.max_von_mises << ','
              << 100. * rel(b.max_von_mises, a.max_von_mises) << '\n';
  // Something was solved: the 80 mmHg load moves the imaged geometry by a
  // fraction of a millimetre and stresses the wall to some 10^-1 MPa.
  EXPECT_GT(a.max_displacement, 0.01);
  EXPECT_GT(a.max_von_mises, 0.01);
  EXPECT_LT(rel(b.max_displacement, a.max_displacement), 0.03);
  EXPECT_LT(rel(b.max_von_mises, a.max_von_mises), 0.03);
}
