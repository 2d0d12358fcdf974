#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_Map.h>
#include <Teuchos_ParameterList.hpp>
#include <modules/core/solid_system.h>
#include <modules/solver/linear_solver.h>

namespace evar
{
  void
  LinearSolver::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    prm.declare_entry(
      "Type",
      "AMG-GMRES",
      Patterns::Selection("AMG-GMRES|direct"),
      "'AMG-GMRES': GMRES with Trilinos ML algebraic multigrid and the rigid-body "
      "modes as near null space (scalable). 'direct': MUMPS (Amesos), parallel "
      "direct factorisation (robust, memory grows fast with the mesh).");
    prm.declare_entry(
      "Relative tolerance",
      "1e-10",
      Patterns::Double(0., 1.),
      "GMRES stops when |r| <= tol |rhs|. Dimensionless. Range: (0, 1). Tight "
      "enough that Newton keeps its quadratic rate down to the nonlinear tolerance.");
    prm.declare_entry(
      "Tolerance control",
      "fixed",
      Patterns::Selection("fixed|Eisenstat-Walker"),
      "AMG-GMRES: 'fixed': every solve to 'Relative tolerance'. 'Eisenstat-Walker': "
      "inexact Newton, the tolerance of a solve follows the Newton residual's rate of "
      "decrease (Eisenstat and Walker 1996, choice 2, gamma 0.9, alpha 2), at most "
      "'Maximum forcing term', no tighter than half the Newton tolerance over the "
      "current residual nor than 'Relative tolerance': far fewer Krylov iterations "
      "in the first Newton iterations of a step, where the residual is far from "
      "converged, at the cost of a superlinear instead of quadratic Newton rate there.");
    prm.declare_entry(
      "Maximum forcing term",
      "0.1",
      Patterns::Double(0., 1.),
      "Tolerance control = Eisenstat-Walker: the loosest relative tolerance of a solve "
      "(that of the first Newton iteration of a step). Dimensionless. Range: (0, 1).");
    prm.declare_entry(
      "Maximum iterations",
      "1000",
      Patterns::Integer(1),
      "GMRES iteration limit; reaching it fails the Newton step (cutback). Range: >= 1.");
    prm.declare_entry("GMRES restart",
                      "200",
                      Patterns::Integer(1),
                      "Krylov vectors kept before restart. Range: >= 1.");
    prm.declare_entry("AMG aggregation threshold",
                      "1e-4",
                      Patterns::Double(0., 1.),
                      "ML aggregation drop tolerance. Range: [0, 1).");
    prm.declare_entry("AMG smoother sweeps",
                      "2",
                      Patterns::Integer(1),
                      "Chebyshev smoother sweeps. Range: >= 1.");
    prm.declare_entry(
      "Use rigid body modes",
      "true",
      Patterns::Bool(),
      "Pass the six rigid-body modes to ML as near null space (else the three "
      "translations only).");
    prm.declare_entry(
      "Direct solver work space margin",
      "100",
      Patterns::Integer(0, 10000),
      "MUMPS ICNTL(14): percent of work space added to MUMPS' own estimate (its "
      "default 20 runs out, INFOG(1) = -9, on the contact matrices of the EVAR cases). "
      "Type = direct only. Range: 0..10000.");
    prm.declare_entry(
      "Reuse direct solver analysis",
      "true",
      Patterns::Bool(),
      "Type = direct: keep MUMPS' analysis (fill-reducing ordering, symbolic "
      "factorisation) while the sparsity pattern stays (until a new contact pair "
      "or coupling changes it), and refactorise only numerically in each Newton "
      "iteration; a numerical factorisation that fails on the old analysis is "
      "repeated with a new one.");
    prm.leave_subsection();
  }

  void
  LinearSolver::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    type                  = prm.get("Type");
    configured_type       = type;
    relative_tolerance    = prm.get_double("Relative tolerance");
    tolerance_control     = prm.get("Tolerance control");
    max_forcing           = prm.get_double("Maximum forcing term");
    max_iterations        = prm.get_integer("Maximum iterations");
    restart               = prm.get_integer("GMRES restart");
    aggregation_threshold = prm.get_double("AMG aggregation threshold");
    smoother_sweeps       = prm.get_integer("AMG smoother sweeps");
    use_rigid_body_modes  = prm.get_bool("Use rigid body modes");
    work_space_margin     = prm.get_integer("Direct solver work space margin");
    reuse_analysis        = prm.get_bool("Reuse direct solver analysis");
    prm.leave_subsection();
  }

  std::unique_ptr<Epetra_MultiVector>
  rigid_body_modes(const SolidSystem<3>                 &system,
                   const TrilinosWrappers::SparseMatrix &matrix)
  {
    const Epetra_Map &map = matrix.trilinos_matrix().RowMap();
    auto modes            = std::make_unique<Epetra_MultiVector>(map, 6, true);

    // Centre of the bounding box of all current positions (rank independent).
    Point<3> lo, hi;
    for (unsigned int d = 0; d < 3; ++d)
      lo[d] = std::numeric_limits<double>::max(),
      hi[d] = -std::numeric_limits<double>::max();
    for (const auto &n : system.nodes)
      if (n.owned)
        {
          const Point<3> x = system.current_position(n);
          for (unsigned int d = 0; d < 3; ++d)
            lo[d] = std::min(lo[d], x[d]), hi[d] = std::max(hi[d], x[d]);
        }
    Point<3> centre;
    for (unsigned int d = 0; d < 3; ++d)
      centre[d] =
        0.5 * (dealii::Utilities::MPI::min(lo[d], system.mpi_communicator) +
               dealii::Utilities::MPI::max(hi[d], system.mpi_communicator));

    for (const auto &n : system.nodes)
      if (n.owned)
        {
          const Tensor<1, 3> r = system.current_position(n) - centre;
          for (unsigned int d = 0; d < 3; ++d)
            {
              const int lid = map.LID(
                static_cast<TrilinosWrappers::types::int_type>(n.dofs[d]));
              Assert(lid >= 0, ExcInternalError());
              (*modes)[d][lid] = 1.;
            }
          const int lx =
            map.LID(static_cast<TrilinosWrappers::types::int_type>(n.dofs[0]));
          const int ly =
            map.LID(static_cast<TrilinosWrappers::types::int_type>(n.dofs[1]));
          const int lz =
            map.LID(static_cast<TrilinosWrappers::types::int_type>(n.dofs[2]));
          // Rotation about x: (0, -z, y); about y: (z, 0, -x); about z: (-y, x,
          // 0).
          (*modes)[3][ly] = -r[2], (*modes)[3][lz] = r[1];
          (*modes)[4][lx] = r[2], (*modes)[4][lz] = -r[0];
          (*modes)[5][lx] = -r[1], (*modes)[5][ly] = r[0];
        }
    return modes;
  }

  LinearSolver::DirectState::~DirectState()
  {
    if (problem && placeholder)
      problem->SetOperator(placeholder.get());
    solver.reset();
  }

  void
  LinearSolver::select(const std::string &stage_type)
  {
    const std::string next =
      stage_type == "default" ? configured_type : stage_type;
    AssertThrow(next == "AMG-GMRES" || next == "direct",
                ExcMessage("Linear solver: no solver '" + stage_type + "'."));
    if (next != "direct")
      direct.reset();
    type = next;
  }

  double
  LinearSolver::forcing(const unsigned int it,
                        const double       residual,
                        const double       previous,
                        const double       target)
  {
    if (tolerance_control == "fixed" || type == "direct")
      return relative_tolerance;
    double eta = max_forcing;
    if (it > 0 && previous > 0.)
      {
        const double ratio     = residual / previous;
        eta                    = 0.9 * ratio * ratio;
        const double safeguard = 0.9 * last_forcing * last_forcing;
        if (safeguard > 0.1)
          eta = std::max(eta, safeguard);
      }
    if (residual > 0.)
      eta = std::max(eta, 0.5 * target / residual);
    eta          = std::max(std::min(eta, max_forcing), relative_tolerance);
    last_forcing = eta;
    return eta;
  }

  LinearSolveInfo
  LinearSolver::solve(const SolidSystem<3>                 &system,
                      const TrilinosWrappers::SparseMatrix &matrix,
                      TrilinosWrappers::MPI::Vector        &du,
                      const TrilinosWrappers::MPI::Vector  &rhs,
                      const double                          tolerance)
  {
    // The totals count a solve that throws too (its time up to the throw).
    LinearSolveInfo info;
    Timer           timer;
    const auto      add_to_totals = [&]() {
      totals.iterations += info.iterations;
      totals.setup_seconds += info.setup_seconds;
      totals.solve_seconds +=
        timer.wall_time() - info.setup_seconds; // the rest of this call
    };
    try
      {
        solve_once(system,
                   matrix,
                   du,
                   rhs,
                   tolerance > 0. ? tolerance : relative_tolerance,
                   info);
      }
    catch (...)
      {
        add_to_totals();
        throw;
      }
    add_to_totals();
    return info;
  }

  LinearSolveInfo
  LinearSolver::solve_once(const SolidSystem<3>                 &system,
                           const TrilinosWrappers::SparseMatrix &matrix,
                           TrilinosWrappers::MPI::Vector        &du,
                           const TrilinosWrappers::MPI::Vector  &rhs,
                           const double                          tolerance,
                           LinearSolveInfo                      &info)
  {
    Timer timer;
    if (type == "direct")
      {
        // Amesos_Mumps directly (deal.II 9.4's SolverDirect takes no
        // solver parameters): ICNTL(14), the work-space margin over MUMPS'
        // estimate, raised from 20 % to 'Direct solver work space margin':
        // penalty contact and tying make the matrix ill-conditioned, and the
        // delayed pivots outgrow the default estimate (INFOG(1) = -9).
        // The analysis (ordering, symbolic factorisation) depends on the
        // sparsity pattern only: while the system's pattern is the same, each
        // Newton iteration refactorises numerically. A numerical
        // factorisation that fails on the old analysis (pivots delayed beyond
        // its work space) is retried with a new one.
        const Epetra_CrsMatrix *A = &matrix.trilinos_matrix();
        const bool              same_pattern =
          reuse_analysis && direct && &matrix == &system.system_matrix &&
          direct->matrix == A &&
          direct->generation == system.pattern_generation;
        bool analysed = false;
        if (!same_pattern)
          {
            direct = std::make_shared<DirectState>();
            direct->placeholder_map =
              std::make_unique<Epetra_Map>(0, 0, A->Comm());
            direct->placeholder =
              std::make_unique<Epetra_CrsMatrix>(Copy,
                                                 *direct->placeholder_map,
                                                 0);
            direct->problem = std::make_unique<Epetra_LinearProblem>();
            direct->problem->SetOperator(const_cast<Epetra_CrsMatrix *>(A));
            direct->problem->SetLHS(&du.trilinos_vector());
            direct->problem->SetRHS(
              const_cast<Epetra_MultiVector *>(&rhs.trilinos_vector()));
            Amesos factory;
            direct->solver.reset(
              factory.Create("Amesos_Mumps", *direct->problem));
            AssertThrow(direct->solver != nullptr,
                        ExcMessage("Linear solver/Type = direct: Trilinos has "
                                   "no Amesos_Mumps."));
            static_cast<Amesos_Mumps *>(direct->solver.get())
              ->SetICNTL(14, work_space_margin);
            direct->matrix     = A;
            direct->generation = system.pattern_generation;
            const int err      = direct->solver->SymbolicFactorization();
            if (err != 0)
              direct.reset();
            AssertThrow(err == 0,
                        ExcMessage("Linear solver/Type = direct: the MUMPS "
                                   "analysis failed."));
            analysed = true;
          }
        direct->problem->SetLHS(&du.trilinos_vector());
        direct->problem->SetRHS(
          const_cast<Epetra_MultiVector *>(&rhs.trilinos_vector()));
        int err = direct->solver->NumericFactorization();
        if (err != 0 && !analysed)
          {
            // Once more with a new analysis of this matrix.
            const bool reuse = reuse_analysis;
            direct.reset();
            reuse_analysis = false;
            try
              {
                solve_once(system, matrix, du, rhs, tolerance, info);
              }
            catch (...)
              {
                reuse_analysis = reuse;
                throw;
              }
            reuse_analysis = reuse;
            return info;
          }
        if (err != 0)
          direct.reset();
        AssertThrow(
          err == 0,
          ExcMessage(
            "Linear solver/Type = direct: the MUMPS factorization failed."));
        info.setup_seconds = timer.wall_time();
        timer.restart();
        err = direct->solver->Solve();
        if (err != 0)
          direct.reset();
        AssertThrow(err == 0,
                    ExcMessage(
                      "Linear solver/Type = direct: the MUMPS solve failed."));
        info.solve_seconds = timer.wall_time();
        info.iterations    = 1;
        return info;
      }

    TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
    amg_data.elliptic              = true;
    amg_data.higher_order_elements = system.fe.degree > 1;
    amg_data.smoother_sweeps       = smoother_sweeps;
    amg_data.aggregation_threshold = aggregation_threshold;
    amg_data.constant_modes = std::vector<std::vector<bool>>(); // set below

    Teuchos::ParameterList              ml_list;
    std::unique_ptr<Epetra_MultiVector> unused;
    amg_data.set_parameters(ml_list, unused, matrix);
    std::unique_ptr<Epetra_MultiVector> modes =
      rigid_body_modes(system, matrix);
    const int n_modes = use_rigid_body_modes ? 6 : 3;
    ml_list.set("null space: type", "pre-computed");
    ml_list.set("null space: dimension", n_modes);
    ml_list.set("null space: vectors", modes->Values());
    ml_list.set("ML output", 0);

    TrilinosWrappers::PreconditionAMG amg;
    amg.initialize(matrix.trilinos_matrix(), ml_list);
    info.setup_seconds = timer.wall_time();
    timer.restart();

    SolverControl                              control(max_iterations,
                          tolerance * rhs.l2_norm(),
                          false,
                          false);
    SolverGMRES<TrilinosWrappers::MPI::Vector> gmres(
      control,
      SolverGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(restart,
                                                                 true));
    gmres.solve(matrix, du, rhs, amg);
    info.iterations    = control.last_step();
    info.solve_seconds = timer.wall_time();
    return info;
  }
} // namespace evar
