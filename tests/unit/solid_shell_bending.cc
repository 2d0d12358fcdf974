// Issue 7: thin cantilevers with the solid-shell, one element through the
// thickness.
//
// Linear: length L = 10 mm, width b = 2 mm, thickness h = 1, 0.2, 0.1 mm
// (L/h = 10, 50, 100), 5 x 1 x 1 elements of 2 x 2 x h (the solid-shell
// needs a clearly thin cell: at L/h = 10 the 2 x 2 x 1 cells are the
// thickest it accepts with margin). Clamped at x = 0, dead shear traction
// on the end face x = L in z with resultant P such that the Euler-Bernoulli
// tip deflection is 1e-3 L (geometrically linear regime). Compressible
// neo-Hooke with beta = 1e-6 (nu ~ 1e-6): E = 2 mu (1 + nu), mu = 2c.
// Reference w = P L^3 / (3 E I), I = b h^3 / 12; Timoshenko shear adds
// 0.6 % at L/h = 10 and 0.02 % at L/h = 50.
//
// Nonlinear: L/h = 50 (h = 0.2, b = 1, 10 x 1 x 1 elements of 1 x 1 x 0.2)
// under the dead tip load P = E I / L^2 against the elastica, with the
// Newton residual sequence of every step.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double length = 10., c = 50., beta = 1e-6;

  double
  youngs_modulus()
  {
    const double nu = beta / (1. + 2. * beta);
    return 2. * (2. * c) * (1. + nu);
  }

  struct Tip
  {
    double                           w = 0., u = 0.;
    std::vector<std::vector<double>> residuals; // per load step
    std::vector<unsigned int>        newton_iterations;
  };

  // skew > 0: trapezoidal elements (interior vertex planes x = i l_e tilted
  // by shifting their top and bottom vertices by -+ skew l_e, alternating).
  Tip
  tip_displacement(const double       h,
                   const double       width,
                   const unsigned int n_length,
                   const double       P,
                   const std::string &kernel,
                   const unsigned int n_steps = 1,
                   const double       skew    = 0.)
  {
    std::ostringstream traction;
    traction << std::setprecision(17) << P / (width * h) << "*t";
    std::ostringstream text;
    text
      << std::setprecision(17)
      << "set Bodies = beam\nset Loads = shear\nset Stages = load\nset Output interval = 0\n"
         "set Verbose = false\nset Output directory = solid_shell_cantilever_out\n"
         "subsection Body beam\n set Element technology = "
      << kernel << "\n subsection neo-Hooke\n  set c = " << c
      << "\n  set beta = " << beta
      << "\n end\nend\n"
         "subsection Load shear\n set Type = traction\n set Boundary ids = 1\n"
         " set Direction = 0, 0, 1\n set Value = "
      << traction.str()
      << "\nend\n"
         "subsection Dirichlet boundary conditions\n set Fixed components = 0: xyz\nend\n"
         "subsection Linear solver\n set Type = direct\nend\n"
         "subsection Stage load\n set Number of steps = "
      << n_steps << "\nend\n";
    Simulation sim(MPI_COMM_SELF, text.str(), true);
    sim.mesh_builder = [=](Triangulation<3> &tria) {
      GridGenerator::subdivided_hyper_rectangle(
        tria, {n_length, 1, 1}, Point<3>(), Point<3>(length, width, h), true);
      const double l_e = length / n_length;
      if (skew != 0.)
        GridTools::transform(
          [=](const Point<3> &p) {
            const long i = std::lround(p[0] / l_e);
            if (i == 0 || i == long(n_length))
              return p;
            const double s =
              (i % 2 ? 1. : -1.) * skew * l_e * (p[2] > 0.5 * h ? 1. : -1.);
            return Point<3>(p[0] + s, p[1], p[2]);
          },
          tria);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(0);
    };
    sim.run();
    Tip tip;
    int count = 0;
    for (const auto &node : sim.system().nodes)
      if (std::abs(node.mesh_position[0] - length) < 1e-9)
        {
          tip.w += sim.system().solution[node.dofs[2]];
          tip.u += sim.system().solution[node.dofs[0]];
          ++count;
        }
    EXPECT_EQ(count, 4);
    tip.w /= count;
    tip.u /= count;
    for (const auto &r : sim.history())
      {
        tip.residuals.push_back(r.residual_history);
        tip.newton_iterations.push_back(r.newton_iterations);
      }
    return tip;
  }
} // namespace

TEST(SolidShellCantilever, ThinBeamBendingMatchesEulerBernoulli)
{
  const double       width    = 2.;
  const unsigned int n_length = 5;
  std::cout
    << "Cantilever L = 10 mm, b = 2 mm, 5 x 1 x 1 elements (one through the thickness), "
       "nu ~ 0, tip load; tip deflection / Euler-Bernoulli\n"
       "  L/h   l_e/h   w_EB (mm)     Q1 w/w_EB   EAS w/w_EB  solid-shell w/w_EB\n";
  for (const double h : {1., 0.2, 0.1})
    {
      const double I = width * h * h * h / 12.;
      const double P =
        3. * youngs_modulus() * I * 1e-3 * length / (length * length * length);
      const double w_eb =
        P * length * length * length / (3. * youngs_modulus() * I);
      const double q1 =
        tip_displacement(h, width, n_length, P, "displacement").w / w_eb;
      const double eas =
        tip_displacement(h, width, n_length, P, "EAS").w / w_eb;
      const double ss =
        tip_displacement(h, width, n_length, P, "solid-shell").w / w_eb;
      const double ratio = length / h;
      std::cout << std::setw(5) << ratio << std::setw(8)
                << (length / n_length) / h << std::setw(12) << w_eb
                << std::setw(14) << q1 << std::setw(13) << eas << std::setw(16)
                << ss << '\n';
      // Issue 7: within 5 % of beam theory at every slenderness (Timoshenko
      // shear <= 0.6 %, 5 linear elements along a cubic deflection).
      EXPECT_NEAR(ss, 1., 0.05) << "L/h = " << ratio;
      // Plain Q1 locks (> 50 % too stiff at L/h = 50): the mesh is a locking
      // test.
      if (std::abs(ratio - 50.) < 1e-9)
        EXPECT_LT(q1, 1. / 1.5);
    }
}

// Without the membrane EAS modes ('Membrane enhanced modes = false') the
// out-of-plane bending of a thin plate is unchanged: transverse shear and
// thickness locking are removed by ANS and the thickness mode, which stay.
TEST(SolidShellCantilever, ThicknessModeOnlyBendsLikeEulerBernoulli)
{
  const double       width    = 2.;
  const unsigned int n_length = 5;
  const std::string  kernel =
    "solid-shell\n subsection solid-shell\n  set Membrane enhanced modes = false\n end";
  for (const double h : {1., 0.2, 0.1})
    {
      const double I = width * h * h * h / 12.;
      const double P =
        3. * youngs_modulus() * I * 1e-3 * length / (length * length * length);
      const double w_eb =
        P * length * length * length / (3. * youngs_modulus() * I);
      const double ss =
        tip_displacement(h, width, n_length, P, kernel).w / w_eb;
      std::cout << "thickness mode only, L/h = " << length / h
                << ": w/w_EB = " << ss << '\n';
      EXPECT_NEAR(ss, 1., 0.05) << "L/h = " << length / h;
    }
}

// In-plane bending (the cantilever 0.1 mm thin in y, 2 mm deep in z, loaded
// in z: bending in the shell's own plane, one element over the depth) is
// what the membrane modes are for: with them the tip deflection is within
// 5 % of beam theory, without them the element shows Q1's parasitic shear
// (too stiff by about 1 + (l_e/d)^2 / (2 (1 - nu)) ~ 1.9 at l_e/d = 1).
TEST(SolidShellCantilever, MembraneModesRemoveInPlaneBendingLocking)
{
  const double       thin = 0.1, depth = 2.;
  const unsigned int n_length = 5;
  const double       I        = thin * depth * depth * depth / 12.;
  const double       P =
    3. * youngs_modulus() * I * 1e-3 * length / (length * length * length);
  const double w_eb =
    P * length * length * length / (3. * youngs_modulus() * I);
  const double with =
    tip_displacement(depth, thin, n_length, P, "solid-shell").w / w_eb;
  const double without =
    tip_displacement(
      depth,
      thin,
      n_length,
      P,
      "solid-shell\n subsection solid-shell\n  set Membrane enhanced modes = false\n end")
      .w /
    w_eb;
  std::cout << "in-plane bending, w/w_EB: all modes " << with
            << ", thickness mode only " << without << '\n';
  EXPECT_NEAR(with, 1., 0.05);
  EXPECT_LT(without, 0.8);
}

// Trapezoidal elements (MacNeal 1987): every 8-node element passing the
// patch test locks in thin bending on them, EAS included; ANS on the
// transverse shear removes the worst of it. For information, plus a
// bound: the solid-shell must be at least as flexible as EAS there
// (if it were not, ANS would not be working on distorted cells).
TEST(SolidShellCantilever, TrapezoidalElements)
{
  const double       width = 1., h = 0.2;
  const unsigned int n_length = 10;
  std::cout
    << "Trapezoidal cantilever L/h = 50, 10 x 1 x 1 elements 1 x 1 x 0.2, edge planes "
       "tilted by atan(2 skew l_e/h); w/w_EB\n  skew   Q1          EAS         solid-shell\n";
  for (const double skew : {0.01, 0.05})
    {
      const double I = width * h * h * h / 12.;
      const double P =
        3. * youngs_modulus() * I * 1e-3 * length / (length * length * length);
      const double w_eb =
        P * length * length * length / (3. * youngs_modulus() * I);
      const double q1 =
        tip_displacement(h, width, n_length, P, "displacement", 1, skew).w /
        w_eb;
      const double eas =
        tip_displacement(h, width, n_length, P, "EAS", 1, skew).w / w_eb;
      const double ss =
        tip_displacement(h, width, n_length, P, "solid-shell", 1, skew).w /
        w_eb;
      std::cout << std::setw(6) << skew << std::setw(12) << q1 << std::setw(12)
                << eas << std::setw(12) << ss << '\n';
      EXPECT_GT(ss, eas) << "skew = " << skew;
    }
}

// Large deflection, L/h = 50, P L^2 / (E I) = 1 in 5 load steps. Reference:
// the inextensible elastica (Bisshopp & Drucker 1945; Mattiasson 1981):
// w/L = 0.30172, -u/L = 0.05643 (tip rotation 26 deg). Every step must
// converge without cutback and show Newton's quadratic rate.
//
// On the observed order: the first iteration of every step overshoots
// (the linearised rotation stretches the thickness: |R| jumps from 1e-4 to
// ~2), then the residual falls by 2 to 6 decades per iteration. In step 1
// the sequence is 1.9, 4.0e-3, 2.3e-6, 4.0e-8, 4.9e-14 (round-off): the
// last fall (6 decades, quadratic) ends below best_newton_order's floor, so
// only the pre-asymptotic triples count (1.2 and 0.55). The EAS kernel
// shows the same pattern on this mesh (EVAR_KERNEL=EAS prints it); the
// tangent itself is checked against finite differences in
// tangent_finite_differences.cc. Steps 2..5 have a triple in the
// asymptotic regime and must show order > 1.8; step 1 must get from its
// peak to 1e-12 of it within 5 iterations (a linear rate would need a
// contraction below 4e-3 per iteration).
TEST(SolidShellCantilever, LargeDeflectionElasticaWithQuadraticNewton)
{
  const double       h = 0.2, width = 1., I = width * h * h * h / 12.;
  const double       P       = youngs_modulus() * I / (length * length);
  const unsigned int n_steps = 5;
  const std::string  kernel =
    std::getenv("EVAR_KERNEL") ? std::getenv("EVAR_KERNEL") : "solid-shell";
  const Tip tip = tip_displacement(h, width, 10, P, kernel, n_steps);
  std::cout << "Elastica P L^2/EI = 1, L/h = 50, " << kernel
            << " 10 x 1 x 1: w/L = " << tip.w / length
            << " (0.30172), -u/L = " << -tip.u / length << " (0.05643)\n";
  ASSERT_EQ(tip.residuals.size(), n_steps)
    << "no cutbacks: every step converges";
  for (unsigned int s = 0; s < tip.residuals.size(); ++s)
    {
      const auto &r = tip.residuals[s];
      std::cout << "  step " << s + 1 << " |R|:";
      for (const double x : r)
        std::cout << ' ' << std::scientific << std::setprecision(3) << x;
      const double order = test_tools::best_newton_order(r);
      std::cout << std::defaultfloat << "   observed order " << order << '\n';
      if (s > 0)
        EXPECT_GT(order, 1.8)
          << "step " << s + 1; // exact tangent: 2; 1.8 for noise
      else
        {
          const auto peak  = std::max_element(r.begin(), r.end());
          const auto below = std::find_if(peak, r.end(), [&](const double x) {
            return x < 1e-12 * *peak;
          });
          ASSERT_NE(below, r.end()) << "step 1 reaches round-off";
          EXPECT_LE(below - peak, 5) << "step 1";
        }
    }
  // Discretisation (10 straight elements, chord error) as for EAS: 1 % and 3 %.
  EXPECT_NEAR(tip.w / length, 0.30172, 0.01 * 0.30172);
  EXPECT_NEAR(-tip.u / length, 0.05643, 0.03 * 0.05643);
}

// MULF prestress (METHOD 4.1) with the solid-shell: the thin cantilever of
// the table (L/h = 50, 5 x 1 x 1) prestressed by its tip load. The fold
// moves the compatible I + Grad u into F_p while the kernel's strain is the
// assumed one (C = F_p^T (I + 2E) F_p); the hold steps must absorb the
// difference so that the imaged geometry is in equilibrium with the load.
TEST(SolidShellCantilever, MULFPrestressKeepsImagedGeometry)
{
  const double h = 0.2, width = 2., I = width * h * h * h / 12.;
  const double P =
    3. * youngs_modulus() * I * 1e-3 * length / (length * length * length);
  std::ostringstream text;
  text
    << std::setprecision(17)
    << "set Bodies = beam\nset Loads = shear\nset Stages = prestress, check\nset Output interval = 0\n"
       "set Verbose = false\nset Output directory = solid_shell_mulf_out\n"
       "subsection Body beam\n set Element technology = solid-shell\n subsection neo-Hooke\n"
       "  set c = "
    << c
    << "\n  set beta = 0.3\n end\nend\n"
       "subsection Load shear\n set Type = traction\n set Boundary ids = 1\n"
       " set Direction = 0, 0, 1\n set Value = "
    << P / (width * h)
    << "*min(t, 1)\nend\n"
       "subsection Dirichlet boundary conditions\n set Fixed components = 0: xyz\nend\n"
       "subsection Nonlinear solver\n set Relative residual tolerance = 1e-11\n"
       " set Relative increment tolerance = 1e-11\n set Absolute residual tolerance = 1e-16\nend\n"
       "subsection Linear solver\n set Type = direct\nend\n"
       "subsection Stage prestress\n set Type = prestress\n set Prestressed bodies = beam\n"
       " set End time = 1\n set Number of steps = 2\n set Maximum hold steps = 40\n"
       " set Prestress displacement tolerance = 1e-12\nend\n"
       "subsection Stage check\n set End time = 2\n set Number of steps = 1\nend\n";
  Simulation sim(MPI_COMM_SELF, text.str(), true);
  sim.mesh_builder = [=](Triangulation<3> &tria) {
    GridGenerator::subdivided_hyper_rectangle(
      tria, {5, 1, 1}, Point<3>(), Point<3>(length, width, h), true);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(0);
  };
  sim.setup();
  sim.run_stage(0);
  unsigned int holds = 0;
  for (const auto &r : sim.history())
    holds += r.stage == "prestress hold";
  sim.run_stage(1);
  const double u_max    = sim.system().max_displacement();
  const double r_imaged = sim.history().back().residual_history.front();
  const double r_load   = sim.history().front().residual_history.front();
  std::cout
    << "solid-shell MULF: " << holds
    << " hold steps; max |u| of the check stage " << u_max
    << " mm (tip deflection of the load 1e-2 mm); residual of the imaged geometry / first "
       "load residual "
    << r_imaged / r_load << '\n';
  // The hold tolerance is 1e-12 mm: the check stage must not move the
  // imaged geometry by more than 1e-8 of the 1e-2 mm deflection (1e-10 mm).
  EXPECT_LE(u_max, 1e-10);
  // The imaged geometry's residual is that of the last fold (<= 1e-12 mm,
  // 1e-10 of the deflection) times the ratio of the stiff (thickness,
  // membrane) to the bending stiffness that resists the load (~1e4 here).
  EXPECT_LT(r_imaged / r_load, 1e-6);
}
