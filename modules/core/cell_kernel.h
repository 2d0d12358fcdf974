#pragma once

#include <deal.II/base/quadrature.h>
#include <deal.II/base/symmetric_tensor.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <modules/core/material_law.h>
#include <modules/core/plugin_state.h>
#include <modules/core/plugins.h>
#include <modules/core/quadrature_point_state.h>

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Everything an element kernel needs about one cell: the cell, its local
   * displacement coefficients, its quadrature-point states and the body's
   * constitutive law.
   */
  template <int dim>
  struct CellContext
  {
    typename DoFHandler<dim>::active_cell_iterator cell;
    const Vector<double>                          *local_displacement = nullptr;
    const std::vector<std::shared_ptr<const QuadraturePointState<dim>>>
                           *states = nullptr;
    const MaterialLaw<dim> *law    = nullptr;
    /** The same law in the AD number type (kernels whose tangent is AD). */
    const MaterialLaw<dim, ADNumber> *law_ad = nullptr;
  };

  /** Cauchy stress and kinematics at one quadrature point, for output. */
  template <int dim>
  struct PointResult
  {
    SymmetricTensor<2, dim> cauchy_stress;
    SymmetricTensor<2, dim>
           green_lagrange_strain; // of the total F, from the stress-free state
    double jacobian = 1.;
  };

  /**
   * An element technology (METHOD section 1 and 5: Q1/Qp displacement,
   * F-bar, EAS, solid-shell): residual and consistent tangent of the
   * internal virtual work of one cell,
   * \f$ R_i = \int_{\Omega_X} \tau : \nabla^s_x N_i \, J_p^{-1} dV_X \f$,
   * with the Kirchhoff stress tau of the total deformation gradient
   * F = (I + Grad u) F_p. Each body selects one kernel by name in the
   * parameter file; kernels register in CellKernelFactory. A kernel's
   * parameters live in a subsection named after the kernel inside the
   * body's subsection.
   */
  template <int dim>
  class CellKernel : public plugins::InterfaceBase, public RestorableState
  {
  public:
    virtual ~CellKernel() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "element technology";
    }

    /** Set up with the reference-configuration mapping, element and quadrature.
     */
    virtual void
    initialize(const Mapping<dim>       &mapping,
               const FiniteElement<dim> &fe,
               const Quadrature<dim>    &quadrature) = 0;

    /**
     * Residual (and tangent if @p cell_matrix is not null) of one cell.
     * Returns false if the element is inverted (det F <= 0 at any
     * quadrature point); the solver then cuts the step back.
     */
    virtual bool
    assemble(const CellContext<dim> &context,
             FullMatrix<double>     *cell_matrix,
             Vector<double>         &cell_residual) = 0;

    /** Stress and strain at each quadrature point of the cell, for output. */
    virtual void
    point_results(const CellContext<dim>        &context,
                  std::vector<PointResult<dim>> &results) = 0;

    /**
     * The incremental deformation gradient F_u with which the kernel
     * evaluates the law at each quadrature point (F = F_u F_p): what the
     * MULF fold (METHOD 4.1) multiplies into F_p, so that the fold leaves
     * the stress state as it is. Returns false if the kernel uses the plain
     * I + Grad u (the default; the system then computes it).
     */
    virtual bool
    incremental_deformation_gradients(const CellContext<dim>      &context,
                                      std::vector<Tensor<2, dim>> &F_u)
    {
      (void)context;
      (void)F_u;
      return false;
    }
  };

  /** The registry of element technologies (modules/core/plugins.h). */
  using CellKernelList = plugins::PluginList<CellKernel<3>>;

  /** Typed access to CellKernelList. */
  template <int dim>
  class CellKernelFactory
  {
    static_assert(dim == 3, "Element kernels are registered for dim = 3.");

  public:
    /**
     * A new kernel @p name with its parameters parsed from its subsection
     * (named after the kernel) in the current subsection of @p prm.
     */
    static std::unique_ptr<CellKernel<dim>>
    create(const std::string &name, ParameterHandler &prm);

    /** A new kernel @p name with default parameters. */
    static std::unique_ptr<CellKernel<dim>>
    create(const std::string &name);

    /** Declare, in the current subsection, one subsection per kernel with its
     * parameters. */
    static void
    declare_parameters(ParameterHandler &prm)
    {
      CellKernelList::declare_parameters_in_subsections(prm);
    }

    /** Sorted names joined by '|', for Patterns::Selection. */
    static std::string
    pattern_names()
    {
      return CellKernelList::pattern();
    }
  };

  /**
   * Output quantities at a point from the total deformation gradient F of
   * the kernel (Cauchy stress, Green-Lagrange strain, det F); zero stress
   * where det F <= 0.
   */
  template <int dim>
  PointResult<dim>
  point_result(const MaterialLaw<dim>         &law,
               const Tensor<2, dim>           &F,
               const MaterialPointFields<dim> &fields);

  /** Kinematics shared by kernels: F_u = I + Grad u from local coefficients. */
  template <int dim>
  Tensor<2, dim>
  displacement_gradient(const FEValues<dim>  &fe_values,
                        const Vector<double> &local_displacement,
                        const unsigned int    q);
} // namespace evar

/** Register the element kernel class template Kernel<dim> under @p name (bottom of its .cc). */
#define EVAR_REGISTER_CELL_KERNEL(Kernel, name, description) \
  EVAR_REGISTER_PLUGIN(::evar::CellKernelList,               \
                       ::evar::CellKernel<3>,                \
                       Kernel<3>,                            \
                       name,                                 \
                       description)
