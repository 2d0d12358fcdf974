#include <deal.II/base/utilities.h>

#include <modules/core/boundary_load.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>

namespace evar
{
  template <int dim>
  void
  assemble_follower_pressure(const FEFaceValues<dim> &fv,
                             const Vector<double>    &u,
                             const double             p,
                             FullMatrix<double>      *K,
                             Vector<double>          &R)
  {
    const FiniteElement<dim>   &fe = fv.get_fe();
    const unsigned int          n  = fe.dofs_per_cell;
    std::vector<Tensor<1, dim>> g(n);
    for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
      {
        Tensor<2, dim> F;
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int c = fe.system_to_component_index(i).first;
            F[c] += u[i] * fv.shape_grad_component(i, q, c);
          }
        for (unsigned int d = 0; d < dim; ++d)
          F[d][d] += 1.;
        const double         J     = determinant(F);
        const Tensor<2, dim> F_inv = invert(F);
        const Tensor<1, dim> n_a   = J * transpose(F_inv) * fv.normal_vector(q);
        const double         dA    = fv.JxW(q);
        for (unsigned int i = 0; i < n; ++i)
          g[i] =
            fv.shape_grad_component(i,
                                    q,
                                    fe.system_to_component_index(i).first) *
            F_inv;

        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int a  = fe.system_to_component_index(i).first;
            const double       Ni = fv.shape_value_component(i, q, a);
            if (Ni == 0.)
              continue;
            R[i] += p * Ni * n_a[a] * dA;
            if (K == nullptr)
              continue;
            for (unsigned int j = 0; j < n; ++j)
              {
                const unsigned int b = fe.system_to_component_index(j).first;
                // e_a . [tr(l) I - l^T] n_a with l = e_b (x) g_j.
                (*K)(i, j) +=
                  p * Ni * (g[j][b] * n_a[a] - g[j][a] * n_a[b]) * dA;
              }
          }
      }
  }

  template <int dim>
  void
  assemble_robin_spring(const FEFaceValues<dim> &fv,
                        const Vector<double>    &u,
                        const double             k,
                        FullMatrix<double>      *K,
                        Vector<double>          &R)
  {
    const FiniteElement<dim> &fe = fv.get_fe();
    const unsigned int        n  = fe.dofs_per_cell;
    for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
      {
        Tensor<1, dim> uq;
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int c = fe.system_to_component_index(i).first;
            uq[c] += u[i] * fv.shape_value_component(i, q, c);
          }
        const double dA = fv.JxW(q);
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int a  = fe.system_to_component_index(i).first;
            const double       Ni = fv.shape_value_component(i, q, a);
            R[i] += k * uq[a] * Ni * dA;
            if (K == nullptr)
              continue;
            for (unsigned int j = 0; j < n; ++j)
              if (fe.system_to_component_index(j).first == a)
                (*K)(i, j) += k * Ni * fv.shape_value_component(j, q, a) * dA;
          }
      }
  }

  template <int dim>
  void
  assemble_dead_traction(const FEFaceValues<dim> &fv,
                         const Tensor<1, dim>    &t0,
                         Vector<double>          &R)
  {
    const FiniteElement<dim> &fe = fv.get_fe();
    for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
      for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
        {
          const unsigned int a = fe.system_to_component_index(i).first;
          R[i] -= t0[a] * fv.shape_value_component(i, q, a) * fv.JxW(q);
        }
  }

  void
  BoundaryLoad::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Type",
      "follower pressure",
      Patterns::Selection("follower pressure|robin spring|traction"),
      "Kind of load. 'follower pressure': t = -p n on the current "
      "surface, METHOD (E1). 'robin spring': P N = -k u per reference "
      "area, METHOD (E2). 'traction': dead load Value * Direction per "
      "reference area (verification cases).");
    prm.declare_entry("Direction",
                      "0, 0, 1",
                      Patterns::List(Patterns::Double(), 3, 3),
                      "Direction of a 'traction' load (normalised on input).");
    prm.declare_entry(
      "Boundary ids",
      "",
      Patterns::Anything(),
      "Surfaces the load acts on: boundary ids (0..254) or surface names, comma "
      "separated (e.g. 'vessel lumen', 'graft luminal').");
    prm.declare_entry(
      "Value",
      "0",
      Patterns::Anything(),
      "Magnitude as a function of the pseudo-time t (muparser expression, "
      "e.g. '80*t' or 'if(t<3, 80, 130)'). Pressure in the unit given by "
      "'Unit'; spring stiffness in MPa/mm (or the 'Unit').");
    prm.declare_entry(
      "Unit",
      "MPa",
      Patterns::Selection("MPa|kPa|mmHg|MPa/mm|kPa/mm"),
      "Unit of 'Value'; converted to MPa (pressure) or MPa/mm (stiffness) "
      "on input. 1 mmHg = 1.33322e-4 MPa.");
  }

  void
  BoundaryLoad::parse_parameters(ParameterHandler  &prm,
                                 const std::string &load_name)
  {
    name                = load_name;
    const std::string t = prm.get("Type");
    type                = (t == "follower pressure") ? Type::follower_pressure :
                          (t == "robin spring")      ? Type::robin_spring :
                                                       Type::traction;
    const auto dir      = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Direction")));
    for (unsigned int d = 0; d < 3; ++d)
      direction[d] = dir[d];
    AssertThrow(direction.norm() > 0.,
                ExcMessage("Load '" + load_name + "': 'Direction' is zero."));
    direction /= direction.norm();
    boundary_ids.clear();
    for (const auto id : parse_surfaces(prm.get("Boundary ids"),
                                        "Load " + name + "/Boundary ids"))
      boundary_ids.insert(id);
    AssertThrow(
      !boundary_ids.empty(),
      ExcMessage("Load '" + name +
                 "': 'Boundary ids' is empty; name at least one boundary id."));
    const std::string unit = prm.get("Unit");
    if (type != Type::robin_spring)
      {
        AssertThrow(
          unit == "MPa" || unit == "kPa" || unit == "mmHg",
          ExcMessage(
            "Load '" + name +
            "': a pressure or traction needs Unit MPa, kPa or mmHg, not " +
            unit + "."));
      }
    else
      {
        AssertThrow(unit == "MPa/mm" || unit == "kPa/mm",
                    ExcMessage("Load '" + name +
                               "': a spring needs Unit MPa/mm or kPa/mm, not " +
                               unit + "."));
      }
    unit_factor = (unit == "kPa" || unit == "kPa/mm") ?
                    1e-3 :
                    (unit == "mmHg" ? 1.33322e-4 : 1.);
    expression  = prm.get("Value");
    function    = make_time_function(expression, "Load " + name + "/Value");
  }

  double
  BoundaryLoad::value(const double t) const
  {
    return unit_factor * function->value(Point<1>(t));
  }

  template void
  assemble_follower_pressure(const FEFaceValues<3> &,
                             const Vector<double> &,
                             const double,
                             FullMatrix<double> *,
                             Vector<double> &);
  template void
  assemble_dead_traction(const FEFaceValues<3> &,
                         const Tensor<1, 3> &,
                         Vector<double> &);
  template void
  assemble_robin_spring(const FEFaceValues<3> &,
                        const Vector<double> &,
                        const double,
                        FullMatrix<double> *,
                        Vector<double> &);
} // namespace evar
