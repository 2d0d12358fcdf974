#include <modules/core/cell_kernel.h>
#include <modules/core/tensor_utilities.h>

namespace evar
{
  template <int dim>
  std::unique_ptr<CellKernel<dim>>
  CellKernelFactory<dim>::create(const std::string &name, ParameterHandler &prm)
  {
    auto kernel = CellKernelList::create(name);
    prm.enter_subsection(name);
    kernel->parse_parameters(prm);
    prm.leave_subsection();
    return kernel;
  }

  template <int dim>
  std::unique_ptr<CellKernel<dim>>
  CellKernelFactory<dim>::create(const std::string &name)
  {
    ParameterHandler prm;
    prm.enter_subsection(name);
    CellKernelList::declare_parameters(name, prm);
    prm.leave_subsection();
    return create(name, prm);
  }

  template <int dim>
  Tensor<2, dim>
  displacement_gradient(const FEValues<dim>  &fe_values,
                        const Vector<double> &local_displacement,
                        const unsigned int    q)
  {
    Tensor<2, dim>            grad_u;
    const FiniteElement<dim> &fe = fe_values.get_fe();
    for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
      {
        const unsigned int c = fe.system_to_component_index(i).first;
        grad_u[c] +=
          local_displacement[i] * fe_values.shape_grad_component(i, q, c);
      }
    return grad_u;
  }

  template <int dim>
  PointResult<dim>
  point_result(const MaterialLaw<dim>         &law,
               const Tensor<2, dim>           &F,
               const MaterialPointFields<dim> &fields)
  {
    PointResult<dim>              r;
    const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
    r.jacobian                      = determinant(F);
    r.green_lagrange_strain         = 0.5 * (C - unit_symmetric_tensor<dim>());
    if (r.jacobian > 0.)
      r.cauchy_stress =
        push_forward(law.second_piola_kirchhoff(C, fields), F) / r.jacobian;
    return r;
  }

  template class CellKernelFactory<3>;
  template PointResult<3>
  point_result(const MaterialLaw<3> &,
               const Tensor<2, 3> &,
               const MaterialPointFields<3> &);
  template Tensor<2, 3>
  displacement_gradient(const FEValues<3> &,
                        const Vector<double> &,
                        const unsigned int);
} // namespace evar
