#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <set>
#include <string>

namespace evar
{
  using namespace dealii;

  /**
   * Follower pressure on a face, METHOD (E1): traction t = -p n in the current
   * configuration, i.e. per reference area t_0 = -p J F^{-T} N. Adds to the
   * residual R_i = \int p N_i e_a . n_a dA and to the (non-symmetric)
   * consistent tangent K_ij = \int p N_i e_a . [tr(l) I - l^T] n_a dA,
   * l = grad_x (N_j e_b), n_a = J F^{-T} N. Positive p pushes against the
   * outward normal of the body (inflates a tube loaded on its lumen).
   * @p fe_face_values must hold gradients, values, normals and JxW.
   */
  template <int dim>
  void
  assemble_follower_pressure(const FEFaceValues<dim> &fe_face_values,
                             const Vector<double>    &local_displacement,
                             const double             pressure,
                             FullMatrix<double>      *cell_matrix,
                             Vector<double>          &cell_residual);

  /**
   * Robin spring support, METHOD (E2): P N = -k u per reference area, k in
   * MPa/mm. The caller passes u plus the displacement MULF folded away, so
   * springs stay loaded through prestressing. Residual \int k u . N_i e_a dA,
   * tangent \int k N_i N_j delta_ab dA.
   */
  template <int dim>
  void
  assemble_robin_spring(const FEFaceValues<dim> &fe_face_values,
                        const Vector<double>    &local_displacement,
                        const double             stiffness,
                        FullMatrix<double>      *cell_matrix,
                        Vector<double>          &cell_residual);

  /**
   * Dead traction t_0 = value * direction per reference area (no tangent):
   * residual -\int t_0 . N_i e_a dA.
   */
  template <int dim>
  void
  assemble_dead_traction(const FEFaceValues<dim> &fe_face_values,
                         const Tensor<1, dim>    &traction,
                         Vector<double>          &cell_residual);

  /**
   * A load on a set of boundary ids with a magnitude given as a function of
   * the pseudo-time t (muparser expression). One subsection "Load <name>".
   */
  class BoundaryLoad
  {
  public:
    enum class Type
    {
      follower_pressure,
      robin_spring,
      traction
    };

    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm, const std::string &name);

    /** Magnitude at pseudo-time t: pressure in MPa or stiffness in MPa/mm. */
    double
    value(const double t) const;

    std::string            name;
    Type                   type = Type::follower_pressure;
    std::set<unsigned int> boundary_ids;
    std::string            expression;
    double                 unit_factor = 1.;
    /** Unit direction of a dead 'traction' load. */
    Tensor<1, 3> direction;

  private:
    std::shared_ptr<FunctionParser<1>> function;
  };
} // namespace evar
