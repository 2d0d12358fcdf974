// Issue 6, verification: Hertz line contact. A nearly rigid cylindrical
// indenter (radius R = 10 mm, 1000 x the block's Young's modulus) is pressed
// onto a flat elastic block, plane strain (one cell thick in y, rollers on
// both y faces), quarter model with the symmetry plane x = 0. Hertz
// (combined modulus 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, with both
// bodies' moduli, so the indenter's finite stiffness is accounted for):
//   a = sqrt(4 P' R / (pi E*)),  p0 = 2 P' / (pi a),
// P' the force per unit length (twice the quarter model's force over the
// thickness). Refinement study on three meshes graded towards the contact;
// peak pressure and half-width within 5 % of Hertz on the finest. 1 and 2
// ranks give the same displacement (coarsest mesh).
//
// Slave = indenter surface: it is the finer one (0.7 x the block's element
// size, as the slave should be for the mortar integrals to resolve the
// master), it is the curved one whose nodes sample the pressure
// distribution, and being nearly rigid, its nodes carry the Hertz pressure
// without the block's element size filtering it.
#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "../contact_test_tools.h"
#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

// Mesh levels first, first + 1, first + 2 (h = a/8 / 2^level); the "heavy"
// variant contact_hertz_heavy.cc starts one level finer.
#ifndef EVAR_HERTZ_FIRST_LEVEL
#  define EVAR_HERTZ_FIRST_LEVEL 0
#endif

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  constexpr double R = 10.; // indenter radius (mm)
  constexpr double a_design =
    0.04; // half-width the mesh is designed for (mm); strains ~ a / 2R = 2e-3
  constexpr double thickness = a_design / 8.;
  constexpr double depth     = 20. * a_design; // block width and depth: 20 a
  constexpr double approach =
    2.6e-4; // prescribed indenter displacement (mm), gives a ~ a_design

  // Neo-Hooke (materials/compressible_neo_hooke.cc): small-strain shear
  // modulus 2c, Poisson ratio beta / (1 + 2 beta), so E = 4 c (1 + nu).
  constexpr double c_block = 50., beta = 0.75, c_indenter = 1000. * c_block;
  double
  poisson()
  {
    return beta / (1. + 2. * beta);
  }
  double
  youngs(const double c)
  {
    return 4. * c * (1. + poisson());
  }

  /** Node coordinates 0, h, 2h, ... up to 'fine', then growing by q per cell to
   * >= length. */
  std::vector<double>
  graded(const double h, const double fine, const double length, const double q)
  {
    std::vector<double> x{0.};
    while (x.back() < fine - 1e-12 * h)
      x.push_back(x.back() + h);
    double step = h;
    while (x.back() < length - 1e-12 * h)
      {
        step *= q;
        x.push_back(x.back() + step);
      }
    return x;
  }

  struct Mesh
  {
    double              h; // block element size in the contact zone (mm)
    std::vector<double> block_x;
    unsigned int        n_phi;
    double              phi_max;
  };

  Mesh
  mesh_for(const unsigned int level)
  {
    Mesh m;
    m.h       = a_design / (8 << level);
    m.block_x = graded(m.h, 1.5 * a_design, depth, 1.25);
    // Indenter cap: the quarter cylinder's part x in [0, 3 a]; it is 1000 x
    // stiffer, so only the shape of its surface near the contact matters.
    m.phi_max = 3. * a_design / R;
    m.n_phi = static_cast<unsigned int>(std::ceil(m.phi_max * R / (0.7 * m.h)));
    return m;
  }

  // Block (body 1): x in [0, W], z in [-D, 0] on the graded grid, y in
  // [0, thickness]. Indenter (body 2): x = r sin(phi), z = R - r cos(phi),
  // phi in [0, phi_max], r from R (surface, touching z = 0 at x = 0) to
  // R - a (its top, prescribed). Ids: block top 1 (master), indenter
  // surface 2 (slave), block bottom 3 (fixed), indenter top 4 (pressed
  // down), x = 0: 5 (symmetry), y faces 6 (rollers), others 0.
  void
  build(Triangulation<3> &tria, const Mesh &m)
  {
    const unsigned int nb = m.block_x.size() - 1;
    const double       W  = m.block_x.back();
    const double       hi = a_design; // indenter radial thickness
    test_tools::make_blocks(
      tria,
      {{Point<3>(0, 0, -1), Point<3>(1, thickness, 0), {nb, 1, nb}, 1},
       {Point<3>(0, 0, 0), Point<3>(1, thickness, 1), {m.n_phi, 1, 2}, 2}},
      [&](const Point<3> &X, unsigned int b) {
        if (b == 0)
          return Point<3>(m.block_x[std::lround(X[0] * nb)],
                          X[1],
                          -m.block_x[std::lround(-X[2] * nb)]);
        const double phi = m.phi_max * X[0], r = R - hi * X[2];
        return Point<3>(r * std::sin(phi), X[1], R - r * std::cos(phi));
      });
    test_tools::set_boundary_ids(
      tria,
      [&](const Point<3> &c, types::material_id mat) -> types::boundary_id {
        if (std::abs(c[1]) < 1e-12 || std::abs(c[1] - thickness) < 1e-12)
          return 6;
        if (std::abs(c[0]) < 1e-12)
          return 5;
        if (mat == 1)
          return std::abs(c[2]) < 1e-12 ? 1 : std::abs(c[2] + W) < 1e-9 ? 3 : 0;
        const double d = std::sqrt(c[0] * c[0] + (c[2] - R) * (c[2] - R));
        return d > R - 0.25 * hi ? 2 : d < R - 0.75 * hi ? 4 : 0;
      });
  }

  std::string
  case_text(const std::string &solver)
  {
    return "set Bodies = block, indenter\nset Stages = press\n"
           "set Couplings = contact\nset Output interval = 0\nset Verbose = false\n"
           "set Output directory = contact_hertz_out\n"
           "subsection Body block\n set Material id = 1\n subsection neo-Hooke\n  set c = " +
           std::to_string(c_block) + "\n  set beta = " + std::to_string(beta) +
           "\n end\nend\n" +
           "subsection Body indenter\n set Material id = 2\n subsection neo-Hooke\n  set c = " +
           std::to_string(c_indenter) +
           "\n  set beta = " + std::to_string(beta) + "\n end\nend\n" +
           "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 2\n"
           " set Master surface = 1\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 3: xyz, 5: x, 6: y\n"
           " set Prescribed boundary ids = 4\n set Prescribed components = z\n"
           " set Prescribed displacement = 0; 0; -" +
           std::to_string(approach) +
           "*t\nend\n"
           "subsection Linear solver\n set Type = " +
           solver +
           "\nend\n"
           "subsection Nonlinear solver\n set Relative residual tolerance = 1e-11\n"
           " set Relative increment tolerance = 1e-11\n set Absolute residual tolerance = 1e-16\n"
           " set Maximum iterations = 40\nend\n"
           "subsection Stage press\n set End time = 1\n set Number of steps = 2\nend\n";
  }

  struct Result
  {
    double       h, force_per_length, a, a_lo, a_hi, p0, a_hertz, p0_hertz;
    unsigned int newton = 0, dofs = 0;
    double       wall = 0.;
  };

  /**
   * Peak pressure: the largest contact pressure (points(): active slave
   * nodes). Half-width: where the pressure vanishes between the last active
   * slave position x_k and the next slave node x_{k+1}: near the edge the
   * Hertz pressure goes like sqrt(a - x), so p^2 is linear there and is
   * extrapolated from the last two active positions to zero, kept within
   * [x_k, x_{k+1}]. The half-width is thus known to the slave node spacing
   * 0.7 h at worst (2.4 % of a on the finest default mesh, below the 5 %
   * acceptance); the table prints the bracket.
   */
  Result
  measure(Simulation &sim, const Mesh &m)
  {
    const auto         &c = test_tools::coupling(sim, "contact");
    std::vector<double> mine;
    for (const auto &p : c.points())
      if (p.pressure > 0.)
        {
          mine.push_back(p.x[0]);
          mine.push_back(p.pressure);
        }
    std::vector<std::pair<double, double>> xp;
    for (const auto &v : Utilities::MPI::all_gather(MPI_COMM_WORLD, mine))
      for (std::size_t k = 0; k + 1 < v.size(); k += 2)
        xp.emplace_back(v[k], v[k + 1]);
    std::sort(xp.begin(), xp.end());
    // One value per position (the two nodes across the thickness).
    std::vector<std::pair<double, double>> u;
    for (const auto &e : xp)
      if (u.empty() || e.first > u.back().first + 1e-9 * m.h)
        u.push_back(e);
      else
        u.back().second = std::max(u.back().second, e.second);
    // Slave node positions (current) on the indenter surface.
    SolidSystem<3>     &s = sim.system();
    std::vector<double> nodes_x;
    for (const auto &n : s.nodes)
      if (n.owned && n.body == 2)
        {
          const Point<3> &X = n.mesh_position;
          if (std::abs(std::sqrt(X[0] * X[0] + (X[2] - R) * (X[2] - R)) - R) <
              1e-9)
            nodes_x.push_back(s.current_position(n)[0]);
        }
    std::vector<double> all_x;
    for (const auto &v : Utilities::MPI::all_gather(MPI_COMM_WORLD, nodes_x))
      all_x.insert(all_x.end(), v.begin(), v.end());
    std::sort(all_x.begin(), all_x.end());

    Result r;
    r.h                = m.h;
    r.force_per_length = 2. * c.normal_force({}, MPI_COMM_WORLD) / thickness;
    r.p0               = 0.;
    for (const auto &e : u)
      r.p0 = std::max(r.p0, e.second);
    AssertThrow(u.size() >= 2,
                ExcMessage("Hertz: fewer than two active positions"));
    const auto &last = u[u.size() - 1], &before = u[u.size() - 2];
    r.a_lo = last.first;
    r.a_hi = last.first;
    for (const double x : all_x)
      if (x > last.first + 1e-9 * m.h)
        {
          r.a_hi = x;
          break;
        }
    const double p2l = last.second * last.second,
                 p2b = before.second * before.second;
    double a         = p2b > p2l ?
                         last.first + p2l * (last.first - before.first) / (p2b - p2l) :
                         r.a_hi;
    r.a              = std::min(std::max(a, r.a_lo), r.a_hi);

    const double nu     = poisson();
    const double E_star = 1. / ((1. - nu * nu) / youngs(c_block) +
                                (1. - nu * nu) / youngs(c_indenter));
    r.a_hertz = std::sqrt(4. * r.force_per_length * R / (numbers::PI * E_star));
    r.p0_hertz = 2. * r.force_per_length / (numbers::PI * r.a_hertz);
    return r;
  }

  Result
  run_level(const unsigned int           level,
            const MPI_Comm               comm,
            std::unique_ptr<Simulation> *keep = nullptr)
  {
    const Mesh m = mesh_for(level);
    auto sim = std::make_unique<Simulation>(comm, case_text("direct"), true);
    sim->mesh_builder = [m](Triangulation<3> &t) { build(t, m); };
    sim->run();
    Result r = comm == MPI_COMM_WORLD ? measure(*sim, m) : Result{};
    r.dofs   = sim->system().dof_handler.n_dofs();
    for (const auto &step : sim->history())
      r.newton += step.newton_iterations;
    r.wall = sim->history().back().wall_time; // since the Simulation started
    if (keep)
      *keep = std::move(sim);
    return r;
  }
} // namespace

TEST(ContactHertz, RefinementStudyConvergesToHertz)
{
  std::vector<Result> results;
  for (unsigned int level = EVAR_HERTZ_FIRST_LEVEL;
       level < EVAR_HERTZ_FIRST_LEVEL + 3;
       ++level)
    results.push_back(run_level(level, MPI_COMM_WORLD));
  if (root())
    {
      const double nu = poisson();
      std::cout << "Hertz line contact, R = " << R
                << " mm, block E = " << youngs(c_block)
                << " MPa, indenter E = " << youngs(c_indenter)
                << " MPa, nu = " << nu << '\n'
                << std::setw(10) << "h (mm)" << std::setw(11) << "P' (N/mm)"
                << std::setw(11) << "a (mm)" << std::setw(22) << "[x_k, x_k+1]"
                << std::setw(11) << "a_Hertz" << std::setw(9) << "err a"
                << std::setw(11) << "p0 (MPa)" << std::setw(11) << "p0_Hertz"
                << std::setw(9) << "err p0" << std::setw(8) << "dofs"
                << std::setw(8) << "Newton" << std::setw(9) << "wall s" << '\n';
      for (const auto &r : results)
        std::cout << std::setprecision(5) << std::setw(10) << r.h
                  << std::setw(11) << r.force_per_length << std::setw(11) << r.a
                  << std::setw(11) << r.a_lo << std::setw(11) << r.a_hi
                  << std::setw(11) << r.a_hertz << std::setw(9)
                  << std::setprecision(3) << r.a / r.a_hertz - 1.
                  << std::setw(11) << std::setprecision(5) << r.p0
                  << std::setw(11) << r.p0_hertz << std::setw(9)
                  << std::setprecision(3) << r.p0 / r.p0_hertz - 1.
                  << std::setw(8) << r.dofs << std::setw(8) << r.newton
                  << std::setw(9) << r.wall << '\n';
    }
  // The load is small: a / 2R = 2e-3 strains, geometric nonlinearity far
  // below the 5 % acceptance; the designed half-width is reached.
  EXPECT_NEAR(results.back().a_hertz / a_design, 1., 0.25);
  // Acceptance on the finest mesh: 5 % (the criterion; the block is
  // 20 a wide and deep, whose finite size changes a by well under 1 %).
  EXPECT_NEAR(results.back().a / results.back().a_hertz, 1., 5e-2);
  EXPECT_NEAR(results.back().p0 / results.back().p0_hertz, 1., 5e-2);
}

#if EVAR_HERTZ_FIRST_LEVEL == 0
TEST(ContactHertz, SameResultOnOneAndTwoRanks)
{
  std::unique_ptr<Simulation> parallel, serial;
  run_level(0, MPI_COMM_WORLD, &parallel);
  run_level(0, MPI_COMM_SELF, &serial);
  const double diff = test_tools::relative_difference(parallel->system(),
                                                      serial->system(),
                                                      MPI_COMM_WORLD);
  if (root())
    std::cout << "ranks " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << ": max |u_N - u_1| / max |u_1| = " << diff << '\n';
  EXPECT_LT(diff, 1e-8);
}
#endif
