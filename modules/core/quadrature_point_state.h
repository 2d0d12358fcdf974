#pragma once

#include <deal.II/base/tensor.h>

#include <modules/core/material_point_fields.h>

namespace evar
{
  using namespace dealii;

  /**
   * State stored per quadrature point in a CellDataStorage: the prestress
   * deformation gradient of MULF (METHOD 4.1) and the material fields.
   * The total deformation gradient is F = (I + Grad u) F_p, with Grad taken
   * with respect to the current reference configuration X_ref.
   */
  template <int dim>
  struct QuadraturePointState
  {
    /** Prestress deformation gradient F_p; identity where unused. */
    Tensor<2, dim> prestress_deformation_gradient =
      unit_symmetric_tensor<dim>();

    /** Material fields (fibres, blend weight, ILT depth, Hounsfield). */
    MaterialPointFields<dim> fields;
  };
} // namespace evar
