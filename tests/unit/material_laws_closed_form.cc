// Homogeneous deformations with closed-form or independently computed
// stresses: neo-Hooke (E15) and Raghavan-Vorp (E18) in uniaxial and
// equibiaxial tension near the incompressible limit, GOH (E17) equibiaxial
// against finite differences of an energy written out here, tension-only
// fibres, and the small-strain shear moduli used for the default bulk moduli.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <modules/core/material_law.h>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>

using namespace dealii;
using namespace evar;

namespace
{
  constexpr int dim = 3;

  std::unique_ptr<MaterialLaw<dim>>
  make_law(const std::string                        &name,
           const std::map<std::string, std::string> &overrides = {})
  {
    ParameterHandler prm;
    MaterialLawFactory<dim>::declare_parameters(prm);
    prm.enter_subsection(name);
    for (const auto &[key, value] : overrides)
      prm.set(key, value);
    prm.leave_subsection();
    return MaterialLawFactory<dim>::create(name, prm);
  }

  Tensor<2, dim>
  diag(const double l1, const double l2, const double l3)
  {
    Tensor<2, dim> F;
    F[0][0] = l1;
    F[1][1] = l2;
    F[2][2] = l3;
    return F;
  }

  SymmetricTensor<2, dim>
  cauchy(const MaterialLaw<dim>         &law,
         const Tensor<2, dim>           &F,
         const MaterialPointFields<dim> &f)
  {
    const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
    const SymmetricTensor<2, dim> S = law.second_piola_kirchhoff(C, f);
    return symmetrize(Tensor<2, dim>(F * Tensor<2, dim>(S) * transpose(F))) /
           determinant(F);
  }

  // Newton for g(x) = 0 with a central-difference derivative; stops at
  // |g| <= tol. Fails the test if it does not converge in 50 steps.
  // Near incompressibility g is a difference of terms of size K (bulk
  // modulus), so tol must be relative to K: rounding leaves ~1e-15 K.
  double
  newton(const std::function<double(double)> &g, double x, const double tol)
  {
    for (unsigned int it = 0; it < 50; ++it)
      {
        const double r = g(x);
        if (std::abs(r) <= tol)
          return x;
        const double h  = 1e-7 * x;
        const double dg = (g(x + h) - g(x - h)) / (2. * h);
        x -= r / dg;
      }
    if (std::abs(g(x)) <= 10. * tol)
      return x;
    ADD_FAILURE() << "Newton for the lateral stretch did not converge";
    return x;
  }

  // Axial Cauchy stress in uniaxial tension (traction-free lateral faces,
  // F = diag(l, m, m)) and in-plane stress in equibiaxial tension (free
  // thickness, F = diag(l, l, m)); the lateral stretch m by Newton.
  double
  uniaxial_stress(const MaterialLaw<dim>         &law,
                  const double                    l,
                  const MaterialPointFields<dim> &f = {})
  {
    const double scale = law.reference_bulk_modulus(f);
    const double m =
      newton([&](double m) { return cauchy(law, diag(l, m, m), f)[1][1]; },
             1. / std::sqrt(l),
             1e-13 * scale);
    // Both lateral faces are free (symmetry), to the rounding of Newton's
    // residual.
    EXPECT_LT(std::abs(cauchy(law, diag(l, m, m), f)[2][2]), 1e-12 * scale);
    return cauchy(law, diag(l, m, m), f)[0][0];
  }

  double
  equibiaxial_stress(const MaterialLaw<dim>         &law,
                     const double                    l,
                     const MaterialPointFields<dim> &f = {})
  {
    const double scale = law.reference_bulk_modulus(f);
    const double m =
      newton([&](double m) { return cauchy(law, diag(l, l, m), f)[2][2]; },
             1. / (l * l),
             1e-13 * scale);
    return cauchy(law, diag(l, l, m), f)[0][0];
  }

  // Relative deviation from the incompressible closed form, largest over a
  // range of stretches (tension and compression).
  double
  incompressible_deviation(
    const MaterialLaw<dim>              &law,
    const std::function<double(double)> &uniaxial_exact,
    const std::function<double(double)> &equibiaxial_exact)
  {
    double dev = 0.;
    for (const double l : {0.8, 0.9, 1.1, 1.3, 1.6})
      {
        dev = std::max(dev,
                       std::abs(uniaxial_stress(law, l) - uniaxial_exact(l)) /
                         std::abs(uniaxial_exact(l)));
        dev =
          std::max(dev,
                   std::abs(equibiaxial_stress(law, l) - equibiaxial_exact(l)) /
                     std::abs(equibiaxial_exact(l)));
      }
    return dev;
  }
} // namespace

// Incompressible neo-Hooke Psi = c (I1 - 3): uniaxial sigma = 2c (l^2 - 1/l),
// equibiaxial sigma = 2c (l^2 - 1/l^4). E15 with large beta (Poisson ratio
// beta/(1 + 2 beta) -> 1/2) approaches it at first order in 1/beta.
TEST(NeoHookeClosedForm, UniaxialAndEquibiaxialNearIncompressible)
{
  const double c    = 1.5;
  const auto   uni  = [c](double l) { return 2. * c * (l * l - 1. / l); };
  const auto   equi = [c](double l) {
    return 2. * c * (l * l - std::pow(l, -4.));
  };
  const double dev3 = incompressible_deviation(
    *make_law("neo-Hooke", {{"c", "1.5"}, {"beta", "1000"}}), uni, equi);
  const double dev4 = incompressible_deviation(
    *make_law("neo-Hooke", {{"c", "1.5"}, {"beta", "10000"}}), uni, equi);
  std::cout << "[ measured ] neo-Hooke deviation from incompressible: beta=1e3 "
            << dev3 << ", beta=1e4 " << dev4 << std::endl;
  // The deviation is O(mu/K) = O(1/(2 beta)) times stretch-dependent factors
  // of order one to ten: 1e-3 at beta = 1e4 leaves a factor ~20 of margin.
  EXPECT_LT(dev4, 1e-3);
  // First-order convergence in 1/beta: a tenfold beta must reduce the
  // deviation about tenfold (a wrong limit would not converge at all).
  EXPECT_GT(dev3 / dev4, 7.);
  EXPECT_LT(dev3 / dev4, 13.);
}

// Incompressible Raghavan-Vorp: sigma = 2 (l^2 - 1/l) (a + 2b (I1 - 3)) with
// I1 = l^2 + 2/l (uniaxial), sigma = 2 (l^2 - 1/l^4)(a + 2b (I1 - 3)) with
// I1 = 2 l^2 + 1/l^4 (equibiaxial).
TEST(RaghavanVorpClosedForm, UniaxialAndEquibiaxialNearIncompressible)
{
  const double a = 0.174, b = 1.881;
  const auto   uni = [=](double l) {
    return 2. * (l * l - 1. / l) * (a + 2. * b * (l * l + 2. / l - 3.));
  };
  const auto equi = [=](double l) {
    return 2. * (l * l - std::pow(l, -4.)) *
           (a + 2. * b * (2. * l * l + std::pow(l, -4.) - 3.));
  };
  const double dev3 =
    incompressible_deviation(*make_law("Raghavan-Vorp AAA wall",
                                       {{"Bulk modulus", "34800"}}),
                             uni,
                             equi);
  const double dev4 =
    incompressible_deviation(*make_law("Raghavan-Vorp AAA wall",
                                       {{"Bulk modulus", "348000"}}),
                             uni,
                             equi);
  std::cout
    << "[ measured ] Raghavan-Vorp deviation from incompressible: K=1e5 mu "
    << dev3 << ", K=1e6 mu " << dev4 << std::endl;
  // The deviation is ~2 sigma/K (J - 1 ~ sigma/K changes bar-I1, which the
  // stress depends on steeply through b): at the largest equibiaxial stretch
  // 1.6, sigma ~ 42 MPa = 1.2e5 mu, so K = 1e6 mu gives ~3e-4; 1e-3 leaves
  // a factor ~4 of margin.
  EXPECT_LT(dev4, 1e-3);
  EXPECT_GT(dev3 / dev4, 7.);
  EXPECT_LT(dev3 / dev4, 13.);
}

namespace
{
  // GOH energy (E16)+(E17) written out independently of the law's code, for
  // F = diag(l1, l2, l3) and in-plane fibres at +-gamma from e1.
  double
  goh_energy(const double l1,
             const double l2,
             const double l3,
             const double gamma)
  {
    const double c = 0.1009, k1 = 4.070, k2 = 166.5, kappa = 0.16, K = 10.02;
    const double J  = l1 * l2 * l3;
    const double f  = std::pow(J, -2. / 3.);
    const double I1 = f * (l1 * l1 + l2 * l2 + l3 * l3);
    // a = (cos g, +-sin g, 0): a.C a = l1^2 cos^2 g + l2^2 sin^2 g for both.
    const double I4  = f * (l1 * l1 * std::cos(gamma) * std::cos(gamma) +
                           l2 * l2 * std::sin(gamma) * std::sin(gamma));
    double       psi = c * (I1 - 3.) + K / 4. * (J * J - 2. * std::log(J) - 1.);
    if (I4 > 1.)
      {
        const double E = kappa * I1 + (1. - 3. * kappa) * I4 - 1.;
        psi += 2. * k1 / (2. * k2) * (std::exp(k2 * E * E) - 1.);
      }
    return psi;
  }

  // Principal Cauchy stress sigma_i = l_i/J dW/dl_i, central differences.
  Tensor<1, dim>
  goh_principal_stress_fd(const double l1,
                          const double l2,
                          const double l3,
                          const double gamma)
  {
    const double   h = 1e-7;
    const double   J = l1 * l2 * l3;
    Tensor<1, dim> s;
    s[0] =
      l1 / J *
      (goh_energy(l1 + h, l2, l3, gamma) - goh_energy(l1 - h, l2, l3, gamma)) /
      (2. * h);
    s[1] =
      l2 / J *
      (goh_energy(l1, l2 + h, l3, gamma) - goh_energy(l1, l2 - h, l3, gamma)) /
      (2. * h);
    s[2] =
      l3 / J *
      (goh_energy(l1, l2, l3 + h, gamma) - goh_energy(l1, l2, l3 - h, gamma)) /
      (2. * h);
    return s;
  }

  MaterialPointFields<dim>
  in_plane_fibres(const double gamma)
  {
    MaterialPointFields<dim> f;
    f.fibre_directions = {
      Tensor<1, dim>({std::cos(gamma), std::sin(gamma), 0.}),
      Tensor<1, dim>({std::cos(gamma), -std::sin(gamma), 0.})};
    return f;
  }
} // namespace

TEST(GOHClosedForm, EquibiaxialMatchesFiniteDifferencesOfTheEnergy)
{
  const auto   law   = make_law("GOH healthy wall");
  const double gamma = 49.98 * numbers::PI / 180.;
  const auto   f     = in_plane_fibres(gamma);
  double       worst = 0.;
  for (const double l : {1.02, 1.05, 1.08, 1.12})
    {
      const double m =
        newton([&](double m) { return cauchy(*law, diag(l, l, m), f)[2][2]; },
               1. / (l * l),
               1e-13);
      const SymmetricTensor<2, dim> sigma = cauchy(*law, diag(l, l, m), f);
      const Tensor<1, dim> fd    = goh_principal_stress_fd(l, l, m, gamma);
      const double         scale = std::abs(sigma[0][0]);
      // Central differences with h = 1e-7: truncation h^2 W''' / W' <~ 1e-8
      // even with the steep exponential (k2 = 166.5), rounding eps W/(h W')
      // <~ 1e-8; 1e-6 is two orders above both.
      for (unsigned int i = 0; i < dim; ++i)
        {
          EXPECT_LT(std::abs(sigma[i][i] - fd[i]), 1e-6 * scale)
            << "l = " << l << ", i = " << i;
          worst = std::max(worst, std::abs(sigma[i][i] - fd[i]) / scale);
        }
      // The two symmetric families carry no in-plane shear under diagonal F.
      EXPECT_LT(std::abs(sigma[0][1]), 1e-12 * scale);
      // Fibres active: the in-plane stress must exceed the matrix-only one
      // (clearly from 5 % stretch on), otherwise the comparison would not
      // test the fibre term.
      const auto   matrix_only = make_law("GOH healthy wall", {{"k1", "0"}});
      const double s_matrix    = cauchy(*matrix_only, diag(l, l, m), f)[0][0];
      EXPECT_GT(sigma[0][0], (l >= 1.05 ? 1.2 : 1.) * s_matrix) << "l = " << l;
    }
  std::cout
    << "[ measured ] GOH equibiaxial: max rel. deviation from FD of the energy "
    << worst << std::endl;
}

TEST(GOHClosedForm, FibresCarryNoCompression)
{
  const auto law         = make_law("GOH healthy wall");
  const auto matrix_only = make_law("GOH healthy wall", {{"k1", "0"}});
  const auto f           = in_plane_fibres(49.98 * numbers::PI / 180.);
  // Equibiaxial in-plane compression (both fibre families shortened, bar-I4
  // < 1) and uniaxial compression along e1; with the tension-only switch the
  // fibres add nothing, so stress and tangent equal the matrix-only law's to
  // rounding (the same operations minus the skipped terms).
  for (const Tensor<2, dim> &F :
       {diag(0.95, 0.95, 1.1), diag(0.9, 1.02, 1.02), diag(0.97, 0.97, 0.97)})
    {
      const SymmetricTensor<2, dim> C    = symmetrize(transpose(F) * F);
      const double                  Jm23 = std::pow(determinant(C), -1. / 3.);
      for (const auto &a : f.fibre_directions)
        ASSERT_LT(Jm23 * (a * (C * a)), 1.)
          << "test set-up: fibre not in compression";
      const auto S  = law->second_piola_kirchhoff(C, f);
      const auto S0 = matrix_only->second_piola_kirchhoff(C, f);
      EXPECT_LT((S - S0).norm(), 1e-14 * S0.norm());
      EXPECT_LT((law->material_tangent(C, f) -
                 matrix_only->material_tangent(C, f))
                  .norm(),
                1e-14 * matrix_only->material_tangent(C, f).norm());
    }
  // One family stretched, the other shortened: the fibre part of the stress,
  // S - S0, must be exactly the stretched family's 2 dW_1/dC, W_1 its fibre
  // energy written out here and differentiated by central differences; a
  // contribution of the shortened family would show up as a mismatch of the
  // order of the fibre stress itself.
  Tensor<2, dim> F  = unit_symmetric_tensor<dim>();
  const auto    &a1 = f.fibre_directions[0];
  const auto    &a2 = f.fibre_directions[1];
  F += 0.06 * outer_product(a1, a1) - 0.03 * outer_product(a2, a2);
  const SymmetricTensor<2, dim> C    = symmetrize(transpose(F) * F);
  const double                  Jm23 = std::pow(determinant(C), -1. / 3.);
  ASSERT_GT(Jm23 * (a1 * (C * a1)), 1.);
  ASSERT_LT(Jm23 * (a2 * (C * a2)), 1.);
  const SymmetricTensor<2, dim> dS = law->second_piola_kirchhoff(C, f) -
                                     matrix_only->second_piola_kirchhoff(C, f);
  const auto W1 = [&](const SymmetricTensor<2, dim> &C) {
    const double k1 = 4.070, k2 = 166.5, kappa = 0.16;
    const double j = std::pow(determinant(C), -1. / 3.);
    const double E =
      kappa * j * trace(C) + (1. - 3. * kappa) * j * (a1 * (C * a1)) - 1.;
    return k1 / (2. * k2) * (std::exp(k2 * E * E) - 1.);
  };
  SymmetricTensor<2, dim> S_fd;
  const double            h = 1e-7;
  for (unsigned int i = 0; i < dim; ++i)
    for (unsigned int j = i; j < dim; ++j)
      {
        // Perturbing the stored (i,j) component moves C_ij and C_ji together.
        SymmetricTensor<2, dim> Cp = C, Cm = C;
        Cp[i][j] += h;
        Cm[i][j] -= h;
        S_fd[i][j] = (i == j ? 2. : 1.) * (W1(Cp) - W1(Cm)) / (2. * h);
      }
  // Central differences, h = 1e-7: truncation and rounding both <~ 1e-8 of
  // |S_fd|; 1e-6 is far below the size of a spurious second family (O(1)).
  EXPECT_LT((dS - S_fd).norm(), 1e-6 * S_fd.norm());
  EXPECT_GT(S_fd.norm(), 0.1 * matrix_only->second_piola_kirchhoff(C, f).norm())
    << "test set-up: the fibre term must be significant";
}

// Small-strain shear moduli behind the default bulk moduli (Poisson 0.49):
// simple shear F = I + g e1 (x) e2 gives sigma_12 = mu g + O(g^3).
TEST(SmallStrainShearModulus, MatchesReferenceShearModulus)
{
  const double   g = 1e-6;
  Tensor<2, dim> F = unit_symmetric_tensor<dim>();
  F[0][1]          = g;
  MaterialPointFields<dim> f;
  for (const double depth : {0., 0.3, 0.5, 0.8, 1.})
    {
      f.ilt_relative_depth = depth;
      for (const std::string name :
           {"neo-Hooke", "Raghavan-Vorp AAA wall", "Gasser ILT"})
        {
          const auto   law = make_law(name);
          const double mu  = cauchy(*law, F, f)[0][1] / g;
          // O(g^2) = 1e-12 nonlinearity, rounding eps/g ~ 1e-10 of mu.
          EXPECT_NEAR(mu, law->reference_shear_modulus(f), 1e-8 * mu) << name;
        }
    }
}

namespace
{
  // Invariants of one fibre direction a, written out here: {bar-I1, bar-I4, E}.
  std::array<double, 3>
  fibre_invariants(const SymmetricTensor<2, dim> &C, const Tensor<1, dim> &a)
  {
    const double kappa = 0.16;
    const double j     = std::pow(determinant(C), -1. / 3.);
    const double I1    = j * trace(C);
    const double I4    = j * (a * (C * a));
    return {{I1, I4, kappa * I1 + (1. - 3. * kappa) * I4 - 1.}};
  }

  // Bisection for the t in [lo, hi] where g changes sign.
  double
  bisect(const std::function<double(double)> &g, double lo, double hi)
  {
    EXPECT_LT(g(lo) * g(hi), 0.) << "test set-up: no sign change";
    for (unsigned int it = 0; it < 200 && hi - lo > 1e-15; ++it)
      {
        const double mid                 = 0.5 * (lo + hi);
        (g(lo) * g(mid) <= 0. ? hi : lo) = mid;
      }
    return 0.5 * (lo + hi);
  }
} // namespace

// Path F(t) = I + t a1 (x) a1 + 0.15 e3 (x) e3 (fibre 1 lengthened, the wall
// thickened so that bar-I1 > 3): family 1 switches on at bar-I4 = 1 (METHOD
// criterion) or at E = 0 ("fibre strain"); family 2 stays shortened.
TEST(GOHTensionSwitch,
     PublishedCriterionJumpsByTheFibreStressStrainCriterionIsContinuous)
{
  const auto  f    = in_plane_fibres(49.98 * numbers::PI / 180.);
  const auto &a1   = f.fibre_directions[0];
  const auto  C_of = [&](double t) {
    Tensor<2, dim> F = unit_symmetric_tensor<dim>();
    F += t * outer_product(a1, a1);
    F[2][2] += 0.15;
    return symmetrize(transpose(F) * F);
  };
  const double eps = 1e-10;

  // METHOD's criterion: S jumps at bar-I4 = 1 by the fibre stress there,
  // 2 dW_1/dC with E = kappa (bar-I1 - 3) > 0.
  {
    const auto   law = make_law("GOH healthy wall");
    const double t =
      bisect([&](double t) { return fibre_invariants(C_of(t), a1)[1] - 1.; },
             0.,
             0.3);
    const auto inv = fibre_invariants(C_of(t), a1);
    ASSERT_GT(inv[0] - 3., 1e-3)
      << "test set-up: bar-I1 must exceed 3 for a jump";
    ASSERT_LT(fibre_invariants(C_of(t), f.fibre_directions[1])[1], 1.);
    const SymmetricTensor<2, dim> jump =
      law->second_piola_kirchhoff(C_of(t + eps), f) -
      law->second_piola_kirchhoff(C_of(t - eps), f);
    // Expected jump: kappa and b as in the law, 2 psi'(E) (kappa G1 + b G4)
    // from central differences of W_1 at the switch (E > 0 there).
    const auto W1 = [&](const SymmetricTensor<2, dim> &C) {
      const double k1 = 4.070, k2 = 166.5;
      const double E = fibre_invariants(C, a1)[2];
      return k1 / (2. * k2) * (std::exp(k2 * E * E) - 1.);
    };
    SymmetricTensor<2, dim> expected;
    const double            h = 1e-7;
    const auto              C = C_of(t);
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        {
          SymmetricTensor<2, dim> Cp = C, Cm = C;
          Cp[i][j] += h;
          Cm[i][j] -= h;
          expected[i][j] = (i == j ? 2. : 1.) * (W1(Cp) - W1(Cm)) / (2. * h);
        }
    // FD accuracy ~1e-8 relative; the remaining continuous part of S changes
    // by ~|dS/dt| 2 eps ~ 1e-9 MPa, far below the jump (~1e-2 MPa).
    EXPECT_LT((jump - expected).norm(), 1e-5 * expected.norm());
    std::cout << "[ measured ] published switch: |jump of S| " << jump.norm()
              << " MPa at bar-I1 - 3 = " << inv[0] - 3. << " (|S| "
              << law->second_piola_kirchhoff(C, f).norm() << " MPa)"
              << std::endl;
  }

  // "fibre strain" criterion: S continuous where E crosses 0.
  {
    const auto   law = make_law("GOH healthy wall",
                              {{"Fibre tension criterion", "fibre strain"}});
    const double t =
      bisect([&](double t) { return fibre_invariants(C_of(t), a1)[2]; },
             0.,
             0.3);
    const SymmetricTensor<2, dim> S_plus =
      law->second_piola_kirchhoff(C_of(t + eps), f);
    const SymmetricTensor<2, dim> S_minus =
      law->second_piola_kirchhoff(C_of(t - eps), f);
    // Continuous: the change over 2e-10 in t is |dS/dt| 2e-10 <~ 1e-9 |S|.
    EXPECT_LT((S_plus - S_minus).norm(), 1e-8 * S_plus.norm());
    // Between E = 0 and bar-I4 = 1 the two criteria differ: the fibre term is
    // on with "fibre strain" and off with the published criterion.
    const double t_I4 =
      bisect([&](double t) { return fibre_invariants(C_of(t), a1)[1] - 1.; },
             0.,
             0.3);
    ASSERT_LT(t, t_I4);
    const auto C_between   = C_of(0.5 * (t + t_I4));
    const auto published   = make_law("GOH healthy wall");
    const auto matrix_only = make_law("GOH healthy wall", {{"k1", "0"}});
    const auto S_matrix    = matrix_only->second_piola_kirchhoff(C_between, f);
    // Published: exactly the matrix (same operations, fibres skipped).
    EXPECT_LT(
      (published->second_piola_kirchhoff(C_between, f) - S_matrix).norm(),
      1e-14 * S_matrix.norm());
    // Strain criterion: a fibre stress of order k1 E ~ 4 MPa x 1e-3 on top.
    EXPECT_GT((law->second_piola_kirchhoff(C_between, f) - S_matrix).norm(),
              1e-4);
  }
}
