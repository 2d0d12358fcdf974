// How the vessel laws depend on their material point fields: the blend
// weight lambda(d) (E19), the ILT stiffness through the thickness (E20) and
// the Hounsfield ramp of the calcification (E21) — values at the thresholds,
// continuity, continuity of the first derivative where METHOD's form has it,
// and that the laws use these functions as specified.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <materials/cosine_ramp.h>
#include <materials/ilt_stiffness.h>
#include <modules/core/material_law.h>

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

  // Jump of f and of its one-sided difference quotients at x0: returns
  // {|f(x0+e) - f(x0-e)|, |D+ - D-|} with D+- = +-(f(x0 +- h) - f(x0))/h.
  std::pair<double, double>
  jumps(const std::function<double(double)> &f,
        const double                         x0,
        const double                         e,
        const double                         h)
  {
    const double d_plus  = (f(x0 + h) - f(x0)) / h;
    const double d_minus = (f(x0) - f(x0 - h)) / h;
    return {std::abs(f(x0 + e) - f(x0 - e)), std::abs(d_plus - d_minus)};
  }

  SymmetricTensor<2, dim>
  some_C()
  {
    Tensor<2, dim> F;
    F[0][0] = 1.1;
    F[0][1] = 0.05;
    F[1][1] = 0.95;
    F[1][2] = -0.03;
    F[2][0] = 0.02;
    F[2][2] = 1.02;
    return symmetrize(transpose(F) * F);
  }

  MaterialPointFields<dim>
  some_fields()
  {
    MaterialPointFields<dim> f;
    const double             g = 0.8;
    f.fibre_directions = {Tensor<1, dim>({std::cos(g), std::sin(g), 0.}),
                          Tensor<1, dim>({std::cos(g), -std::sin(g), 0.})};
    return f;
  }
} // namespace

TEST(BlendWeight, ValuesAtThresholdsAndMidpoint)
{
  const double d_AA = 22.5; // d0 = 27, d1 = 33.75
  // Exact by construction (the branches return 0 and 1; cos(pi/2) rounding).
  EXPECT_EQ(diameter_blend_weight(20., d_AA), 0.);
  EXPECT_EQ(diameter_blend_weight(27., d_AA), 0.);
  EXPECT_EQ(diameter_blend_weight(33.75, d_AA), 1.);
  EXPECT_EQ(diameter_blend_weight(50., d_AA), 1.);
  EXPECT_NEAR(diameter_blend_weight(0.5 * (27. + 33.75), d_AA), 0.5, 1e-15);
  // (1 - cos(pi/4))/2 a quarter of the way.
  EXPECT_NEAR(diameter_blend_weight(27. + 0.25 * 6.75, d_AA),
              (1. - std::sqrt(0.5)) / 2.,
              1e-15);
  EXPECT_THROW(diameter_blend_weight(30., 0.), ExceptionBase);
}

TEST(BlendWeight, ContinuousWithContinuousDerivativeAtThresholds)
{
  const double d_AA = 22.5;
  const auto   l    = [&](double d) { return diameter_blend_weight(d, d_AA); };
  const double slope =
    numbers::PI / (2. * 0.3 * d_AA); // largest slope, at the midpoint
  for (const double d : {1.2 * d_AA, 1.5 * d_AA})
    {
      const auto [jump, kink] = jumps(l, d, 1e-9, 1e-6);
      // Continuous: the change over 2e-9 must be below slope * 2e-9.
      EXPECT_LT(jump, 2e-9 * slope);
      // C1: near a threshold lambda ~ (pi (d - d0)/(d1 - d0))^2/4, so the
      // one-sided quotients differ by ~ slope^2 h ~ 5e-8; a kink as in a
      // linear ramp would make them differ by ~ slope ~ 0.23.
      EXPECT_LT(kink, 1e-4 * slope);
      EXPECT_NEAR(cosine_ramp_derivative(d, 1.2 * d_AA, 1.5 * d_AA), 0., 1e-15);
    }
  // Derivative of the ramp = its difference quotient inside (the helper used
  // by the checks above is itself right).
  const double d = 30.;
  EXPECT_NEAR(cosine_ramp_derivative(d, 27., 33.75),
              (l(d + 1e-6) - l(d - 1e-6)) / 2e-6,
              1e-8);
}

TEST(BlendedWall, IsTheWeightedSumOfHealthyAndAneurysmaticLaws)
{
  const auto blended = make_law("blended wall");
  const auto goh     = make_law("GOH healthy wall");
  const auto rv      = make_law("Raghavan-Vorp AAA wall");
  auto       f       = some_fields();
  const auto C       = some_C();
  for (const double l : {0., 0.3, 0.5, 1.})
    {
      f.blend_weight = l;
      SymmetricTensor<2, dim> S, S_goh, S_rv;
      SymmetricTensor<4, dim> CC, CC_goh, CC_rv;
      blended->stress_and_tangent(C, f, S, CC);
      goh->stress_and_tangent(C, f, S_goh, CC_goh);
      rv->stress_and_tangent(C, f, S_rv, CC_rv);
      const SymmetricTensor<2, dim> S_ref  = (1. - l) * S_goh + l * S_rv;
      const SymmetricTensor<4, dim> CC_ref = (1. - l) * CC_goh + l * CC_rv;
      // Same operations up to one multiply-add: rounding only.
      EXPECT_LT((S - S_ref).norm(), 1e-14 * S_ref.norm()) << "lambda = " << l;
      EXPECT_LT((CC - CC_ref).norm(), 1e-14 * CC_ref.norm())
        << "lambda = " << l;
      EXPECT_NEAR(blended->strain_energy(C, f),
                  (1. - l) * goh->strain_energy(C, f) +
                    l * rv->strain_energy(C, f),
                  1e-14 * rv->strain_energy(C, f));
    }
  f.blend_weight = 1.2;
  EXPECT_THROW(blended->second_piola_kirchhoff(C, f), ExceptionBase);
}

TEST(ILTStiffness, InterpolatesLuminalMedialAbluminal)
{
  const double lum = 2.62e-3, med = 1.98e-3, abl = 1.73e-3;
  // Nodes of the interpolation, exact up to one rounding.
  EXPECT_NEAR(ilt_stiffness(0., lum, med, abl), lum, 1e-18);
  EXPECT_NEAR(ilt_stiffness(0.5, lum, med, abl), med, 1e-18);
  EXPECT_NEAR(ilt_stiffness(1., lum, med, abl), abl, 1e-18);
  EXPECT_NEAR(ilt_stiffness(0.25, lum, med, abl), 0.5 * (lum + med), 1e-18);
  EXPECT_NEAR(ilt_stiffness(0.75, lum, med, abl), 0.5 * (med + abl), 1e-18);
  EXPECT_THROW(ilt_stiffness(1.01, lum, med, abl), ExceptionBase);
  EXPECT_THROW(ilt_stiffness(-0.01, lum, med, abl), ExceptionBase);
}

TEST(ILTStiffness, ContinuousAndPiecewiseLinearAcrossTheMedialNode)
{
  const double lum = 2.62e-3, med = 1.98e-3, abl = 1.73e-3;
  const auto   c = [&](double x) { return ilt_stiffness(x, lum, med, abl); };
  const auto [jump, kink] = jumps(c, 0.5, 1e-9, 1e-6);
  // Continuous: change over 2e-9 below the largest slope 2 |med - lum| times
  // 2e-9.
  EXPECT_LT(jump, 2e-9 * 2. * std::abs(med - lum));
  // METHOD (E20) prescribes a piecewise-linear profile, so the slope jumps at
  // the medial node by exactly 2 (abl - med) - 2 (med - lum) (not C1 there,
  // by specification); the one-sided quotients are exact for linear pieces
  // up to rounding eps c / h ~ 1e-13.
  EXPECT_NEAR(kink, std::abs(2. * (abl - med) - 2. * (med - lum)), 1e-9);
  // Through the law: the small-strain shear modulus is 8 c_ILT(depth) and the
  // stress is continuous in depth.
  const auto ilt       = make_law("Gasser ILT");
  auto       f         = some_fields();
  const auto C         = some_C();
  f.ilt_relative_depth = 0.5 - 1e-9;
  const auto S_minus   = ilt->second_piola_kirchhoff(C, f);
  f.ilt_relative_depth = 0.5 + 1e-9;
  const auto S_plus    = ilt->second_piola_kirchhoff(C, f);
  // The isochoric stress is proportional to c (changes by ~1e-9 relative),
  // the volumetric part does not depend on depth.
  EXPECT_LT((S_plus - S_minus).norm(), 1e-8 * S_plus.norm());
  for (const double depth : {0., 0.5, 1.})
    {
      f.ilt_relative_depth = depth;
      EXPECT_NEAR(ilt->reference_shear_modulus(f), 8. * c(depth), 1e-18);
    }
}

TEST(CalcificationRamp, ValuesAndC1ContinuityInHounsfield)
{
  // h0 = 130, h1 = 400 HU, c_hat = 8.929 MPa (defaults); the calcification
  // adds 2 c_calc(h) to the base law's shear modulus.
  const auto calc   = make_law("calcified Gasser ILT");
  const auto ilt    = make_law("Gasser ILT");
  auto       f      = some_fields();
  const auto C      = some_C();
  const auto c_calc = [&](double h) {
    f.hounsfield = h;
    return 0.5 *
           (calc->reference_shear_modulus(f) - ilt->reference_shear_modulus(f));
  };
  EXPECT_NEAR(c_calc(100.), 0., 1e-15);
  EXPECT_NEAR(c_calc(130.), 0., 1e-15);
  EXPECT_NEAR(c_calc(265.), 0.5 * 8.929, 1e-14);
  EXPECT_NEAR(c_calc(400.), 8.929, 1e-14);
  EXPECT_NEAR(c_calc(1000.), 8.929, 1e-14);
  const double slope =
    numbers::PI / 2. * 8.929 / 270.; // largest, mid-ramp, MPa/HU
  for (const double h : {130., 400.})
    {
      const auto [jump, kink] = jumps(c_calc, h, 1e-9, 1e-5);
      EXPECT_LT(jump, 2e-9 * slope * 1.01 + 1e-15);
      // Near a threshold c_calc ~ c_hat (pi (h - h0)/(h1 - h0))^2/4: the
      // quotients differ by ~ (pi/270)^2 c_hat h ~ 1e-8 MPa/HU, a kink would
      // give ~ slope ~ 0.05 MPa/HU.
      EXPECT_LT(kink, 1e-4 * slope);
    }
  // The stress, component by component, is C1 in h as well.
  const auto S_component = [&](double h) {
    f.hounsfield = h;
    return calc->second_piola_kirchhoff(C, f)[0][0];
  };
  // Scale: the largest rate dS_00/dh, mid-ramp (h = 265 HU).
  const double S_slope =
    std::abs(S_component(265. + 1e-3) - S_component(265. - 1e-3)) / 2e-3;
  ASSERT_GT(S_slope, 0.) << "test set-up: the stress must depend on h";
  for (const double h : {130., 400.})
    {
      const auto [jump, kink] = jumps(S_component, h, 1e-9, 1e-5);
      // Continuous: change over 2e-9 HU below the largest rate times 2e-9
      // (plus rounding eps |S| ~ 1e-15 MPa).
      EXPECT_LT(jump, 2e-9 * S_slope + 1e-14);
      // C1: quotients differ by ~ (pi/270)^2 h S_slope ~ 1e-9 S_slope; a kink
      // would give ~ S_slope. Rounding eps |S|/h ~ 1e-11 MPa/HU.
      EXPECT_LT(kink, 1e-4 * S_slope);
      std::cout << "[ measured ] S_00(h) at " << h << " HU: jump " << jump
                << " MPa, derivative jump " << kink << " MPa/HU (largest rate "
                << S_slope << " MPa/HU)" << std::endl;
    }
  // No calcification below h0: exactly the base law.
  f.hounsfield = 50.;
  EXPECT_EQ((calc->second_piola_kirchhoff(C, f) -
             ilt->second_piola_kirchhoff(C, f))
              .norm(),
            0.);
}

TEST(CalcifiedWall, AddsToTheBlendedWall)
{
  const auto calc    = make_law("calcified blended wall");
  const auto blended = make_law("blended wall");
  auto       f       = some_fields();
  f.blend_weight     = 0.4;
  f.hounsfield       = 1000.;
  const auto C       = some_C();
  // Fully calcified: S - S_wall = 2 c_hat dbar-I1/dC + S_vol(K_hat), here
  // checked through the shear modulus and a nonzero stress difference.
  EXPECT_NEAR(calc->reference_shear_modulus(f) -
                blended->reference_shear_modulus(f),
              2. * 8.929,
              1e-13);
  EXPECT_NEAR(calc->reference_bulk_modulus(f) -
                blended->reference_bulk_modulus(f),
              886.9,
              1e-11);
  EXPECT_GT((calc->second_piola_kirchhoff(C, f) -
             blended->second_piola_kirchhoff(C, f))
              .norm(),
            1.);
}

TEST(ParameterValidation, RejectsNonPhysicalValuesWithAMessage)
{
  EXPECT_THROW(make_law("calcified Gasser ILT", {{"h0", "500"}, {"h1", "400"}}),
               ExceptionBase);
  EXPECT_THROW(make_law("GOH healthy wall", {{"c", "0"}}), ExceptionBase);
  EXPECT_THROW(make_law("GOH healthy wall", {{"k2", "0"}}), ExceptionBase);
  EXPECT_THROW(make_law("Raghavan-Vorp AAA wall", {{"a", "0"}}), ExceptionBase);
  EXPECT_THROW(make_law("Gasser ILT", {{"c medial", "0"}}), ExceptionBase);
  EXPECT_THROW(make_law("Gasser ILT", {{"Bulk modulus", "0"}}), ExceptionBase);
  EXPECT_THROW(make_law("blended wall", {{"Healthy wall law", "no such law"}}),
               ExceptionBase);
  EXPECT_THROW(make_law("blended wall", {{"Healthy wall law", "blended wall"}}),
               ExceptionBase);
  // GOH without fibre directions at the point.
  const auto goh = make_law("GOH healthy wall");
  EXPECT_THROW(goh->second_piola_kirchhoff(some_C(),
                                           MaterialPointFields<dim>()),
               ExceptionBase);
  try
    {
      make_law("GOH healthy wall", {{"k2", "0"}});
    }
  catch (const ExceptionBase &e)
    {
      EXPECT_NE(std::string(e.what()).find("'k2' must be greater than zero"),
                std::string::npos);
    }
}

TEST(ParameterValidation, GOHOverflowIsAClearError)
{
  // Fibre stretch 2.5: k2 E^2 ~ 166.5 x 2.3^2 > 700, exp would overflow.
  const auto               goh = make_law("GOH healthy wall");
  MaterialPointFields<dim> f;
  f.fibre_directions        = {Tensor<1, dim>({1., 0., 0.}),
                               Tensor<1, dim>({0., 1., 0.})};
  SymmetricTensor<2, dim> C = unit_symmetric_tensor<dim>();
  C[0][0]                   = 6.25;
  C[1][1] = C[2][2] = 0.4;
  EXPECT_THROW(goh->second_piola_kirchhoff(C, f), ExceptionBase);
}
