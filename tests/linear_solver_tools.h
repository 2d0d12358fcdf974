#pragma once
// A LinearSolver configured from the entries of a 'Linear solver' subsection,
// for the tests of the linear solver itself.
#include <deal.II/base/parameter_handler.h>

#include <modules/solver/linear_solver.h>

#include <string>

namespace evar::test_tools
{
  /** The solver of "subsection Linear solver\n" + @p settings + "end". */
  inline LinearSolver
  linear_solver(const std::string &settings)
  {
    dealii::ParameterHandler prm;
    LinearSolver::declare_parameters(prm);
    prm.parse_input_from_string("subsection Linear solver\n" + settings +
                                "\nend\n");
    LinearSolver s;
    s.parse_parameters(prm);
    return s;
  }
} // namespace evar::test_tools
