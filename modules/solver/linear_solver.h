#pragma once

#include <deal.II/base/parameter_handler.h>

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Epetra_MultiVector.h>

#include <memory>
#include <string>

namespace evar
{
  using namespace dealii;

  template <int dim>
  class SolidSystem;

  /** What one linear solve did. */
  struct LinearSolveInfo
  {
    unsigned int iterations    = 0;
    double       setup_seconds = 0., solve_seconds = 0.;
  };

  /**
   * Linear solver of the Newton steps, chosen in subsection "Linear solver":
   * - "AMG-GMRES": GMRES preconditioned by Trilinos ML smoothed aggregation
   *   with the six rigid-body modes of the current configuration as near
   *   null space (translations and infinitesimal rotations about the
   *   model's centre; deal.II 9.4 has no helper for the rotations);
   * - "direct": MUMPS through Amesos (parallel direct factorisation).
   */
  class LinearSolver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm);

    /** Solve K du = rhs; throws SolverControl::NoConvergence on failure. */
    LinearSolveInfo
    solve(const SolidSystem<3>                 &system,
          const TrilinosWrappers::SparseMatrix &matrix,
          TrilinosWrappers::MPI::Vector        &du,
          const TrilinosWrappers::MPI::Vector  &rhs);

    std::string type = "AMG-GMRES";

  private:
    double       relative_tolerance    = 1e-10;
    unsigned int max_iterations        = 1000;
    unsigned int restart               = 200;
    double       aggregation_threshold = 1e-4;
    unsigned int smoother_sweeps       = 2;
    bool         use_rigid_body_modes  = true;
    int          work_space_margin     = 100;
  };

  /**
   * The six rigid-body modes (3 translations, 3 rotations about the centre
   * of the model's bounding box) at the current positions of the owned dofs,
   * laid out on the row map of @p matrix.
   */
  std::unique_ptr<Epetra_MultiVector>
  rigid_body_modes(const SolidSystem<3>                 &system,
                   const TrilinosWrappers::SparseMatrix &matrix);
} // namespace evar
