// Issue 13, acceptance 1: the step observers of what a run reports against
// hand values, on 1 and 2 ranks:
// - fixation: a contact patch under a known uniform pressure p gives the
//   force p A on each of two halves of the contact surface, largest and mean
//   pressure p and contact area A;
// - stent-graft rings: the undeformed (cylindrical) graft gives the
//   diameter D at every ring, s equal to the axial distance, ovality and
//   buckling measure 0; the graft made elliptic (semi-axes a, b) gives the
//   closed forms of tests/unit/ring_fit.cc;
// - vessel slices: the slice of a straight tube is its luminal and
//   abluminal circle;
// - the ring fit and the weighted percentile with their samples split over
//   the ranks give the closed forms (no sample is gathered).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/core/distributed_quantile.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/ring_fit.h>
#include <modules/geometry/model_geometry.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "../contact_test_tools.h"

using namespace dealii;
using namespace evar;

namespace
{
  const MPI_Comm comm = MPI_COMM_WORLD;

  unsigned int
  rank()
  {
    return Utilities::MPI::this_mpi_process(comm);
  }

  std::string
  out_dir(const std::string &name)
  {
    return name + "_np" + std::to_string(Utilities::MPI::n_mpi_processes(comm));
  }

  /** A CSV file as a header and rows, read by every rank (after a barrier). */
  struct Csv
  {
    std::vector<std::string>              header;
    std::vector<std::vector<std::string>> rows;

    explicit Csv(const std::string &file)
    {
      MPI_Barrier(comm);
      std::ifstream in(file);
      if (!in)
        throw std::runtime_error("cannot open " + file);
      std::string line;
      std::getline(in, line);
      header = Utilities::split_string_list(line, ',');
      while (std::getline(in, line))
        if (!line.empty())
          rows.push_back(Utilities::split_string_list(line, ','));
    }

    double
    value(const unsigned int row, const std::string &column) const
    {
      const auto it = std::find(header.begin(), header.end(), column);
      if (it == header.end())
        throw std::runtime_error("no column " + column);
      return std::stod(rows.at(row)[it - header.begin()]);
    }

    std::string
    text(const unsigned int row, const std::string &column) const
    {
      const auto it = std::find(header.begin(), header.end(), column);
      if (it == header.end())
        throw std::runtime_error("no column " + column);
      return rows.at(row)[it - header.begin()];
    }
  };
} // namespace

TEST(ResultObservers, RingFitWithPointsSplitOverRanks)
{
  // Ellipse a = 13, b = 10 in the plane normal to (0.3, -0.5, 0.8), points
  // dealt round-robin to the ranks; a circle of radius 7 as a second ring.
  Tensor<1, 3> n({0.3, -0.5, 0.8});
  n /= n.norm();
  Tensor<1, 3> e1({1., 0., 0.});
  e1 -= (e1 * n) * n;
  e1 /= e1.norm();
  const Tensor<1, 3>                 e2 = cross_product_3d(n, e1);
  const double                       a = 13., b = 10.;
  std::vector<std::vector<Point<3>>> local(2);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
  for (unsigned int i = 0; i < 96; ++i)
    if (i % n_ranks == rank())
      {
        const double t = 2. * M_PI * i / 96;
        local[0].push_back(Point<3>(5., 6., 7.) + a * std::cos(t) * e1 +
                           b * std::sin(t) * e2);
        local[1].push_back(Point<3>(-1., 0., 2.) + 7. * std::cos(t) * e1 +
                           7. * std::sin(t) * e2);
      }
  const auto   fits = fit_rings(local, {}, comm);
  const double R =
    2. / M_PI * a * std::comp_ellint_2(std::sqrt(1. - b * b / (a * a)));
  if (rank() == 0)
    std::cout << "ellipse over " << n_ranks << " ranks: R = " << fits[0].radius
              << " (closed form " << R << "), deviation "
              << fits[0].max_deviation << " (closed form "
              << std::max(a - R, R - b) << "); circle: R = " << fits[1].radius
              << ", deviation " << fits[1].max_deviation << '\n';
  EXPECT_EQ(fits[0].n_points, 96u);
  EXPECT_NEAR(fits[0].radius, R, 1e-12 * a);
  EXPECT_NEAR(fits[0].max_deviation, std::max(a - R, R - b), 1e-12 * a);
  EXPECT_NEAR(fits[0].ovality(), (a - b) / R, 1e-12);
  EXPECT_NEAR(fits[1].radius, 7., 1e-12 * 7.);
  EXPECT_LT(fits[1].max_deviation, 1e-12 * 7.);
}

TEST(ResultObservers, WeightedPercentileWithSamplesSplitOverRanks)
{
  // Values 1..1000 dealt round-robin (in a scrambled order) to the ranks.
  //  set 0: unit weights, 95 %: the smallest v with v >= 950, 950;
  //  set 1: weight v, 95 %: the smallest v with v(v+1)/2 >= 0.95 * 500500
  //         = 475475, 975 (974 * 975 / 2 = 474825, 975 * 976 / 2 = 475800);
  //  set 2: unit weights, 100 %: the largest value, 1000;
  //  set 3: one value 2.5 three times: 2.5;  set 4: empty: NaN.
  //  set 5: values -500..499 (shifted), unit weights, 95 %: 449.
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
  std::vector<std::vector<std::pair<double, double>>> s(6), s100(1);
  for (unsigned int i = 0; i < 1000; ++i)
    {
      const unsigned int v = (i * 337) % 1000 + 1; // a permutation of 1..1000
      if (i % n_ranks != rank())
        continue;
      s[0].emplace_back(v, 1.);
      s[1].emplace_back(v, v);
      s100[0].emplace_back(v, 1.);
      s[5].emplace_back(double(v) - 501., 1.);
    }
  if (rank() == 0)
    s[3] = {{2.5, 1.}, {2.5, 2.}, {2.5, 0.5}};
  const auto q    = weighted_quantiles(s, 0.95, comm);
  const auto q100 = weighted_quantiles(s100, 1., comm);
  if (rank() == 0)
    std::cout << "95th percentiles: " << q[0] << ", " << q[1] << ", " << q[3]
              << ", " << q[5] << "; 100th: " << q100[0] << '\n';
  // The result is one of the samples: exact.
  EXPECT_EQ(q[0], 950.);
  EXPECT_EQ(q[1], 975.);
  EXPECT_EQ(q100[0], 1000.);
  EXPECT_EQ(q[3], 2.5);
  EXPECT_TRUE(std::isnan(q[4]));
  EXPECT_EQ(q[5], 449.);
}

namespace
{
  // Lower block [0,1]^2 x [0,1] (body 1, 3 x 3 x 2 cells), upper block
  // [0,1]^2 x [1,2] (body 2, 4 x 5 x 2 cells), non-matching, touching at
  // z = 1. Ids: lower x = 0: 1, y = 0: 2, z = 0: 3, top z = 2: 4, lower top
  // (master): 5; upper bottom (slave): 6 for x > 0.5 and 10 for x < 0.5 (on
  // element edges of the upper block); upper x = 0: 7, x = 1: 8, y = 1: 9.
  void
  blocks(Triangulation<3> &tria)
  {
    test_tools::make_blocks(
      tria,
      {{Point<3>(0, 0, 0), Point<3>(1, 1, 1), {3, 3, 2}, 1},
       {Point<3>(0, 0, 1), Point<3>(1, 1, 2), {4, 5, 2}, 2}});
    test_tools::set_boundary_ids(
      tria, [](const Point<3> &c, types::material_id m) -> types::boundary_id {
        if (std::abs(c[0]) < 1e-12)
          return m == 1 ? 1 : 7;
        if (std::abs(c[1]) < 1e-12)
          return 2;
        if (std::abs(c[0] - 1.) < 1e-12)
          return 8;
        if (std::abs(c[1] - 1.) < 1e-12)
          return 9;
        if (std::abs(c[2]) < 1e-12)
          return 3;
        if (std::abs(c[2] - 2.) < 1e-12)
          return 4;
        if (std::abs(c[2] - 1.) < 1e-12)
          return m == 1 ? 5 : (c[0] > 0.5 ? 6 : 10);
        return 0;
      });
  }
} // namespace

TEST(ResultObservers, FixationForceIsPressureTimesArea)
{
  // Frictionless contact, rollers on the sides (confined compression: the
  // contact surface keeps its area A = 1, each half 0.5), a dead pressure
  // p = 0.05 MPa on the top: the contact carries p uniformly.
  const double      p   = 0.05;
  const std::string dir = out_dir("result_observers_fixation");
  const std::string text =
    "set Bodies = lower, upper\nset Couplings = contact\nset Output interval = 0\nset Verbose = false\n"
    "set Output directory = " +
    dir +
    "\nset Step observers = fixation\n"
    "subsection Body lower\n set Material id = 1\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 2\n end\nend\n"
    "subsection Body upper\n set Material id = 2\n subsection neo-Hooke\n  set c = 0.3\n  set beta = 0.5\n end\nend\n"
    "set Loads = top\nsubsection Load top\n set Type = traction\n set Boundary ids = 4\n"
    " set Value = -0.05*t\n set Unit = MPa\n set Direction = 0, 0, 1\nend\n"
    "subsection Coupling contact\n set Type = mortar contact\n set Slave surface = 6, 10\n"
    " set Master surface = 5\nend\n"
    "subsection Dirichlet boundary conditions\n set Fixed components = 1: x, 7: x, 8: x, 2: y, 9: y, 3: z\nend\n"
    "subsection Linear solver\n set Type = direct\nend\n"
    "subsection Nonlinear solver\n set Relative residual tolerance = 1e-12\n"
    " set Relative increment tolerance = 1e-12\n set Absolute residual tolerance = 1e-14\n"
    " set Maximum iterations = 30\nend\n"
    "set Stages = load\nsubsection Stage load\n set End time = 1\n set Number of steps = 2\nend\n"
    "subsection Step observer fixation\n set Contact coupling = contact\n set Limb surfaces = 10; 6\nend\n";
  Simulation sim(comm, text, true);
  sim.mesh_builder = blocks;
  sim.run();
  const Csv csv(dir + "/fixation.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  const unsigned int last = 1;
  EXPECT_EQ(csv.value(last, "t"), 1.);
  for (const std::string k : {"1", "2"})
    {
      const double F      = csv.value(last, "F_" + k),
                   p_max  = csv.value(last, "p_max_" + k),
                   p_mean = csv.value(last, "p_mean_" + k),
                   A_c    = csv.value(last, "A_contact_" + k),
                   A      = csv.value(last, "A_" + k);
      if (rank() == 0)
        std::cout << "limb " << k << ": F = " << F << " N (p A = " << p * 0.5
                  << ", rel. error " << std::abs(F - p * 0.5) / (p * 0.5)
                  << "), p_max = " << p_max << ", p_mean = " << p_mean
                  << " MPa, contact area " << A_c << ", area " << A
                  << " mm^2\n";
      // The patch test transmits p to 1e-6 (tests/mpi/mortar_contact_patch.cc);
      // the written values carry 12 digits.
      EXPECT_NEAR(F, p * 0.5, 1e-6 * p);
      EXPECT_NEAR(p_max, p, 1e-6 * p);
      EXPECT_NEAR(p_mean, p, 1e-6 * p);
      // Rollers keep the lateral size: the area is exact up to the written
      // digits.
      EXPECT_NEAR(A, 0.5, 1e-11);
      EXPECT_NEAR(A_c, 0.5, 1e-11);
    }
  // Half the load at the first step (t = 0.5).
  EXPECT_NEAR(csv.value(0, "F_1") + csv.value(0, "F_2"), 0.5 * p, 1e-6 * p);
}

namespace
{
  // The stent-graft alone (no vessel): D = 25, L = 30, two limbs, 48 graft
  // elements around, 3.75 mm axial size; no stage runs, the observers write
  // the initial (undeformed) state at set-up.
  std::string
  stent_graft_text(const std::string &dir)
  {
    return "set Bodies = stent, graft\nset Output interval = 0\nset Verbose = false\n"
           "set Output directory = " +
           dir +
           "\nset Step observers = stent-graft rings\n"
           "subsection Mesh\n set Type = EVAR model\nend\n"
           "subsection Geometry\n set Vessel source = none\n set Stent-graft = true\nend\n"
           "subsection Stent-graft\n set Nominal diameter = 25\n set Length = 30\n set Number of limbs = 2\n"
           " set Limb height = 12\n set Periods per limb = 4\n set Graft circumferential elements = 48\n"
           " set Graft axial element size = 3.75\n set Wire segments per period = 6\n"
           " set Wire cross-section elements = 1\nend\n"
           "subsection Body stent\n set Material id = 3\nend\n"
           "subsection Body graft\n set Material id = 4\nend\n"
           "set Stages = hold\nsubsection Stage hold\n set Held bodies = stent, graft\nend\n";
  }
} // namespace

TEST(ResultObservers, CylindricalGraftHasDiameterDAndNoOvality)
{
  const std::string dir = out_dir("result_observers_rings");
  Simulation        sim(comm, stent_graft_text(dir), true);
  sim.setup();
  const Csv    csv(dir + "/sg_rings_0000.csv");
  const double D = 25., L = 30.;
  unsigned int n_graft = 0, n_stent = 0;
  double worst_d = 0., worst_ovality = 0., worst_deviation = 0., worst_s = 0.;
  for (unsigned int r = 0; r < csv.rows.size(); ++r)
    if (csv.text(r, "body") == "graft")
      {
        // The luminal nodes lie on the circle of diameter D; s is the distance
        // from z = 0.
        worst_d =
          std::max(worst_d, std::abs(csv.value(r, "mean_diameter") - D));
        worst_d = std::max(worst_d, std::abs(csv.value(r, "fit_diameter") - D));
        worst_ovality = std::max(worst_ovality, csv.value(r, "ovality"));
        worst_deviation =
          std::max(worst_deviation, csv.value(r, "max_radial_deviation"));
        worst_s =
          std::max(worst_s,
                   std::abs(csv.value(r, "s") + csv.value(r, "z_mesh")));
        EXPECT_EQ(csv.value(r, "n_points"), 48.);
        ++n_graft;
      }
    else
      {
        // Stent exterior nodes lie on the graft's 48 planar facets: radius
        // between (D/2) cos(pi/48) and D/2.
        EXPECT_LE(csv.value(r, "max_diameter"), D * (1. + 1e-12));
        EXPECT_GE(csv.value(r, "min_diameter"),
                  D * std::cos(M_PI / 48.) * (1. - 1e-12));
        ++n_stent;
      }
  if (rank() == 0)
    std::cout << n_graft << " graft rings: largest |d - D| = " << worst_d
              << " mm, ovality " << worst_ovality << ", buckling measure "
              << worst_deviation << " mm, |s - (-z)| " << worst_s << " mm; "
              << n_stent << " stent rings\n";
  EXPECT_EQ(n_graft, 9u); // 30 / 3.75 = 8 elements along: 9 rings
  EXPECT_EQ(n_stent, 2u);
  // Generated coordinates of size 30 mm and the 12 written digits: 1e-9 mm.
  EXPECT_LT(worst_d, 1e-9 * D);
  EXPECT_LT(worst_ovality, 1e-10);
  EXPECT_LT(worst_deviation, 1e-9 * D);
  EXPECT_LT(worst_s, 1e-9 * L);
  EXPECT_NEAR(csv.value(n_graft - 1, "s"), L, 1e-9 * L);
}

TEST(ResultObservers, EllipticGraftGivesTheClosedForm)
{
  // The graft made elliptic: every graft node (X, Y, Z) moved to
  // (X a / R0, Y b / R0, Z), R0 = D/2, so its luminal rings are ellipses of
  // semi-axes a, b sampled at 48 even parameter values.
  const std::string dir = out_dir("result_observers_ellipse");
  Simulation        sim(comm, stent_graft_text(dir), true);
  sim.setup();
  auto                         &s  = sim.system();
  const double                  R0 = 12.5, a = 13.5, b = 11.;
  TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, comm);
  for (const auto &node : s.nodes)
    if (node.owned && node.body == BodyIds::graft)
      {
        const Point<3> X = s.reference_position(node);
        u[node.dofs[0]]  = X[0] * (a / R0 - 1.);
        u[node.dofs[1]]  = X[1] * (b / R0 - 1.);
      }
  u.compress(VectorOperation::insert);
  s.set_solution(u);

  ParameterHandler prm;
  StepObserverList::declare_parameters("stent-graft rings", prm);
  prm.parse_input_from_string("set File prefix = ellipse\nset Stent body =\n");
  auto observer = StepObserverList::create("stent-graft rings");
  observer->initialize_simulator(sim);
  observer->parse_parameters(prm);
  observer->initialize();

  const Csv    csv(dir + "/ellipse_0000.csv");
  const double R =
    2. / M_PI * a * std::comp_ellint_2(std::sqrt(1. - b * b / (a * a)));
  const double deviation = std::max(a - R, R - b);
  double       worst_R = 0., worst_dev = 0., worst_ov = 0., worst_dmax = 0.;
  unsigned int n = 0;
  for (unsigned int r = 0; r < csv.rows.size(); ++r)
    {
      ASSERT_EQ(csv.text(r, "body"), "graft");
      worst_R =
        std::max(worst_R, std::abs(0.5 * csv.value(r, "fit_diameter") - R));
      worst_dev =
        std::max(worst_dev,
                 std::abs(csv.value(r, "max_radial_deviation") - deviation));
      worst_ov =
        std::max(worst_ov, std::abs(csv.value(r, "ovality") - (a - b) / R));
      worst_dmax =
        std::max(worst_dmax, std::abs(csv.value(r, "max_diameter") - 2. * a));
      ++n;
    }
  if (rank() == 0)
    std::cout << n << " elliptic rings (a = " << a << ", b = " << b
              << "): largest |R - " << R << "| = " << worst_R
              << ", |deviation - " << deviation << "| = " << worst_dev
              << ", |ovality - " << (a - b) / R << "| = " << worst_ov
              << ", |d_max - 2a| = " << worst_dmax << '\n';
  EXPECT_EQ(n, 9u);
  // 48 samples: the trapezoidal mean of r(t) is exact to (0.1)^24; the rest
  // is the round-off of the positions and the 12 written digits.
  EXPECT_LT(worst_R, 1e-9 * a);
  EXPECT_LT(worst_dev, 1e-9 * a);
  EXPECT_LT(worst_ov, 1e-10);
  EXPECT_LT(worst_dmax, 1e-9 * a);
}

TEST(ResultObservers, SliceOfATubeIsItsOutline)
{
  // Straight tube, lumen diameter 22.5, wall 1.5 (abluminal diameter 25.5),
  // 16 elements around: the slice normal to the axis at a centreline point
  // passes through a ring of 16 nodes on each circle, so every outline point
  // lies at radius 11.25 (lumen) or 12.75 (abluminal) up to the round-off of
  // the generated coordinates, and each outline is one closed 16-gon.
  const std::string dir = out_dir("result_observers_slices");
  const std::string text =
    "set Bodies = wall\nset Output interval = 0\nset Verbose = false\n"
    "set Output directory = " +
    dir +
    "\nset Step observers = vessel slices\n"
    "subsection Mesh\n set Type = EVAR model\nend\n"
    "subsection Geometry\n set Vessel source = tube\n set Stent-graft = false\nend\n"
    "subsection Tube vessel\n set Lumen diameter = 22.5\n set Wall thickness = 1.5\n set Length = 50\n"
    " set Inlet length = 10\n set Axial element size = 3.75\n set Circumferential elements = 16\n"
    " set Wall layers = 1\nend\n"
    "subsection Body wall\n set Material id = 1\nend\n"
    "subsection Step observer vessel slices\n set Slices = middle: 25\nend\n"
    "set Stages = hold\nsubsection Stage hold\n set Held bodies = wall\nend\n";
  Simulation sim(comm, text, true);
  sim.setup();
  const Csv             csv(dir + "/slice_middle_0000.csv");
  unsigned int          n[2]     = {0, 0};
  double                worst[2] = {0., 0.};
  std::set<std::string> loops[2];
  const double          R[2] = {11.25, 12.75};
  for (unsigned int r = 0; r < csv.rows.size(); ++r)
    {
      const unsigned int k = csv.text(r, "surface") == "lumen" ? 0 : 1;
      ++n[k];
      worst[k] = std::max(worst[k], std::abs(csv.value(r, "radius") - R[k]));
      // The current radius about the tube axis (x = y = 0), independently of
      // the slice's frame.
      worst[k] =
        std::max(worst[k],
                 std::abs(std::hypot(csv.value(r, "x"), csv.value(r, "y")) -
                          R[k]));
      loops[k].insert(csv.text(r, "loop"));
      EXPECT_LT(std::abs(csv.value(r, "von_mises")),
                1e-12); // the unloaded state
    }
  const Csv index(dir + "/slice.csv");
  if (rank() == 0)
    std::cout << "slice at s = " << index.value(0, "s") << ": " << n[0]
              << " lumen points, largest |r - " << R[0] << "| = " << worst[0]
              << "; " << n[1] << " abluminal points, largest |r - " << R[1]
              << "| = " << worst[1] << '\n';
  EXPECT_EQ(n[0], 16u);
  EXPECT_EQ(n[1], 16u);
  EXPECT_EQ(loops[0].size(), 1u);
  EXPECT_EQ(loops[1].size(), 1u);
  // Generated coordinates (cos, sin of the ring angles) and 12 written digits.
  EXPECT_LT(worst[0], 1e-9 * R[0]);
  EXPECT_LT(worst[1], 1e-9 * R[1]);
  // The plane: normal to the axis (-z) through a centreline point near s = 25
  // (z = 10 - s).
  EXPECT_NEAR(index.value(0, "t_z"), -1., 1e-12);
  EXPECT_NEAR(index.value(0, "z_C"), 10. - index.value(0, "s"), 1e-9);
  EXPECT_NEAR(index.value(0, "s"), 25., 3.75);
  // Every point of the slice lies in it.
  for (unsigned int r = 0; r < csv.rows.size(); ++r)
    EXPECT_NEAR(csv.value(r, "z"), index.value(0, "z_C"), 1e-9);
}

TEST(ResultObservers, VesselStressOfAHomogeneousStretch)
{
  // Straight tube (lumen 22.5, wall 1.5, 50 mm long in 10 layers of 5 mm,
  // 16 around, one wall layer: every node on the lumen or abluminal
  // surface), compressible neo-Hooke (E15), every node prescribed
  // u = (a x, a y, b z) t: the homogeneous F = diag(1 + a, 1 + a, 1 + b) at
  // t = 1, exact in the FE space. Closed form of (E15): S = 2c(I - J^-2beta
  // C^-1), sigma = F S F^T / J, so sigma_xx = sigma_yy = 2c(l_a^2 -
  // J^-2beta)/J, sigma_zz = 2c(l_b^2 - J^-2beta)/J and von Mises |sigma_zz -
  // sigma_xx|; the largest principal Green-Lagrange strain (l_b^2 - 1)/2 (no
  // prestress: E = Eu). Regions by arc length from the inlet (z = 10): 'first:
  // 0, 20' holds the 4 proximal layers (64 cells), 'second: 20, 50' the other 6
  // (96).
  const double       a = -0.02, b = 0.1, c = 0.1, beta = 2.625;
  const std::string  dir = out_dir("result_observers_vessel_stress");
  std::ostringstream text;
  text
    << std::setprecision(17)
    << "set Bodies = wall\nset Output interval = 0\nset Verbose = false\n"
    << "set Output directory = " << dir
    << "\nset Step observers = vessel stress\n"
    << "subsection Mesh\n set Type = EVAR model\nend\n"
    << "subsection Geometry\n set Vessel source = tube\n set Stent-graft = false\nend\n"
    << "subsection Tube vessel\n set Lumen diameter = 22.5\n set Wall thickness = 1.5\n set Length = 50\n"
    << " set Inlet length = 10\n set Axial element size = 5\n set Circumferential elements = 16\n"
    << " set Wall layers = 1\nend\n"
    << "subsection Body wall\n set Material id = 1\n set Material law = neo-Hooke\n"
    << " subsection neo-Hooke\n  set c = " << c << "\n  set beta = " << beta
    << "\n end\nend\n"
    << "subsection Dirichlet boundary conditions\n"
    << " set Prescribed boundary ids = vessel lumen, vessel abluminal\n"
    << " set Prescribed displacement = " << a << "*x*t; " << a << "*y*t; " << b
    << "*z*t\nend\n"
    << "subsection Step observer vessel stress\n set Regions = first: 0, 20; second: 20, 50\nend\n"
    << "set Stages = stretch\nsubsection Stage stretch\n set End time = 1\n set Number of steps = 1\nend\n";
  Simulation sim(comm, text.str(), true);
  sim.run();

  const double la = 1. + a, lb = 1. + b, J = la * la * lb,
               Jp   = std::pow(J, -2. * beta);
  const double s_xx = 2. * c * (la * la - Jp) / J,
               s_zz = 2. * c * (lb * lb - Jp) / J;
  const double vm = std::abs(s_zz - s_xx), E = 0.5 * (lb * lb - 1.);
  const Csv    csv(dir + "/vessel_stress.csv");
  ASSERT_EQ(csv.rows.size(), 1u); // one row per converged step
  const unsigned int last = 0;
  if (rank() == 0)
    std::cout << "homogeneous stretch: von Mises "
              << csv.value(last, "first_von_mises_max") << " (closed form "
              << vm << "), E " << csv.value(last, "second_E_p95")
              << " (closed form " << E << ")\n";
  for (const std::string r : {"first", "second"})
    {
      for (const std::string q : {"_von_mises_max", "_von_mises_p95"})
        EXPECT_NEAR(csv.value(last, r + q), vm, 1e-9 * vm) << r + q;
      for (const std::string q : {"_E_max", "_E_p95", "_Eu_max", "_Eu_p95"})
        EXPECT_NEAR(csv.value(last, r + q), E, 1e-9 * E) << r + q;
    }
  EXPECT_EQ(csv.value(last, "first_cells"), 64.);
  EXPECT_EQ(csv.value(last, "second_cells"), 96.);
}
