#pragma once

// The forward automatic-differentiation number of the cell kernels and the
// material laws: Sacado's SLFad, derivatives in a fixed-size array on the
// stack. DFad (the derivative array on the heap) spent about a quarter of an
// assembly in malloc and free (perf on prm/evar_demo.prm).
#include <deal.II/base/template_constraints.h>

#include <deal.II/differentiation/ad.h>

#include <Sacado.hpp>

#include <string>

namespace evar
{
  /**
   * The most derivatives one AD number of a cell carries: the 24
   * displacement dofs of a trilinear hexahedron and at most 9 enhanced
   * (EAS) modes. A kernel that would seed more throws (check_ad_size()):
   * SLFad does not check its size unless Trilinos is built with SACADO_DEBUG.
   */
  constexpr unsigned int max_ad_derivatives = 33;

  /** The automatic-differentiation number of the kernels and laws. */
  using ADNumber = Sacado::Fad::SLFad<double, max_ad_derivatives>;

  /** Throws unless n derivatives fit into an ADNumber. */
  inline void
  check_ad_size(const unsigned int n, const char *where)
  {
    AssertThrow(
      n <= max_ad_derivatives,
      dealii::ExcMessage(
        std::string(where) + ": " + std::to_string(n) +
        " AD derivatives, more than max_ad_derivatives = " +
        std::to_string(max_ad_derivatives) +
        " (modules/core/ad_number.h); a higher element degree needs a larger bound."));
  }
} // namespace evar

// deal.II 9.4 declares the product types and the scalar trait of its
// tensors for Sacado's DFad only (differentiation/ad/sacado_product_types.h);
// the same for SLFad, so that Tensor<rank, dim, ADNumber> works.
namespace dealii
{
  namespace internal
  {
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SLFad<T, N>, float>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<T, float>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<float, Sacado::Fad::SLFad<T, N>>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<float, T>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SLFad<T, N>, double>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<T, double>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<double, Sacado::Fad::SLFad<T, N>>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<double, T>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SLFad<T, N>, int>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<T, int>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<int, Sacado::Fad::SLFad<T, N>>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<int, T>::type, N>;
    };
    template <typename T, typename U, int N>
    struct ProductTypeImpl<Sacado::Fad::SLFad<T, N>, Sacado::Fad::SLFad<U, N>>
    {
      using type = Sacado::Fad::SLFad<typename ProductType<T, U>::type, N>;
    };
  } // namespace internal

  template <typename T, int N>
  struct EnableIfScalar<Sacado::Fad::SLFad<T, N>>
  {
    using type = Sacado::Fad::SLFad<T, N>;
  };
} // namespace dealii

namespace dealii
{
  // The same for SFad (derivatives of compile-time number: the contact pair
  // integrals, contact/contact_kernel.h).
  namespace internal
  {
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, float>
    {
      using type = Sacado::Fad::SFad<typename ProductType<T, float>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<float, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<typename ProductType<float, T>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, double>
    {
      using type = Sacado::Fad::SFad<typename ProductType<T, double>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<double, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<typename ProductType<double, T>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, int>
    {
      using type = Sacado::Fad::SFad<typename ProductType<T, int>::type, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<int, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<typename ProductType<int, T>::type, N>;
    };
    template <typename T, typename U, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, Sacado::Fad::SFad<U, N>>
    {
      using type = Sacado::Fad::SFad<typename ProductType<T, U>::type, N>;
    };
  } // namespace internal

  template <typename T, int N>
  struct EnableIfScalar<Sacado::Fad::SFad<T, N>>
  {
    using type = Sacado::Fad::SFad<T, N>;
  };
} // namespace dealii
