// The MULF fold (METHOD 4.1) must leave the stress state as it is: F_p <-
// F_u F_p with the F_u the body's element kernel evaluates the law with. For
// F-bar that is (J_0/J)^(1/3)(I + Grad u), not I + Grad u: folding the plain
// gradient changed the volumetric stress of every cell whose J differs from
// its centre value, and with a stiff bulk modulus (calcification, 887 MPa)
// the first residual after a fold was 100 times that of the next load step.
// Checked for the plain and the F-bar kernel: the Cauchy stress at every
// quadrature point before a fold (at u) equals the one after it (at u = 0),
// for a non-affine u (J varies inside each cell). (The residual does change:
// the fold moves the configuration in which equilibrium is taken back to the
// imaged one, which is MULF's point.)
#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  double
  fold_defect(const std::string &technology)
  {
    const std::string text =
      "set Bodies = block\nset Stages = none\nset Verbose = false\nset Output directory = mulf_fold_out\n"
      "subsection Mesh\n set Type = block\n set Block size = 1, 1, 1\n set Block cells = 2, 2, 2\nend\n"
      "subsection Body block\n set Element technology = " +
      technology +
      "\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 20\n end\nend\n";
    Simulation sim(MPI_COMM_SELF, text, true);
    sim.setup();
    SolidSystem<3> &s = sim.system();
    // u = 0.05 (x^2 y, y^2 z, z^2 x) + 0.02 (y, 0, 0): J varies inside each
    // cell.
    TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, MPI_COMM_SELF);
    for (const auto &node : s.nodes)
      {
        const Point<3> X    = s.reference_position(node);
        const double   v[3] = {0.05 * X[0] * X[0] * X[1] + 0.02 * X[1],
                               0.05 * X[1] * X[1] * X[2],
                               0.05 * X[2] * X[2] * X[0]};
        for (unsigned int d = 0; d < 3; ++d)
          u[node.dofs[d]] = v[d];
      }
    u.compress(VectorOperation::insert);
    s.set_solution(u);
    std::vector<SymmetricTensor<2, 3>> before, after;
    test_tools::for_each_point(s,
                               [&](const SymmetricTensor<2, 3> &sigma,
                                   const Point<3> &) {
                                 before.push_back(sigma);
                               });
    s.fold_prestress({types::material_id(0)});
    EXPECT_EQ(s.max_displacement(), 0.);
    test_tools::for_each_point(s,
                               [&](const SymmetricTensor<2, 3> &sigma,
                                   const Point<3> &) {
                                 after.push_back(sigma);
                               });
    EXPECT_EQ(before.size(), after.size());
    double largest = 0., diff = 0.;
    for (unsigned int q = 0; q < before.size(); ++q)
      {
        largest = std::max(largest, before[q].norm());
        diff    = std::max(diff, (after[q] - before[q]).norm());
      }
    std::cout << technology << ": largest |sigma| " << largest
              << " MPa, largest change by the fold " << diff << " MPa\n";
    EXPECT_GT(largest, 1e-3);
    return diff / largest;
  }
} // namespace

TEST(MulfFold, LeavesTheStressOfEachKernelAsItIs)
{
  EXPECT_LT(fold_defect("displacement"), 1e-12);
  EXPECT_LT(fold_defect("F-bar"), 1e-12);
}
