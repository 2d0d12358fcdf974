// Issue 7: thin cantilever, one element through the thickness. Length
// L = 10 mm, width b = 1 mm, thickness h = 1, 0.2, 0.1 mm (slenderness
// L/h = 10, 50, 100), 10 elements along the length, 1 across the width and
// 1 through the thickness, so the elements are 1 x 1 x h (in-plane aspect
// ratio l_e/h = 1, 5, 10). Clamped at x = 0 (all components), dead shear
// traction on the end face x = L in the thickness direction z with a
// resultant P chosen so that the Euler-Bernoulli tip deflection is
// 1e-3 L (geometrically linear regime: the finite-strain correction is
// O(1e-6)). Compressible neo-Hooke with beta = 1e-6, i.e. Poisson ratio
// nu = beta/(1 + 2 beta) ~ 1e-6, so plane strain and plane stress agree:
// E = 2 mu (1 + nu), mu = 2c. Reference: w = P L^3 / (3 E I), I = b h^3/12.
// (Timoshenko shear adds P L/(kappa G b h), 0.6 % of w at L/h = 10 and
// 0.02 % at L/h = 50: within the tolerance below.)
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double       length = 10., width = 1., c = 50., beta = 1e-6;
  constexpr unsigned int n_length = 10;

  double
  youngs_modulus()
  {
    const double nu = beta / (1. + 2. * beta);
    return 2. * (2. * c) * (1. + nu);
  }

  double
  euler_bernoulli(const double h, const double P)
  {
    const double I = width * h * h * h / 12.;
    return P * length * length * length / (3. * youngs_modulus() * I);
  }

  struct Tip
  {
    double
      w = 0.,
      u = 0.; // tip displacement in the load direction z and along the beam x
    std::vector<unsigned int>
      newton_iterations; // per load step, for the log only
  };

  // skew > 0: trapezoidal elements, the interior vertex planes x = i l_e
  // tilted by shifting their top and bottom vertices by -+ skew l_e
  // (alternating in i), as in the MacNeal-Harder trapezoidal test.
  Tip
  tip_displacement(const double       h,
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
         "set Verbose = false\nset Output directory = eas_cantilever_out\n"
         "subsection Mesh\n set Type = block\n set Block size = "
      << length << ", " << width << ", " << h
      << "\n set Block cells = " << n_length
      << ", 1, 1\nend\n"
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
    if (skew != 0.)
      sim.mesh_builder = [h, skew](Triangulation<3> &tria) {
        GridGenerator::subdivided_hyper_rectangle(
          tria, {n_length, 1, 1}, Point<3>(), Point<3>(length, width, h), true);
        const double l_e = length / n_length;
        GridTools::transform(
          [h, skew, l_e](const Point<3> &p) {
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
      tip.newton_iterations.push_back(r.newton_iterations);
    return tip;
  }

  double
  tip_deflection(const double h, const double P, const std::string &kernel)
  {
    return tip_displacement(h, P, kernel).w;
  }
} // namespace

TEST(EASCantilever, ThinBeamBendingMatchesEulerBernoulli)
{
  std::cout
    << "Cantilever L = 10 mm, b = 1 mm, 10 x 1 x 1 elements, nu ~ 0, tip load; "
       "tip deflection / Euler-Bernoulli\n"
       "  L/h   l_e/h   w_EB (mm)     Q1 w/w_EB   EAS w/w_EB\n";
  for (const double h : {1., 0.2, 0.1})
    {
      const double I = width * h * h * h / 12.;
      const double P =
        3. * youngs_modulus() * I * 1e-3 * length / (length * length * length);
      const double w_eb  = euler_bernoulli(h, P);
      const double q1    = tip_deflection(h, P, "displacement") / w_eb;
      const double eas   = tip_deflection(h, P, "EAS") / w_eb;
      const double ratio = length / h;
      std::cout << std::setw(5) << ratio << std::setw(8)
                << (length / n_length) / h << std::setw(12) << w_eb
                << std::setw(14) << q1 << std::setw(13) << eas << '\n';
      // EAS: within 5 % of beam theory at every slenderness (issue 7);
      // the Timoshenko shear term (<= 0.6 %) and the coarse 10-element
      // discretisation of a cubic deflection fit well inside.
      EXPECT_NEAR(eas, 1., 0.05) << "L/h = " << ratio;
      // Plain Q1 shear-locks: at L/h = 50 it must be more than 50 % too
      // stiff, w < w_EB / 1.5 (parasitic shear theory: stiffness ratio
      // 1 + (l_e/h)^2 / (2 (1 + nu)) = 13.5 there, so this cannot pass by
      // luck).
      if (std::abs(ratio - 50.) < 1e-9)
        EXPECT_LT(q1, 1. / 1.5);
    }
}

// Large deflection: the same beam at L/h = 50 under the dead tip load
// P = EI/L^2 (P L^2/(EI) = 1), in 5 load steps. Reference: the inextensible
// elastica (Bisshopp & Drucker 1945; Mattiasson 1981, Table 1):
// w/L = 0.30172, -u/L = 0.05643 (tip rotation 26 deg). The membrane and
// shear strains of the 3D beam (~1e-4) are far below the tolerance.
TEST(EASCantilever, LargeDeflectionMatchesElastica)
{
  const double h = 0.2, I = width * h * h * h / 12.;
  const double P   = youngs_modulus() * I / (length * length);
  const Tip    eas = tip_displacement(h, P, "EAS", 5);
  std::cout << "Elastica P L^2/EI = 1, L/h = 50: EAS w/L = " << eas.w / length
            << " (0.30172), -u/L = " << -eas.u / length
            << " (0.05643); Newton iterations per step:";
  for (const unsigned int n : eas.newton_iterations)
    std::cout << ' ' << n;
  std::cout << '\n';
  // 10 elements along a curved beam: the discretisation error of the
  // deflection is about that of the linear case (0.3 %); 1 % allows for
  // the rotation (chord) error of straight elements.
  EXPECT_NEAR(eas.w / length, 0.30172, 0.01 * 0.30172);
  // The shortening is a second-order quantity: 3 %.
  EXPECT_NEAR(-eas.u / length, 0.05643, 0.03 * 0.05643);
}

// Trapezoidal elements (a known limitation, documented in the kernel):
// every 8-node element passing the patch test locks here in thin bending
// (MacNeal 1987), EAS included. What must hold: in the geometrically
// linear regime the condensed stiffness K_uu - K_ua K_aa^{-1} K_au is
// K_uu minus a positive semi-definite matrix, so EAS is never stiffer than
// plain Q1 on the same mesh; the table shows by how much the distortion costs.
TEST(EASCantilever, TrapezoidalElementsNotStifferThanQ1)
{
  std::cout
    << "Trapezoidal cantilever (10 elements, edge planes tilted by atan(2 skew l_e/h)); "
       "w/w_EB\n  L/h   skew   Q1          EAS\n";
  for (const double h : {1., 0.2})
    for (const double skew : {0.1, 0.25})
      {
        const double I = width * h * h * h / 12.;
        const double P = 3. * youngs_modulus() * I * 1e-3 * length /
                         (length * length * length);
        const double w_eb = euler_bernoulli(h, P);
        const double q1 =
          tip_displacement(h, P, "displacement", 1, skew).w / w_eb;
        const double eas = tip_displacement(h, P, "EAS", 1, skew).w / w_eb;
        std::cout << std::setw(5) << length / h << std::setw(7) << skew
                  << std::setw(12) << q1 << std::setw(12) << eas << '\n';
        // Energy argument above; 1e-6 relative is the geometric nonlinearity
        // at w = 1e-3 L, far below the differences seen (> 30 %).
        EXPECT_GT(eas, q1 * (1. - 1e-6))
          << "L/h = " << length / h << ", skew = " << skew;
      }
}
