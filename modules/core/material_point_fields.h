#pragma once

#include <deal.II/base/tensor.h>

#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Material fields at one quadrature point, computed once at set-up from
   * geometry or read from a file (METHOD section 3). Laws read what they
   * need and ignore the rest. Directions are unit vectors in the stress-free
   * reference configuration of the body.
   */
  template <int dim>
  struct MaterialPointFields
  {
    /** Fibre directions a_0 (E17); empty for isotropic laws. */
    std::vector<Tensor<1, dim>> fibre_directions;

    /** Local vessel diameter d in mm (E19). */
    double vessel_diameter = 0.;

    /** Blend weight lambda(d) in [0,1] between healthy and aneurysmatic wall
     * (E19). */
    double blend_weight = 0.;

    /** Relative depth in the ILT: 0 luminal, 0.5 medial, 1 abluminal (E20). */
    double ilt_relative_depth = 0.;

    /** Hounsfield value h (E21), HU. */
    double hounsfield = 0.;
  };
} // namespace evar
