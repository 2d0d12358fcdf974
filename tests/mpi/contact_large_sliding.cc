// Issue 6, verification: large sliding on a curved master. A block (slave)
// is pressed radially onto the outer surface of a thick cylindrical segment
// (master, radius 10 mm, 20 elements along an 80 degree arc, element length
// 0.70 mm) and then turned about the cylinder axis by 24 degrees (6 master
// elements) by a prescribed motion of its top face, frictionless. Every step
// converges (Simulation throws otherwise), Newton is quadratic (the tangent
// is the exact derivative of the discrete residual, and the contact set
// stays the same while sliding), and the normal force varies smoothly:
// for the continuum the state is invariant under the rotation, so the force
// is constant; on the faceted Q1 surfaces it ripples with the master
// element period, but a master element boundary must not make it jump.
// 1 and 2 ranks give the same displacement. The sparsity pattern's margin
// (the coupling's 'Pattern margin') keeps the pattern over many sliding
// steps, where without it each pair sliding into the candidates rebuilds it,
// and gives the same displacement.
#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "../contact_test_tools.h"
#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  constexpr double deg    = numbers::PI / 180.;
  constexpr double radius = 10.;
  constexpr double press  = 0.03; // radial displacement of the block top (mm)
  constexpr double turn =
    24. * deg; // rotation while sliding (rad): 6 master elements
  constexpr unsigned int n_slide_steps =
    48; // an eighth of a master element per step

  // Master (body 1): r in [8, 10], theta in [-40, 40] deg from +z towards
  // +x, 20 x 1 x 3 cells, y in [0, 1]. Block (body 2): r in [10, 11], theta
  // in [-18, -6] deg (3 master elements), 5 x 1 x 2 cells. x = r sin(theta),
  // z = r cos(theta): the cylinder axis is the y axis. Ids: master inner
  // arc 1 (fixed), master outer arc 2 (master), block inner arc 3 (slave),
  // block top 4 (prescribed), y = 0 and y = 1: 5 (rollers), others 0.
  void
  cylinder_and_block(Triangulation<3> &tria)
  {
    test_tools::make_blocks(
      tria,
      {{Point<3>(0, 0, 0), Point<3>(1, 1, 1), {20, 1, 3}, 1},
       {Point<3>(0, 0, 0), Point<3>(1, 1, 1), {5, 1, 2}, 2}},
      [](const Point<3> &X, unsigned int b) {
        const double theta =
          b == 0 ? (-40. + 80. * X[0]) * deg : (-18. + 12. * X[0]) * deg;
        const double r = b == 0 ? 8. + 2. * X[2] : radius + X[2];
        return Point<3>(r * std::sin(theta), X[1], r * std::cos(theta));
      });
    test_tools::set_boundary_ids(
      tria, [](const Point<3> &c, types::material_id m) -> types::boundary_id {
        const double r = std::sqrt(c[0] * c[0] + c[2] * c[2]);
        if (std::abs(c[1]) < 1e-12 || std::abs(c[1] - 1.) < 1e-12)
          return 5;
        if (m == 1)
          return r < 8.1 ? 1 : r > 9.9 ? 2 : 0;
        return r < 10.1 ? 3 : r > 10.9 ? 4 : 0;
      });
  }

  // Stage press (t in [0, 1], 2 steps): the block top moves radially in by
  // 'press'. Stage slide (t in [1, 2]): it turns about the y axis by
  // 'turn', u = R(phi) (1 - d / r) X - X.
  std::string
  case_text(const std::string &solver,
            const double       friction,
            const bool         pattern_margin = true)
  {
    const std::string d   = "(" + std::to_string(press) + "*min(t, 1))";
    const std::string phi = "(" + std::to_string(turn) + "*max(t - 1, 0))";
    const std::string s   = "(1 - " + d + "/sqrt(x^2 + z^2))";
    return "set Bodies = cylinder, block\nset Stages = press, slide\n"
           "set Couplings = contact\nset Output interval = 0\nset Verbose = false\n"
           "set Output directory = contact_sliding_out\n"
           "subsection Body cylinder\n set Material id = 1\n subsection neo-Hooke\n  set c = 5\n"
           "  set beta = 2\n end\nend\n"
           "subsection Body block\n set Material id = 2\n subsection neo-Hooke\n  set c = 0.5\n"
           "  set beta = 2\n end\nend\n"
           "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 3\n"
           " set Master surface = 2\n set Friction coefficient = " +
           std::to_string(friction) +
           "\n set Pattern margin = " + (pattern_margin ? "true" : "false") +
           "\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 1: xyz, 5: y\n"
           " set Prescribed boundary ids = 4\n set Prescribed components = xz\n"
           " set Prescribed displacement = " +
           s + "*(x*cos(" + phi + ") + z*sin(" + phi + ")) - x; 0; " + s +
           "*(z*cos(" + phi + ") - x*sin(" + phi +
           ")) - z\nend\n"
           "subsection Linear solver\n set Type = " +
           solver +
           "\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
           " set Relative increment tolerance = 1e-12\n set Absolute residual tolerance = 1e-14\n"
           " set Maximum iterations = 30\n"
           // The convergence order from the last converged state (the linear
           // predictor starts nearer the solution: fewer iterations, whose
           // rate estimate round-off spoils sooner).
           " set Predictor = constant\nend\n"
           "subsection Stage press\n set End time = 1\n set Number of steps = 2\nend\n"
           "subsection Stage slide\n set End time = 2\n set Number of steps = " +
           std::to_string(n_slide_steps) + "\nend\n";
  }

  // Newton's order from the increments: |du_k+1| estimates the error of
  // iterate k. The first two entries are skipped: iterate 0 has none, and
  // the first increment carries the prescribed motion of the step.
  double
  increment_order(const StepRecord &r)
  {
    if (r.increment_history.size() < 3)
      return 0.;
    return test_tools::best_newton_order(
      std::vector<double>(r.increment_history.begin() + 2,
                          r.increment_history.end()),
      1e-9);
  }

  void
  print_sequence(const StepRecord &r)
  {
    std::cout << "  t = " << std::setw(8) << r.time << ": |R| =";
    for (const double v : r.residual_history)
      std::cout << ' ' << std::setprecision(3) << v;
    std::cout << std::setprecision(6) << "  order "
              << test_tools::best_newton_order(r.residual_history) << '\n';
    std::cout << "               |du| =";
    for (const double v : r.increment_history)
      std::cout << ' ' << std::setprecision(3) << v;
    std::cout << std::setprecision(6) << "  order " << increment_order(r)
              << '\n';
  }
} // namespace

namespace
{
  void
  check_sliding(const double friction)
  {
    Simulation sim(MPI_COMM_WORLD, case_text("direct", friction), true);
    sim.mesh_builder = cylinder_and_block;
    std::vector<double> force, time;
    sim.step_callbacks.push_back([&](const StepRecord &r) {
      force.push_back(
        test_tools::coupling(sim, "contact").normal_force({}, MPI_COMM_WORLD));
      time.push_back(r.time);
    });
    sim.run();
    const auto &h = sim.history();
    ASSERT_EQ(force.size(), h.size());
    ASSERT_NEAR(h.back().time, 2., 1e-12);
    unsigned int cutbacks = 0;
    for (const auto &r : h)
      cutbacks += r.cutbacks;

    if (root())
      {
        const double arc = 80. * deg * radius / 20.;
        std::cout << "large sliding, mu = " << friction << ": master element "
                  << arc << " mm, slide " << turn * radius / arc
                  << " master elements, " << cutbacks << " cutbacks\n"
                  << std::setw(8) << "t" << std::setw(12) << "arc (mm)"
                  << std::setw(12) << "N (N)" << std::setw(14) << "dN/N"
                  << std::setw(8) << "Newton" << std::setw(9) << "cutback"
                  << '\n';
        for (unsigned int k = 0; k < h.size(); ++k)
          std::cout << std::setw(8) << time[k] << std::setw(12)
                    << std::max(time[k] - 1., 0.) * turn * radius
                    << std::setw(12) << force[k] << std::setw(14)
                    << (k > 0 ? force[k] / force[k - 1] - 1. : 0.)
                    << std::setw(8) << h[k].newton_iterations << std::setw(9)
                    << h[k].cutbacks << '\n';
      }
    // Every step converges at its planned size: with the exact tangent Newton
    // needs no cutback on a conforming contact whose active set does not
    // change.
    EXPECT_EQ(cutbacks, 0u);
    // Newton residuals of the press and of slide steps at the start, in the
    // middle and at the end.
    const std::vector<unsigned int> shown = {
      1,
      2,
      3,
      static_cast<unsigned int>(h.size() / 2),
      static_cast<unsigned int>(h.size() / 2 + 1),
      static_cast<unsigned int>(h.size() - 1)};
    if (root())
      std::cout << "Newton residual sequences:\n";
    for (const unsigned int k : shown)
      {
        if (root())
          print_sequence(h[k]);
        // Quadratic: the coupling's tangent is the exact derivative of the
        // discrete residual and the contact set does not change while
        // sliding. The sliding steps give |R| = 1.7e-2, 5.6e-6, 2.8e-11,
        // 2e-14, whose triple estimator says only 1.5: the first residual
        // sits in a stiff mode (|du| / |R| = 0.083 mm/N), the second in a soft
        // one (|du| / |R| = 1.05 mm/N), so |R_k+1| / |R_k|^2 is not constant
        // although Newton is quadratic. 'Tangent check' on this case shows
        // it: the linearisation's defect falls as a (1.7e-4, 1.7e-6 at a =
        // 1e-2, 1e-4), and |R_k+1| equals the Newton remainder R''(du, du) / 2
        // (5.63e-6 against 5.629e-6). The increments (the error) converge at
        // order 2.4: 1.43e-3, 5.92e-6, 1.04e-11 mm. A relative tangent error
        // of 1e-3 would make the last fall linear, 5.92e-9.
        EXPECT_GT(test_tools::best_newton_order(h[k].residual_history), 1.45)
          << "t = " << h[k].time;
        if (k > 2) // the sliding steps (the press ends in a new contact set)
          EXPECT_GT(increment_order(h[k]), 1.8) << "t = " << h[k].time;
      }
    // Smooth normal force. Physically constant; the faceted surfaces (master
    // chord sag R (1 - cos 2 deg) = 6e-3 mm against the 0.03 mm press) make it
    // ripple with the master element period. A step changes the sliding
    // position by an eighth of a master element; a slave face losing or gaining
    // a master face at an element boundary would change the force by about a
    // fifth (5 slave faces carry it): 2 % per step separates the two.
    // From the second slide step on: the first one turns the press state
    // (with friction: sticking) into sliding, a physical change.
    double lo = force[2], hi = force[2];
    for (unsigned int k = 3; k < force.size(); ++k)
      {
        EXPECT_LT(std::abs(force[k] / force[k - 1] - 1.), 2e-2)
          << "t = " << time[k];
        lo = std::min(lo, force[k]);
        hi = std::max(hi, force[k]);
      }
    if (root())
      std::cout << "normal force while sliding: min " << lo << " N, max " << hi
                << " N, (max - min) / max = " << (hi - lo) / hi << '\n';
    EXPECT_GT(lo, 0.);
    // Over the whole slide (press end to slide end): max and min within 5 %.
    EXPECT_LT((hi - lo) / hi, 5e-2);
  }
} // namespace

TEST(ContactLargeSliding, FrictionlessSlidingIsSmoothAndQuadratic)
{
  check_sliding(0.);
}

// Coulomb friction mu = 0.2 against the sliding: the block is dragged over
// the cylinder, every point slips once it slides; the same smoothness and
// Newton rate are expected (the return map is smooth while all points slip).
TEST(ContactLargeSliding, FrictionalSlidingIsSmoothAndQuadratic)
{
  check_sliding(0.2);
}

TEST(ContactLargeSliding, SameResultOnOneAndTwoRanks)
{
  Simulation parallel(MPI_COMM_WORLD, case_text("direct", 0.), true);
  parallel.mesh_builder = cylinder_and_block;
  parallel.run();
  Simulation serial(MPI_COMM_SELF, case_text("direct", 0.), true);
  serial.mesh_builder = cylinder_and_block;
  serial.run();
  const double diff = test_tools::relative_difference(parallel.system(),
                                                      serial.system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "ranks " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << ": max |u_N - u_1| / max |u_1| = " << diff << '\n';
  EXPECT_LT(diff, 1e-8);
}

TEST(ContactLargeSliding, PatternMarginKeepsThePatternWhileSliding)
{
  unsigned int                rebuilds[2] = {0, 0}, newton[2] = {0, 0};
  std::unique_ptr<Simulation> sims[2];
  for (const bool margin : {false, true})
    {
      auto &sim         = sims[margin];
      sim               = std::make_unique<Simulation>(MPI_COMM_WORLD,
                                         case_text("direct", 0., margin),
                                         true);
      sim->mesh_builder = cylinder_and_block;
      sim->run();
      rebuilds[margin] = sim->system().assembly_times.pattern_rebuilds;
      for (const auto &r : sim->history())
        newton[margin] += r.newton_iterations;
      if (root())
        std::cout << "Pattern margin = " << margin << ": " << rebuilds[margin]
                  << " pattern rebuilds in " << sim->history().size()
                  << " steps, " << newton[margin] << " Newton iterations\n";
    }
  // The block slides over 6 master elements (10 of its own faces) in 48
  // steps, a fifth of a slave face per step: without the margin a pair
  // enters the candidates in most steps (30 rebuilds when this was
  // written); the margin (half a slave face beyond the candidates' quarter)
  // covers the next step or two (18).
  EXPECT_GE(rebuilds[false], 10u);
  EXPECT_LE(3 * rebuilds[true], 2 * rebuilds[false]);
  // The pattern holds zeros only: the same solution, the same iterations.
  EXPECT_EQ(newton[true], newton[false]);
  const double diff = test_tools::relative_difference(sims[1]->system(),
                                                      sims[0]->system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "max |u_margin - u_none| / max |u_none| = " << diff << '\n';
  EXPECT_LT(diff, 1e-8);
}
