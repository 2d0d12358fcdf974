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
// the same for the Fad numbers with derivatives on the stack, SLFad (a
// runtime number of at most N: the kernels' ADNumber) and SFad (exactly N:
// the contact pair integrals, contact/contact_kernel.h), so that
// Tensor<rank, dim, Number> works. Both are Sacado::Fad::Exp::GeneralFad of a
// storage template <typename T, int N>.
namespace dealii
{
  namespace internal
  {
    template <template <typename, int> class Storage, typename T, int N>
    using StackFad = Sacado::Fad::Exp::GeneralFad<Storage<T, N>>;

    template <template <typename, int> class Storage,
              typename T,
              int N,
              typename U>
    struct StackFadProduct
    {
      using type = StackFad<Storage, typename ProductType<T, U>::type, N>;
    };

#define EVAR_STACK_FAD_PRODUCT(Scalar)                                 \
  template <template <typename, int> class Storage, typename T, int N> \
  struct ProductTypeImpl<StackFad<Storage, T, N>, Scalar>              \
    : StackFadProduct<Storage, T, N, Scalar>                           \
  {};                                                                  \
  template <template <typename, int> class Storage, typename T, int N> \
  struct ProductTypeImpl<Scalar, StackFad<Storage, T, N>>              \
    : StackFadProduct<Storage, T, N, Scalar>                           \
  {};
    EVAR_STACK_FAD_PRODUCT(float)
    EVAR_STACK_FAD_PRODUCT(double)
    EVAR_STACK_FAD_PRODUCT(int)
#undef EVAR_STACK_FAD_PRODUCT

    template <template <typename, int> class Storage,
              typename T,
              typename U,
              int N>
    struct ProductTypeImpl<StackFad<Storage, T, N>, StackFad<Storage, U, N>>
      : StackFadProduct<Storage, T, N, U>
    {};
  } // namespace internal

  template <template <typename, int> class Storage, typename T, int N>
  struct EnableIfScalar<internal::StackFad<Storage, T, N>>
  {
    using type = internal::StackFad<Storage, T, N>;
  };
} // namespace dealii
