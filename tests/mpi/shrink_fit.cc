// The EVAR pipeline issue, acceptance "shrink fit": a reference-configuration
// change by map M (the predeformation stage, METHOD 4.2) against frictionless
// mortar contact (METHOD (E4)) reproduces the closed-form two-cylinder
// shrink fit; the same with the inner tube replaced by a stent ring tied
// (METHOD (E3)) to a graft tube gives the normal force of the three-layer
// closed form. Quarter models, ends free to slide axially (roller on z = 0,
// z = L free), so every layer is an open-ended Lame cylinder (sigma_z = 0:
// the plane-stress formulas are exact in linear elasticity). The surfaces
// are non-matching axially and match circumferentially: the faces are flat
// facets of the circles, and facets of different angular size would add a
// geometric interference of about b (dtheta_1^2 - dtheta_2^2)/12 (0.0027 mm
// for 24 against 18 facets on 90 degrees at b = 10 mm, 14 % of the 0.02 mm
// interference), which is the mesh's, not the method's.
#include <deal.II/base/mpi.h>

#include <deal.II/lac/full_matrix.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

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

  /** A layer of the closed form: radii in its own stress-free reference, E, nu.
   */
  struct Layer
  {
    double inner, outer, E, nu;
  };

  /** Small-strain E and nu of the compressible neo-Hooke (E15): mu = 2c, nu =
   * beta/(1 + 2 beta). */
  Layer
  neo_hooke_layer(const double inner,
                  const double outer,
                  const double c,
                  const double beta)
  {
    const double nu = beta / (1. + 2. * beta);
    return {inner, outer, 2. * 2. * c * (1. + nu), nu};
  }

  /**
   * Open-ended (plane-stress) Lame cylinders in series, each with u = A r +
   * B / r: free inner and outer surfaces, and at every interface equal
   * radial stress and equal current position (R_k + u_k(R_k) = R_k+1 +
   * u_k+1(R_k+1), R the interface radius in each layer's own reference; a
   * layer whose reference grew by delta has its radii shifted by delta).
   * Returns the radial pressure -sigma_r at each interface (MPa).
   */
  std::vector<double>
  lame_interface_pressures(const std::vector<Layer> &layers)
  {
    const unsigned int n = layers.size(), m = 2 * n;
    FullMatrix<double> K(m, m);
    Vector<double>     rhs(m);
    // sigma_r = E/(1-nu^2) ((1+nu) A - (1-nu) B / r^2)
    const auto sigma = [&](const unsigned int k,
                           const double       r,
                           const unsigned int row,
                           const double       sign) {
      const Layer &l = layers[k];
      const double f = l.E / (1. - l.nu * l.nu);
      K(row, 2 * k) += sign * f * (1. + l.nu);
      K(row, 2 * k + 1) += -sign * f * (1. - l.nu) / (r * r);
    };
    unsigned int row = 0;
    sigma(0, layers[0].inner, row++, 1.);
    for (unsigned int k = 0; k + 1 < n; ++k)
      {
        sigma(k, layers[k].outer, row, 1.);
        sigma(k + 1, layers[k + 1].inner, row++, -1.);
        const double Ra = layers[k].outer, Rb = layers[k + 1].inner;
        K(row, 2 * k)     = Ra;
        K(row, 2 * k + 1) = 1. / Ra;
        K(row, 2 * k + 2) = -Rb;
        K(row, 2 * k + 3) = -1. / Rb;
        rhs[row++]        = Rb - Ra;
      }
    sigma(n - 1, layers[n - 1].outer, row++, 1.);
    K.gauss_jordan();
    Vector<double> x(m);
    K.vmult(x, rhs);
    std::vector<double> p;
    for (unsigned int k = 0; k + 1 < n; ++k)
      {
        const Layer &l = layers[k];
        const double f = l.E / (1. - l.nu * l.nu);
        p.push_back(-f * ((1. + l.nu) * x[2 * k] -
                          (1. - l.nu) * x[2 * k + 1] / (l.outer * l.outer)));
      }
    return p;
  }

  const double q = numbers::PI / 2., L = 1.;

  /** Cylindrical blocks (x = r, y = theta, z) and ids from the face centre and
   * the body. */
  void
  cylinders(
    Triangulation<3>                     &tria,
    const std::vector<test_tools::Block> &blocks,
    const std::function<types::boundary_id(double r, types::material_id)>
      &radial_id)
  {
    test_tools::make_blocks(tria, blocks, [](const Point<3> &p, unsigned int) {
      return Point<3>(p[0] * std::cos(p[1]), p[0] * std::sin(p[1]), p[2]);
    });
    test_tools::set_boundary_ids(
      tria, [&](const Point<3> &c, types::material_id m) -> types::boundary_id {
        if (std::abs(c[1]) < 1e-9)
          return 1;
        if (std::abs(c[0]) < 1e-9)
          return 2;
        if (std::abs(c[2]) < 1e-9)
          return 3;
        if (std::abs(c[2] - L) < 1e-9)
          return 4;
        return radial_id(std::hypot(c[0], c[1]), m);
      });
  }

  std::string
  common(const std::string &bodies,
         const std::string &couplings,
         const std::string &predeformed,
         const double       predeformation)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "set Bodies = " << bodies
      << "\nset Couplings = " << couplings
      << "\nset Stages = expand\nset Output interval = 0\nset Verbose = false\n"
         "set Step observers = history\nset Output directory = shrink_fit_out\n"
         "subsection Dirichlet boundary conditions\n set Fixed components = 1: y, 2: x, 3: z\nend\n"
         "subsection Linear solver\n set Type = direct\nend\n"
         "subsection Nonlinear solver\n set Relative residual tolerance = 1e-11\n"
         " set Relative increment tolerance = 1e-11\nend\n"
         "subsection Stage expand\n set Type = predeformation\n set Bodies = "
      << predeformed << "\n set Nominal diameter = 20\n set Predeformation = "
      << predeformation
      << "\n set Axis = 0, 0, 0; 0, 0, 1\n set Number of steps = 2\nend\n";
    return s.str();
  }

  std::string
  body(const std::string &name,
       const unsigned int id,
       const double       c,
       const double       beta,
       const std::string &kernel)
  {
    std::ostringstream s;
    s << "subsection Body " << name << "\n set Material id = " << id
      << "\n set Element technology = " << kernel
      << "\n subsection neo-Hooke\n  set c = " << c << "\n  set beta = " << beta
      << "\n end\nend\n";
    return s.str();
  }
} // namespace

TEST(ShrinkFit, ContactPressureMatchesTwoCylinderClosedForm)
{
  const double      a = 8., b = 10., c = 13., delta = 0.02;
  const double      c_in = 1., c_out = 0.2, beta = 1.;
  const std::string text =
    common("inner, outer", "fit", "inner", 2. * delta / 20.) +
    body("inner", 1, c_in, beta, "displacement") +
    body("outer", 2, c_out, beta, "displacement") +
    "subsection Coupling fit\n set Type = mortar contact\n set Slave surface = 5\n set Master surface = 6\nend\n";
  Simulation sim(MPI_COMM_WORLD, text, true);
  sim.mesh_builder = [&](Triangulation<3> &tria) {
    cylinders(tria,
              {{Point<3>(a, 0, 0), Point<3>(b, q, L), {4, 24, 2}, 1},
               {Point<3>(b, 0, 0), Point<3>(c, q, L), {6, 24, 3}, 2}},
              [&](const double             r,
                  const types::material_id m) -> types::boundary_id {
                return std::abs(r - b) < 0.05 ? (m == 1 ? 5 : 6) : 0;
              });
  };
  sim.run();
  const double force =
    sim.system().find_coupling("fit")->normal_force(sim.system(), {});
  const double p_fe = force / (q * b * L);
  // The inner tube's reference is [a + delta, b + delta]: interference delta at
  // r = b.
  const double p_exact =
    lame_interface_pressures({neo_hooke_layer(a + delta, b + delta, c_in, beta),
                              neo_hooke_layer(b, c, c_out, beta)})[0];
  if (root())
    std::cout << "shrink fit, "
              << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << " ranks: contact pressure " << std::setprecision(8) << p_fe
              << " MPa, closed form " << p_exact << " MPa, relative error "
              << p_fe / p_exact - 1. << '\n';
  // Q1 Lame with 4 and 6 cells through the walls (about 0.5 %), the penalty
  // compliance (p/eps, about 0.2 % of delta) and finite strain at 0.2 %
  // interference: well inside 2 %.
  EXPECT_GT(p_exact, 0.);
  EXPECT_LT(std::abs(p_fe / p_exact - 1.), 0.02);
}

TEST(ShrinkFit, StentRingTiedToGraftMatchesThreeLayerClosedForm)
{
  // A stent ring (EAS, the stent's law scaled down), tied to a graft tube
  // (one solid-shell through its 0.1 mm), in frictionless contact with an
  // outer tube. The ring's reference grows by delta (predeformation).
  const double r0 = 9.5, r1 = 10., r2 = 10.1, r3 = 13., delta = 0.05;
  const double c_ring = 50., b_ring = 0.75, c_graft = 5., b_graft = 2.625,
               c_out = 0.2, b_out = 1.;
  const std::string text =
    common("ring, graft, outer", "tie, contact", "ring", 2. * delta / 20.) +
    body("ring", 1, c_ring, b_ring, "EAS") +
    body("graft", 2, c_graft, b_graft, "solid-shell") +
    body("outer", 3, c_out, b_out, "displacement") +
    "subsection Coupling tie\n set Type = mortar tying\n set Slave surface = 7\n set Master surface = 8\nend\n"
    "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 9\n set Master surface = 10\nend\n";
  Simulation sim(MPI_COMM_WORLD, text, true);
  sim.mesh_builder = [&](Triangulation<3> &tria) {
    cylinders(tria,
              {{Point<3>(r0, 0, 0), Point<3>(r1, q, L), {2, 24, 1}, 1},
               {Point<3>(r1, 0, 0), Point<3>(r2, q, L), {1, 24, 2}, 2},
               {Point<3>(r2, 0, 0), Point<3>(r3, q, L), {6, 24, 3}, 3}},
              [&](const double             r,
                  const types::material_id m) -> types::boundary_id {
                if (std::abs(r - r1) < 0.02)
                  return m == 2 ? 7 : 8;
                if (std::abs(r - r2) < 0.02)
                  return m == 2 ? 9 : 10;
                return 0;
              });
  };
  sim.run();
  const double force =
    sim.system().find_coupling("contact")->normal_force(sim.system(), {});
  // Estimate: the three layers as open-ended Lame cylinders, the ring's
  // reference radii shifted by delta, tied (equal position) to the graft,
  // the graft in contact with the outer tube; the force is the contact
  // pressure at r2 times the quarter surface (pi/2) r2 L.
  const auto p = lame_interface_pressures(
    {neo_hooke_layer(r0 + delta, r1 + delta, c_ring, b_ring),
     neo_hooke_layer(r1, r2, c_graft, b_graft),
     neo_hooke_layer(r2, r3, c_out, b_out)});
  const double estimate = p[1] * q * r2 * L;
  if (root())
    std::cout << "stent ring tied to a graft, "
              << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << " ranks: normal force " << std::setprecision(8) << force
              << " N, three-layer estimate " << estimate << " N (tie pressure "
              << p[0] << " MPa), relative difference " << force / estimate - 1.
              << '\n';
  // The estimate is exact for the layers as linear Lame cylinders; the FE
  // differs by the discretisation (two EAS cells through the ring, one
  // solid-shell through the graft, six Q1 through the tube), the penalty
  // compliance of tie and contact, and 0.5 % strain.
  EXPECT_GT(estimate, 0.);
  EXPECT_LT(std::abs(force / estimate - 1.), 0.05);
}
