// Issue 7: the solid-shell on two problems of the shell obstacle course
// (MacNeal & Harder 1985; Belytschko et al. 1985), one hexahedron through
// the thickness, quarter models with symmetry, geometrically linear regime.
//
// The loads are scaled down by 1e-3 (displacement / thickness ~ 1e-3) and
// the displacement is scaled back by 1e3; the tests check that halving the
// scale changes the scaled-back result by less than 0.1 % (linear regime).
// (Much smaller loads hit the round-off floor of the residual: stresses of
// E x 1e-7 computed from C = I + 2E carry absolute errors of E x 1e-16.) Point
// and body loads are consistent nodal forces computed here and added through a
// Coupling (the core has no body load). Neo-Hooke with the small-strain E and
// nu: mu = 2c = E / (2(1 + nu)), nu = beta / (1 + 2 beta).
//
// Scordelis-Lo roof: R = 25, L = 50, half-angle 40 deg, t = 0.25,
// E = 4.32e8, nu = 0, self weight 90 per unit area (here the body force
// 90 / t per unit volume, the same per unit mid-surface area exactly since
// the mean radius is R), rigid diaphragms (u_y = u_z = 0) at the ends.
// Reference: vertical displacement at the midspan of the free edge 0.3024
// (MacNeal & Harder 1985; 0.3086 in Belytschko et al., deep-shell value).
//
// Pinched hemisphere with an 18 deg hole: R = 10, t = 0.04, E = 6.825e7,
// nu = 0.3, radial pinching loads 2 on the full model (1 on the quarter
// model at each load point), outward at (R, 0, 0), inward at (0, R, 0).
// Reference: radial displacement under the load 0.0924 (MacNeal & Harder:
// 0.094; 0.0924 the converged value used since Simo et al. 1990).
#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "../test_utilities.h"

using namespace dealii;
using namespace evar;

namespace
{
  constexpr double default_load_scale = 1e-3;

  /**
   * External nodal forces factor * f: R -= factor * f (dead load). The
   * factor (the pseudo-time of a ramp) is set by the test before each step.
   */
  class NodalForces : public Coupling<3>
  {
  public:
    std::map<types::global_dof_index, double> force;
    std::shared_ptr<double> factor = std::make_shared<double>(1.);

    void
    add_sparsity_entries(const SolidSystem<3> &,
                         TrilinosWrappers::SparsityPattern &) const override
    {}

    bool
    assemble(const SolidSystem<3>            &s,
             const AffineConstraints<double> &constraints,
             const AffineConstraints<double> &zero_constraints,
             TrilinosWrappers::SparseMatrix *,
             TrilinosWrappers::MPI::Vector &rhs,
             TrilinosWrappers::MPI::Vector &residual) override
    {
      for (const auto &f : force)
        if (s.locally_owned_dofs.is_element(f.first))
          {
            Vector<double>                       r(1), b(1);
            std::vector<types::global_dof_index> dof(1, f.first);
            r[0] = -*factor * f.second;
            b[0] = *factor * f.second;
            constraints.distribute_local_to_global(b, dof, rhs);
            zero_constraints.distribute_local_to_global(r, dof, residual);
          }
      return true;
    }
  };

  std::string
  parameters(const std::string &kernel,
             const double       c,
             const double       beta,
             const std::string &fixed,
             const unsigned int n_steps = 1)
  {
    std::ostringstream text;
    text
      << std::setprecision(17)
      << "set Bodies = shell\nset Stages = load\nset Output interval = 0\n"
         "set Verbose = "
      << (std::getenv("EVAR_TEST_VERBOSE") ?
            "true" :
            "false") // Newton log for debugging
      << "\nset Output directory = solid_shell_obstacle_out\n"
         "subsection Body shell\n set Element technology = "
      << kernel << "\n subsection neo-Hooke\n  set c = " << c
      << "\n  set beta = " << beta
      << "\n end\nend\n"
         "subsection Dirichlet boundary conditions\n set Fixed components = "
      << fixed
      << "\nend\n"
         "subsection Nonlinear solver\n set Absolute residual tolerance = 1e-20\n"
         " set Relative residual tolerance = 1e-8\nend\n"
         "subsection Linear solver\n set Type = direct\nend\n"
         "subsection Stage load\n set Number of steps = "
      << n_steps << "\nend\n";
    return text.str();
  }

  /** Consistent nodal forces of a body force b (per unit reference volume). */
  void
  add_body_force(const SolidSystem<3>                      &s,
                 const Tensor<1, 3>                        &b,
                 std::map<types::global_dof_index, double> &f)
  {
    FEValues<3>                          fe_values(s.reference_mapping(),
                          s.fe,
                          s.quadrature,
                          update_values | update_JxW_values);
    std::vector<types::global_dof_index> dofs(s.fe.dofs_per_cell);
    for (const auto &cell : s.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < s.fe.dofs_per_cell; ++i)
            {
              const unsigned int a = s.fe.system_to_component_index(i).first;
              for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
                f[dofs[i]] += b[a] * fe_values.shape_value_component(i, q, a) *
                              fe_values.JxW(q);
            }
        }
  }

  // Scordelis-Lo: parameter space (x, theta, r) -> (x, r sin theta, r cos
  // theta). Ids: 0 x = 0 (midspan symmetry), 1 x = 25 (diaphragm), 2 theta = 0
  // (crown symmetry), 3 theta = 40 deg (free edge), 4, 5 inner, outer.
  double
  scordelis_lo(const std::string &kernel,
               const unsigned int n,
               const double       load_scale = default_load_scale)
  {
    const double R = 25., half_length = 25., phi = 40. * M_PI / 180., t = 0.25,
                 E = 4.32e8, beta = 1e-6;
    const double nu = beta / (1. + 2. * beta), c = E / (4. * (1. + nu));
    Simulation   sim(MPI_COMM_SELF,
                   parameters(kernel, c, beta, "0: x, 1: yz, 2: y"),
                   true);
    sim.mesh_builder = [=](Triangulation<3> &tria) {
      GridGenerator::subdivided_hyper_rectangle(tria,
                                                {n, n, 1},
                                                Point<3>(0., 0., R - 0.5 * t),
                                                Point<3>(half_length,
                                                         phi,
                                                         R + 0.5 * t),
                                                true);
      GridTools::transform(
        [](const Point<3> &p) {
          return Point<3>(p[0], p[2] * std::sin(p[1]), p[2] * std::cos(p[1]));
        },
        tria);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(0);
    };
    sim.setup();
    auto forces = std::make_unique<NodalForces>();
    add_body_force(sim.system(),
                   Tensor<1, 3>({0., 0., -90. / t * load_scale}),
                   forces->force);
    sim.system().couplings.push_back(std::move(forces));
    sim.run();
    // Midspan of the free edge: x = 0, theta = 40 deg (inner and outer node).
    double w     = 0.;
    int    count = 0;
    for (const auto &node : sim.system().nodes)
      {
        const Point<3> &X = node.mesh_position;
        if (std::abs(X[0]) < 1e-9 &&
            std::abs(std::atan2(X[1], X[2]) - phi) < 1e-9)
          {
            w += sim.system().solution[node.dofs[2]];
            ++count;
          }
      }
    EXPECT_EQ(count, 2);
    return -w / count / load_scale;
  }

  // Hemisphere: parameter space (theta, phi, r) -> spherical (right-handed).
  // Ids: 0 theta = 18 deg (hole), 1 theta = 90 deg (equator), 2 phi = 0
  // (plane y = 0), 3 phi = 90 deg (plane x = 0), 4, 5 inner, outer.
  struct HemisphereResult
  {
    double u = 0., v = 0.; // outward at (R, 0, 0), inward at (0, R, 0)
    std::vector<StepRecord> history;
  };

  // Loads F per load point of the quarter model at t = 1, ramped linearly
  // in n_steps steps.
  HemisphereResult
  hemisphere_run(const std::string &kernel,
                 const unsigned int n,
                 const double       F,
                 const unsigned int n_steps)
  {
    const double R = 10., t = 0.04, E = 6.825e7, nu = 0.3;
    const double beta = nu / (1. - 2. * nu), c = E / (4. * (1. + nu));
    Simulation   sim(MPI_COMM_SELF,
                   parameters(kernel, c, beta, "2: y, 3: x", n_steps),
                   true);
    sim.mesh_builder = [=](Triangulation<3> &tria) {
      GridGenerator::subdivided_hyper_rectangle(
        tria,
        {n, n, 1},
        Point<3>(18. * M_PI / 180., 0., R - 0.5 * t),
        Point<3>(0.5 * M_PI, 0.5 * M_PI, R + 0.5 * t),
        true);
      GridTools::transform(
        [](const Point<3> &p) {
          return Point<3>(p[2] * std::sin(p[0]) * std::cos(p[1]),
                          p[2] * std::sin(p[0]) * std::sin(p[1]),
                          p[2] * std::cos(p[0]));
        },
        tria);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(0);
    };
    sim.setup();
    auto forces = std::make_unique<NodalForces>();
    // Load points: both nodes through the thickness at (R, 0, 0) and (0, R, 0).
    types::global_dof_index z_dof = numbers::invalid_dof_index;
    for (const auto &node : sim.system().nodes)
      {
        const Point<3> &X = node.mesh_position;
        if (std::abs(X[2]) < 1e-9 && std::abs(X[1]) < 1e-9)
          forces->force[node.dofs[0]] += 0.5 * F;
        if (std::abs(X[2]) < 1e-9 && std::abs(X[0]) < 1e-9)
          forces->force[node.dofs[1]] -= 0.5 * F;
        if (std::abs(X[2]) < 1e-9 && z_dof == numbers::invalid_dof_index)
          z_dof =
            node
              .dofs[2]; // one equator node: removes the rigid translation in z
      }
    EXPECT_EQ(forces->force.size(), 4u);
    // The Newton solve calls the constraint provider once per step with the
    // step's pseudo-time: it also sets the load factor of the ramp.
    std::shared_ptr<double> factor = forces->factor;
    sim.system().couplings.push_back(std::move(forces));
    sim.constraint_provider =
      [z_dof, factor](double                                     time,
                      std::map<types::global_dof_index, double> &targets) {
        targets[z_dof] = 0.;
        *factor        = time;
      };
    sim.run();
    HemisphereResult result;
    for (const auto &node : sim.system().nodes)
      {
        const Point<3> &X = node.mesh_position;
        if (std::abs(X[2]) < 1e-9 && std::abs(X[1]) < 1e-9)
          result.u += 0.5 * sim.system().solution[node.dofs[0]];
        if (std::abs(X[2]) < 1e-9 && std::abs(X[0]) < 1e-9)
          result.v -= 0.5 * sim.system().solution[node.dofs[1]];
      }
    result.history = sim.history();
    return result;
  }

  double
  hemisphere(const std::string &kernel,
             const unsigned int n,
             const double       load_scale = default_load_scale)
  {
    const HemisphereResult r = hemisphere_run(kernel, n, load_scale, 1);
    // In the linear regime the two load points move the same amount (mirror
    // symmetry); 1 % allows the locked comparison kernels their larger
    // load and still catches a wrong load node or a missing factor.
    EXPECT_NEAR(r.u, r.v, 1e-2 * std::abs(r.u));
    return r.u / load_scale;
  }
} // namespace

TEST(SolidShellObstacleCourse, ScordelisLoRoof)
{
  std::cout
    << "Scordelis-Lo roof, quarter model n x n x 1; vertical displacement at the midspan of "
       "the free edge / 0.3024\n   n   displacement  solid-shell   (Q1 / ref)  (EAS / ref)\n";
  double last = 0.;
  for (const unsigned int n : {4u, 8u, 16u})
    {
      const double ss = scordelis_lo("solid-shell", n) / 0.3024;
      const double q1 =
        n <= 8 ? scordelis_lo("displacement", n) / 0.3024 : std::nan("");
      const double eas = scordelis_lo("EAS", n) / 0.3024;
      std::cout << std::setw(4) << n << std::setw(14) << ss * 0.3024
                << std::setw(13) << ss << std::setw(14) << q1 << std::setw(12)
                << eas << '\n';
      last = ss;
    }
  // Issue 7: within 5 % at 16 x 16.
  EXPECT_NEAR(last, 1., 0.05);
  const double half =
    scordelis_lo("solid-shell", 16, 0.5 * default_load_scale) / 0.3024;
  std::cout << "  linearity: at half the load " << half << " (relative change "
            << half / last - 1. << ")\n";
  EXPECT_NEAR(half / last, 1., 1e-3);
}

TEST(SolidShellObstacleCourse, PinchedHemisphere)
{
  std::cout
    << "Pinched hemisphere (18 deg hole), quarter model n x n x 1; radial displacement "
       "under the load / 0.0924\n   n   displacement  solid-shell   (Q1 / ref)  (EAS / ref)\n";
  double last = 0.;
  for (const unsigned int n : {4u, 8u, 16u})
    {
      const double ss = hemisphere("solid-shell", n) / 0.0924;
      // Q1 and EAS lock (displacements of 1e-3 to 1e-1 of the reference):
      // 100 x the load keeps them linear and above the residual round-off
      // floor.
      const double q1 =
        n <= 8 ?
          hemisphere("displacement", n, 100. * default_load_scale) / 0.0924 :
          std::nan("");
      const double eas =
        hemisphere("EAS", n, 100. * default_load_scale) / 0.0924;
      std::cout << std::setw(4) << n << std::setw(14) << ss * 0.0924
                << std::setw(13) << ss << std::setw(14) << q1 << std::setw(12)
                << eas << '\n';
      last = ss;
    }
  EXPECT_NEAR(last, 1., 0.05);
  const double half =
    hemisphere("solid-shell", 16, 0.5 * default_load_scale) / 0.0924;
  std::cout << "  linearity: at half the load " << half << " (relative change "
            << half / last - 1. << ")\n";
  EXPECT_NEAR(half / last, 1., 1e-3);
}

// Large deformation: the pinched hemisphere (quarter model 16 x 16) under
// pinching loads F = 10 per load point of the quarter model in 5 steps (the
// load points move by ~0.9 mm = 22 thicknesses). Every step must converge
// without cutback, with Newton's quadratic rate. As in the elastica, the
// first iteration of a step overshoots (linearised rotations stretch the
// thickness: |R| from 2 to ~4e5); best_newton_order is the largest order
// over the triples above the round-off floor.
TEST(SolidShellObstacleCourse, NonlinearPinchedHemisphereNewton)
{
  const double       F       = 10.;
  const unsigned int n_steps = 5;
  const auto         r       = hemisphere_run("solid-shell", 16, F, n_steps);
  std::cout << "Nonlinear pinched hemisphere, F = " << F
            << " per quarter-model load point, " << n_steps
            << " steps: outward u_A = " << r.u << " mm, inward -v_B = " << r.v
            << " mm\n";
  ASSERT_EQ(r.history.size(), n_steps) << "no cutbacks";
  for (unsigned int s = 0; s < r.history.size(); ++s)
    {
      const auto &res = r.history[s].residual_history;
      std::cout << "  step " << s + 1 << " |R|:";
      for (const double x : res)
        std::cout << ' ' << std::scientific << std::setprecision(3) << x;
      const double order = test_tools::best_newton_order(res);
      std::cout << std::defaultfloat << std::setprecision(6)
                << "   observed order " << order << '\n';
      EXPECT_GT(order, 1.8) << "step " << s + 1;
    }
}

// Face loads on solid-shell faces are assembled by the core, independently
// of the kernel: a thin tube (quarter model, R_i = 10, t = 0.2, plane strain,
// 32 x 1 x 1 cells, one through the wall) inflated by a follower pressure
// p = 1e-3 MPa on its lumen. Reference: the Lame plane-strain solution
// u_r(r) = (1 + nu)/E ((1 - 2 nu) A r + B / r), A = p a^2 / (b^2 - a^2),
// B = A b^2, at the inner and outer wall (nodes on the circles).
TEST(SolidShellFaceLoads, ThinTubeUnderFollowerPressureMatchesLame)
{
  const double       a = 10., b = 10.2, p = 1e-3, c = 50., beta = 0.3;
  const double       nu = beta / (1. + 2. * beta), E = 4. * c * (1. + nu);
  std::ostringstream text;
  text
    << std::setprecision(17)
    << "set Bodies = tube\nset Loads = lumen\nset Stages = load\nset Output interval = 0\n"
       "set Verbose = false\nset Output directory = solid_shell_tube_out\n"
       "subsection Mesh\n set Type = quarter cylinder\n set Inner radius = "
    << a << "\n set Outer radius = " << b
    << "\n set Length = 1\n set Radial cells = 1\n set Circumferential cells = 32\n"
       " set Axial cells = 1\nend\n"
       "subsection Body tube\n set Element technology = solid-shell\n subsection neo-Hooke\n"
       "  set c = "
    << c << "\n  set beta = " << beta
    << "\n end\nend\n"
       "subsection Load lumen\n set Type = follower pressure\n set Boundary ids = 0\n"
       " set Value = "
    << p
    << "*t\n set Unit = MPa\nend\n"
       "subsection Dirichlet boundary conditions\n set Fixed components = 2: x, 3: y, 4: z, 5: z\nend\n"
       "subsection Linear solver\n set Type = direct\nend\n";
  Simulation sim(MPI_COMM_SELF, text.str(), true);
  sim.run();
  const double A = p * a * a / (b * b - a * a), B = A * b * b;
  const auto   lame = [&](const double r) {
    return (1. + nu) / E * ((1. - 2. * nu) * A * r + B / r);
  };
  double       worst = 0.;
  unsigned int count = 0;
  for (const auto &node : sim.system().nodes)
    {
      const Point<3> &X   = node.mesh_position;
      const double    r   = std::hypot(X[0], X[1]);
      const double    u_r = (sim.system().solution[node.dofs[0]] * X[0] +
                          sim.system().solution[node.dofs[1]] * X[1]) /
                         r;
      worst = std::max(worst, std::abs(u_r / lame(r) - 1.));
      ++count;
    }
  std::cout << "thin tube under follower pressure, solid-shell: " << count
            << " nodes, max |u_r / u_r,Lame - 1| = " << worst << '\n';
  // Geometric nonlinearity (strain 1e-4: 1e-4 relative), facet bending of
  // 32 flat cells (l^4 / (32 t^2 R^2) ~ 5e-4) and the linear-through-the-
  // wall displacement against the 1/r field of Lame (t/R = 0.02 squared:
  // 4e-4) are upper bounds (measured: 2e-5): 0.1 %; a pressure assembled
  // on the wrong face or with the wrong area is off by O(1).
  EXPECT_LT(worst, 1e-3);
}
