// Automatic stabilisation of a stage (doc/method.md 4.5, D19): the viscous
// force f_s = (c / dxi) M_L (u - u_0) of SolidSystem::Stabilisation, on 1 and
// 2 ranks, on a block resting on tissue springs and pressed from the top:
// - the reported |f_s| and work of every stabilised step against the same
//   quantities computed here from the step's displacement change and the
//   lumped volumes of the uniform block mesh, which are written down here
//   (the tensor product of the 1D lumped lengths h/2, h, ..., h/2), not taken
//   from SolidSystem::lumped_volume();
// - lumped_volume() sums to the block volume;
// - the stabilisation's tangent is exact: Newton converges quadratically in
//   a stabilised step;
// - it damps: the first stabilised step moves the block less than the same
//   step without it;
// - the stage's closing step without the stabilisation ('<stage>
//   equilibrium') ends in the state of the run without any stabilisation.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <sstream>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double       c_stab = 2.; // MPa/mm
  constexpr double       size   = 2.; // mm, block edge
  constexpr unsigned int cells  = 2;

  std::string
  block_case(const double factor, const std::string &out)
  {
    return "set Bodies = block\nset Loads = top, tissue\nset Stages = press\n"
           "set Output interval = 0\nset Verbose = false\nset Output directory = " +
           out +
           "\n"
           "subsection Mesh\n set Type = block\n set Block size = 2, 2, 2\n set Block cells = 2, 2, 2\nend\n"
           "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 1\n end\nend\n"
           "subsection Load top\n set Boundary ids = 5\n set Value = 0\n set Unit = MPa\nend\n"
           "subsection Load tissue\n set Type = robin spring\n set Boundary ids = 4\n set Value = 0.5\n"
           " set Unit = MPa/mm\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 0: x, 2: y\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Absolute residual tolerance = 1e-13\n"
           // The convergence order from the step start (as the damping's
           // origin).
           " set Predictor = constant\nend\n"
           "subsection Stage press\n set End time = 1\n set Number of steps = 2\n"
           " set Load values = top: 0.2*xi\n set Stabilisation factor = " +
           std::to_string(factor) + "\nend\n";
  }

  /**
   * The block with its moduli, springs and load all multiplied by @p m, and
   * the stabilisation with 'Stabilisation scaling' = @p scaling.
   */
  std::string
  scaled_block_case(const double       factor,
                    const std::string &scaling,
                    const double       m,
                    const std::string &out)
  {
    const auto num = [](const double x) {
      std::ostringstream o;
      o << std::setprecision(17) << x;
      return o.str();
    };
    std::string text    = block_case(factor, out);
    const auto  replace = [&](const std::string &a, const std::string &b) {
      const auto i = text.find(a);
      ASSERT_NE(i, std::string::npos) << a;
      text.replace(i, a.size(), b);
    };
    replace("set c = 0.5", "set c = " + num(0.5 * m));
    replace("set Value = 0.5", "set Value = " + num(0.5 * m));
    replace("top: 0.2*xi", "top: " + num(0.2 * m) + "*xi");
    text += "subsection Stage press\n set Stabilisation scaling = " + scaling +
            "\nend\n";
    return text;
  }

  /** Lumped volume of the node at @p x of the uniform block: product of h/2 (ends) or h (inside). */
  double
  node_volume(const Point<3> &x)
  {
    const double h = size / cells;
    double       v = 1.;
    for (unsigned int d = 0; d < 3; ++d)
      v *=
        (std::abs(x[d]) < 1e-9 || std::abs(x[d] - size) < 1e-9) ? 0.5 * h : h;
    return v;
  }

  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  /** Sets up and runs @p sim; returns max|u| after its first step. */
  double
  run_recording_first_step(Simulation &sim)
  {
    sim.setup();
    double first = 0.;
    sim.step_callbacks.push_back([&](const StepRecord &r) {
      if (r.step == 1)
        first = sim.system().max_displacement();
    });
    sim.run();
    return first;
  }
} // namespace

TEST(Stabilisation, ReportedForceWorkTangentAndEquilibrium)
{
  // The run without stabilisation: the reference state and step.
  Simulation   plain(MPI_COMM_WORLD,
                   block_case(0., "stabilisation_plain_out"),
                   true);
  const double plain_first_step = run_recording_first_step(plain);
  ASSERT_EQ(plain.history().size(), 2u)
    << "no equilibrium step without stabilisation";

  Simulation sim(MPI_COMM_WORLD, block_case(c_stab, "stabilisation_out"), true);
  sim.setup();
  SolidSystem<3> &s = sim.system();

  // lumped_volume() sums to the block volume per component.
  const auto   m = s.lumped_volume({0});
  const double total =
    Utilities::MPI::sum(std::accumulate(m.begin(), m.end(), 0.),
                        MPI_COMM_WORLD);
  EXPECT_NEAR(total, 3. * size * size * size, 1e-12);

  // Expected |f_s| and work of every step from the displacement change.
  TrilinosWrappers::MPI::Vector u_before(s.locally_owned_dofs, MPI_COMM_WORLD);
  u_before                = 0.;
  double       first_step = 0., worst_force = 0., worst_work = 0.;
  unsigned int stabilised_steps = 0;
  sim.step_callbacks.push_back([&](const StepRecord &r) {
    if (r.step == 1)
      first_step = s.max_displacement();
    const double dxi = 0.5;
    double       f2 = 0., work = 0.;
    for (const auto &node : s.nodes)
      if (node.owned)
        for (const auto dof : node.dofs)
          {
            const double du = s.solution[dof] - u_before[dof];
            const double f =
              c_stab / dxi * node_volume(node.mesh_position) * du;
            f2 += f * f;
            work += f * du;
          }
    f2   = Utilities::MPI::sum(f2, MPI_COMM_WORLD);
    work = Utilities::MPI::sum(work, MPI_COMM_WORLD);
    if (!r.hold)
      {
        ++stabilised_steps;
        ASSERT_GT(r.stabilisation_force, 0.);
        worst_force = std::max(worst_force,
                               std::abs(r.stabilisation_force - std::sqrt(f2)) /
                                 std::sqrt(f2));
        worst_work =
          std::max(worst_work, std::abs(r.stabilisation_work - work) / work);
        const double order = test_tools::best_newton_order(r.residual_history);
        if (root())
          std::cout << "stabilised step " << r.step << ": |f_s| "
                    << r.stabilisation_force << " N (here " << std::sqrt(f2)
                    << "), work " << r.stabilisation_work << " N mm (here "
                    << work << "), f_e " << r.force_level << " N, Newton order "
                    << order << '\n';
        EXPECT_GT(order, 1.8) << "step " << r.step;
      }
    else
      {
        EXPECT_EQ(r.stage, "press equilibrium");
        EXPECT_EQ(r.stabilisation_force, 0.);
      }
    for (const auto i : s.locally_owned_dofs)
      u_before[i] = s.solution[i];
    u_before.compress(VectorOperation::insert);
  });
  sim.run();

  EXPECT_EQ(stabilised_steps, 2u);
  ASSERT_EQ(sim.history().size(), 3u);
  EXPECT_EQ(sim.history().back().stage, "press equilibrium");
  EXPECT_LT(worst_force, 1e-10);
  EXPECT_LT(worst_work, 1e-10);
  // Damping: the stabilised first step moves less.
  EXPECT_LT(first_step, 0.95 * plain_first_step);
  // The closing step without stabilisation: the plain run's equilibrium.
  const double diff = test_tools::relative_difference(sim.system(),
                                                      plain.system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout
      << "first step max |u|: " << first_step << " mm stabilised, "
      << plain_first_step
      << " mm plain; final state against the plain run: relative difference "
      << diff << '\n';
  EXPECT_LT(diff, 1e-9);
}

TEST(Stabilisation, RelaxationStepsCreepToTheEquilibrium)
{
  // Strong damping: the two load steps end far from equilibrium; the
  // stabilised hold steps at the stage end ('press relaxation') reduce |f_s|
  // step by step until it is below the tolerance times the stage's largest,
  // and the closing step without stabilisation finds the plain run's state.
  Simulation plain(MPI_COMM_WORLD,
                   block_case(0., "stabilisation_plain2_out"),
                   true);
  plain.setup();
  plain.run();
  const std::string extra =
    "subsection Stage press\n set Stabilisation relaxation steps = 40\n"
    " set Stabilisation relaxation tolerance = 1e-3\nend\n";
  Simulation sim(MPI_COMM_WORLD,
                 block_case(20., "stabilisation_relax_out") + extra,
                 true);
  sim.setup();
  sim.run();
  const auto  &h       = sim.history();
  double       largest = 0., previous = 1e300;
  unsigned int relaxation = 0;
  for (const auto &r : h)
    {
      if (r.stage == "press")
        largest = std::max(largest, r.stabilisation_force);
      if (r.stage == "press relaxation")
        {
          ++relaxation;
          EXPECT_LT(r.stabilisation_force, previous)
            << "relaxation step " << relaxation;
          previous = r.stabilisation_force;
        }
    }
  ASSERT_GT(relaxation, 1u);
  EXPECT_LT(relaxation, 40u);
  ASSERT_GE(h.size(), 2u);
  EXPECT_LE(h[h.size() - 2].stabilisation_force, 1e-3 * largest);
  EXPECT_EQ(h.back().stage, "press equilibrium");
  const double diff = test_tools::relative_difference(sim.system(),
                                                      plain.system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "relaxation: " << relaxation << " steps, |f_s| " << largest
              << " -> " << previous << " N; equilibrium step "
              << h.back().newton_iterations
              << " Newton iterations; against the plain run " << diff << '\n';
  EXPECT_LT(diff, 1e-9);
}

TEST(Stabilisation, StiffnessScalingDampsInProportionToTheStiffness)
{
  // 'Stabilisation scaling = stiffness': damping (c / dxi) |K_ii| of the
  // tangent at the step start. The same block with every modulus, spring and
  // load doubled has twice the tangent and twice the forces: its stabilised
  // steps must move exactly as the original's (the damping doubles with the
  // stiffness) and carry twice the force, while the volume-scaled damping
  // (which does not double) moves it differently. The closing step without
  // stabilisation ends in the plain run's state.
  const auto first_steps = [](const std::string &text) {
    Simulation sim(MPI_COMM_WORLD, text, true);
    sim.setup();
    std::vector<std::pair<double, double>> steps; // max|u|, |f_s|
    sim.step_callbacks.push_back([&](const StepRecord &r) {
      if (r.stage == "press")
        steps.emplace_back(sim.system().max_displacement(),
                           r.stabilisation_force);
    });
    sim.run();
    return steps;
  };
  const auto a = first_steps(
    scaled_block_case(0.05, "stiffness", 1., "stabilisation_stiff1_out"));
  const auto b = first_steps(
    scaled_block_case(0.05, "stiffness", 2., "stabilisation_stiff2_out"));
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), a.size());
  for (unsigned int k = 0; k < a.size(); ++k)
    {
      EXPECT_GT(a[k].second, 0.);
      EXPECT_NEAR(b[k].first, a[k].first, 1e-8 * a[k].first) << "step " << k;
      EXPECT_NEAR(b[k].second, 2. * a[k].second, 1e-7 * a[k].second)
        << "step " << k;
    }
  const auto va =
    first_steps(scaled_block_case(2., "volume", 1., "stabilisation_vol1_out"));
  const auto vb =
    first_steps(scaled_block_case(2., "volume", 2., "stabilisation_vol2_out"));
  ASSERT_EQ(va.size(), vb.size());
  const double volume_change =
    std::abs(vb[0].first - va[0].first) / va[0].first;
  EXPECT_GT(volume_change, 1e-3)
    << "the test would not tell the scalings apart";

  // Damped, then the plain equilibrium.
  Simulation   plain(MPI_COMM_WORLD,
                   block_case(0., "stabilisation_plain3_out"),
                   true);
  const double plain_first = run_recording_first_step(plain);
  Simulation   sim(
    MPI_COMM_WORLD,
    scaled_block_case(0.05, "stiffness", 1., "stabilisation_stiff_out"),
    true);
  sim.setup();
  sim.run();
  EXPECT_LT(a[0].first, plain_first);
  EXPECT_EQ(sim.history().back().stage, "press equilibrium");
  const double diff = test_tools::relative_difference(sim.system(),
                                                      plain.system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "stiffness scaling: max|u| of the first step " << a[0].first
              << " (doubled case " << b[0].first << ", plain " << plain_first
              << "), |f_s| " << a[0].second << " / " << b[0].second
              << " N; volume scaling changes the first step by "
              << volume_change << "; against the plain run " << diff << '\n';
  EXPECT_LT(diff, 1e-9);
}
