// Every registered material law, at random deformations, with and without a
// prestress F_p, with random fibre/blend/depth/Hounsfield fields:
// S against Sacado's derivative of Psi, CC against Sacado's derivative of S,
// S(I) = 0, objectivity.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <modules/core/material_law.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>

using namespace dealii;
using namespace evar;

namespace
{
  constexpr int dim = 3;

  // Random F with det F in [0.7, 1.4]: random perturbation of I scaled to the
  // requested determinant.
  Tensor<2, dim>
  random_F(std::mt19937 &gen,
           const double  perturbation = 0.3,
           const double  det_min      = 0.7,
           const double  det_max      = 1.4)
  {
    std::uniform_real_distribution<double> u(-perturbation, perturbation),
      d(det_min, det_max);
    Tensor<2, dim> F;
    do
      {
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            F[i][j] = (i == j ? 1. : 0.) + u(gen);
      }
    while (determinant(F) < 0.2);
    return F * std::cbrt(d(gen) / determinant(F));
  }

  Tensor<1, dim>
  random_unit_vector(std::mt19937 &gen)
  {
    std::normal_distribution<double> n(0., 1.);
    Tensor<1, dim>                   v;
    do
      for (unsigned int i = 0; i < dim; ++i)
        v[i] = n(gen);
    while (v.norm() < 1e-3);
    return v / v.norm();
  }

  // Random rotation: axis-angle (Rodrigues).
  Tensor<2, dim>
  random_rotation(std::mt19937 &gen)
  {
    std::uniform_real_distribution<double> angle(-numbers::PI, numbers::PI);
    const Tensor<1, dim>                   k = random_unit_vector(gen);
    const double                           a = angle(gen);
    Tensor<2, dim>                         K;
    K[0][1] = -k[2];
    K[0][2] = k[1];
    K[1][0] = k[2];
    K[1][2] = -k[0];
    K[2][0] = -k[1];
    K[2][1] = k[0];
    return unit_symmetric_tensor<dim>() + std::sin(a) * K +
           (1. - std::cos(a)) * K * K;
  }

  // Random, non-trivial material point fields: two random unit fibre
  // directions, blend weight, ILT depth and Hounsfield value covering the
  // whole ramp of (E21) (below h0, inside, above h1 for the defaults 130/400).
  MaterialPointFields<dim>
  random_fields(std::mt19937 &gen)
  {
    std::uniform_real_distribution<double> unit(0., 1.), hu(0., 600.);
    MaterialPointFields<dim>               f;
    f.fibre_directions   = {random_unit_vector(gen), random_unit_vector(gen)};
    f.vessel_diameter    = 20. + 30. * unit(gen);
    f.blend_weight       = unit(gen);
    f.ilt_relative_depth = unit(gen);
    f.hounsfield         = hu(gen);
    return f;
  }

  // The tension-only switch of (E17) is at bar-I_i = 1 (published) or at
  // E_i = 0 ("fibre strain" option, default kappa = 0.16); AD and hand code
  // take the same branch, but a finite-precision sample right at the switch
  // would make the comparison meaningless. Reject samples within 1e-6 of it.
  bool
  near_fibre_switch(const SymmetricTensor<2, dim>  &C,
                    const MaterialPointFields<dim> &f)
  {
    const double Jm23  = std::pow(determinant(C), -1. / 3.);
    const double kappa = 0.16;
    for (const auto &a : f.fibre_directions)
      {
        const double I4 = Jm23 * (a * (C * a));
        const double E  = kappa * Jm23 * trace(C) + (1. - 3. * kappa) * I4 - 1.;
        if (std::abs(I4 - 1.) < 1e-6 || std::abs(E) < 1e-6)
          return true;
      }
    return false;
  }

  struct Laws
  {
    explicit Laws(const std::string                        &name,
                  const std::map<std::string, std::string> &overrides = {})
    {
      MaterialLawFactory<dim>::declare_parameters(prm);
      prm.enter_subsection(name);
      for (const auto &[key, value] : overrides)
        prm.set(key, value);
      prm.leave_subsection();
      law    = MaterialLawFactory<dim>::create(name, prm);
      law_ad = MaterialLawFactory<dim>::create_ad(name, prm);
    }
    ParameterHandler                            prm;
    std::unique_ptr<MaterialLaw<dim>>           law;
    std::unique_ptr<MaterialLaw<dim, ADNumber>> law_ad;
  };

  // Largest relative deviations of S from 2 dPsi/dC and of CC from 2 dS/dC
  // (Sacado, first derivatives with respect to the 6 components of C),
  // relative to |S| and |CC|.
  std::pair<double, double>
  deviation_from_ad(const Laws                     &laws,
                    const SymmetricTensor<2, dim>  &C,
                    const MaterialPointFields<dim> &fields)
  {
    SymmetricTensor<2, dim, ADNumber> C_ad;
    const unsigned int n = SymmetricTensor<2, dim>::n_independent_components;
    for (unsigned int k = 0; k < n; ++k)
      {
        const auto idx =
          SymmetricTensor<2, dim>::unrolled_to_component_indices(k);
        C_ad[idx] = ADNumber(n, k, C[idx]);
      }
    const ADNumber psi = laws.law_ad->strain_energy(C_ad, fields);
    const SymmetricTensor<2, dim, ADNumber> S_ad =
      laws.law_ad->second_piola_kirchhoff(C_ad, fields);

    SymmetricTensor<2, dim> S;
    SymmetricTensor<4, dim> CC;
    laws.law->stress_and_tangent(C, fields, S, CC);
    const double s_scale =
      std::max(S.norm(), 1e-12 * laws.law->reference_shear_modulus(fields));
    const double cc_scale = CC.norm();

    double s_err = 0., cc_err = 0.;
    for (unsigned int k = 0; k < n; ++k)
      {
        const auto idx =
          SymmetricTensor<2, dim>::unrolled_to_component_indices(k);
        // The stored off-diagonal component stands for (ij) and (ji): its
        // derivative is already 2 dPsi/dC_ij; a diagonal one needs the 2.
        const double factor = (idx[0] == idx[1]) ? 2. : 1.;
        s_err =
          std::max(s_err, std::abs(factor * psi.dx(k) - S[idx]) / s_scale);
        for (unsigned int m = 0; m < n; ++m)
          {
            const auto jdx =
              SymmetricTensor<2, dim>::unrolled_to_component_indices(m);
            const double f2 = (jdx[0] == jdx[1]) ? 2. : 1.;
            cc_err          = std::max(cc_err,
                              std::abs(f2 * S_ad[idx].dx(m) -
                                       CC[idx[0]][idx[1]][jdx[0]][jdx[1]]) /
                                cc_scale);
          }
      }
    // second_piola_kirchhoff() and material_tangent() must agree with
    // stress_and_tangent().
    const SymmetricTensor<2, dim> S_alone =
      laws.law->second_piola_kirchhoff(C, fields);
    const SymmetricTensor<4, dim> CC_alone =
      laws.law->material_tangent(C, fields);
    s_err  = std::max(s_err, (S_alone - S).norm() / s_scale);
    cc_err = std::max(cc_err, (CC_alone - CC).norm() / cc_scale);
    return {s_err, cc_err};
  }

  // Hand and AD code evaluate the same formulas in double precision in a
  // different order; rounding differences are ~1e-13 even where the fibre
  // exponential exp(k2 E^2) amplifies them, while a wrong or missing term is
  // an O(1) relative error. 1e-6 separates the two by orders of magnitude.
  constexpr double ad_tolerance = 1e-6;

  // Returns the number of sampled fibres with E_i > 0 but bar-I_i < 1 (where
  // the two GOH tension criteria differ).
  unsigned int
  check_against_ad(const std::string                        &name,
                   const bool                                with_prestress,
                   const std::map<std::string, std::string> &overrides = {})
  {
    const Laws   laws(name, overrides);
    std::mt19937 gen(with_prestress ? 4711 : 42);
    double       max_s = 0., max_cc = 0.;
    unsigned int sample = 0, fibres_in_tension = 0, fibres_in_compression = 0,
                 fibres_between = 0;
    while (sample < 20)
      {
        const MaterialPointFields<dim> fields = random_fields(gen);
        // F_p: a MULF prestretch of moderate size (det F_p in [0.9, 1.1]).
        const Tensor<2, dim> Fp =
          with_prestress ? random_F(gen, 0.15, 0.9, 1.1) :
                           Tensor<2, dim>(unit_symmetric_tensor<dim>());
        const Tensor<2, dim>          F = random_F(gen) * Fp;
        const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
        if (near_fibre_switch(C, fields))
          continue;
        const double Jm23 = std::pow(determinant(C), -1. / 3.);
        for (const auto &a : fields.fibre_directions)
          {
            const double I4 = Jm23 * (a * (C * a));
            (I4 > 1. ? fibres_in_tension : fibres_in_compression)++;
            if (I4 < 1. && 0.16 * Jm23 * trace(C) + 0.52 * I4 - 1. > 0.)
              ++fibres_between;
          }
        const auto [s_err, cc_err] = deviation_from_ad(laws, C, fields);
        EXPECT_LT(s_err, ad_tolerance)
          << name << " sample " << sample << ": S vs AD";
        EXPECT_LT(cc_err, ad_tolerance)
          << name << " sample " << sample << ": CC vs AD";
        max_s  = std::max(max_s, s_err);
        max_cc = std::max(max_cc, cc_err);
        ++sample;
      }
    // Both branches of the tension-only switch (E17) must have been sampled.
    EXPECT_GT(fibres_in_tension, 5u);
    EXPECT_GT(fibres_in_compression, 5u);
    std::cout << "[ measured ] " << name
              << (with_prestress ? " (F F_p)" : " (F)") << ": max rel. error S "
              << max_s << ", CC " << max_cc << "; fibres in tension "
              << fibres_in_tension << ", in compression "
              << fibres_in_compression << " (of which E > 0: " << fibres_between
              << ")" << std::endl;
    return fibres_between;
  }
} // namespace

class EveryMaterialLaw : public ::testing::TestWithParam<std::string>
{};

TEST_P(EveryMaterialLaw, StressAndTangentMatchAD)
{
  check_against_ad(GetParam(), false);
}

TEST_P(EveryMaterialLaw, StressAndTangentMatchADWithPrestress)
{
  check_against_ad(GetParam(), true);
}

// The non-default tension switch of the GOH law, directly and through the
// blended wall that uses it.
TEST(GOHFibreStrainCriterion, StressAndTangentMatchAD)
{
  const unsigned int n =
    check_against_ad("GOH healthy wall",
                     false,
                     {{"Fibre tension criterion", "fibre strain"}}) +
    check_against_ad("GOH healthy wall",
                     true,
                     {{"Fibre tension criterion", "fibre strain"}});
  // The samples must include fibres where this criterion differs from the
  // default.
  EXPECT_GT(n, 3u);
}

TEST_P(EveryMaterialLaw, StressFreeAtIdentity)
{
  const Laws   laws(GetParam());
  std::mt19937 gen(7);
  for (unsigned int sample = 0; sample < 20; ++sample)
    {
      const MaterialPointFields<dim> fields = random_fields(gen);
      const auto                     S =
        laws.law->second_piola_kirchhoff(unit_symmetric_tensor<dim>(), fields);
      // Every term vanishes exactly at C = I up to rounding of J^{-2/3} and
      // C^{-1} (~1e-16 relative to the moduli); 1e-12 leaves room for
      // summing a handful of terms.
      EXPECT_LT(S.norm(), 1e-12 * laws.law->reference_shear_modulus(fields))
        << GetParam() << " sample " << sample;
    }
}

TEST_P(EveryMaterialLaw, Objectivity)
{
  const Laws   laws(GetParam());
  std::mt19937 gen(2024);
  unsigned int sample  = 0;
  double       max_err = 0.;
  while (sample < 20)
    {
      const MaterialPointFields<dim> fields = random_fields(gen);
      const Tensor<2, dim>           F      = random_F(gen);
      const Tensor<2, dim>           QF     = random_rotation(gen) * F;
      const SymmetricTensor<2, dim>  C      = symmetrize(transpose(F) * F);
      const SymmetricTensor<2, dim>  C_rot  = symmetrize(transpose(QF) * QF);
      if (near_fibre_switch(C, fields) || near_fibre_switch(C_rot, fields))
        continue;
      const auto   S     = laws.law->second_piola_kirchhoff(C, fields);
      const auto   S_rot = laws.law->second_piola_kirchhoff(C_rot, fields);
      const double err   = (S_rot - S).norm() / S.norm();
      // C(QF) equals C(F) up to rounding (~1e-16); the fibre exponential
      // amplifies that by at most 2 k2 E^2 ~ 1e3, so 1e-10 is safe and any
      // dependence on the rotation itself would be O(1).
      EXPECT_LT(err, 1e-10) << GetParam() << " sample " << sample;
      max_err = std::max(max_err, err);
      ++sample;
    }
  std::cout << "[ measured ] " << GetParam()
            << ": max rel. change of S under F -> QF " << max_err << std::endl;
}

std::vector<std::string>
registered_laws()
{
  return MaterialLawFactory<dim>::names();
}

TEST(MaterialLawRegistry, HoldsEveryLawOfMethodSection3)
{
  // A law that silently fails to register would escape every test above.
  for (const std::string name : {"neo-Hooke",
                                 "GOH healthy wall",
                                 "Raghavan-Vorp AAA wall",
                                 "blended wall",
                                 "Gasser ILT",
                                 "calcified blended wall",
                                 "calcified Gasser ILT"})
    EXPECT_TRUE(MaterialLawList::has(name)) << name;
}

INSTANTIATE_TEST_SUITE_P(Registered,
                         EveryMaterialLaw,
                         ::testing::ValuesIn(registered_laws()),
                         [](const auto &info) {
                           std::string s = info.param;
                           for (auto &ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch)))
                               ch = '_';
                           return s;
                         });
