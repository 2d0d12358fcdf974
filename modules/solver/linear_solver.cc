#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_solver.h>

#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_Map.h>
#include <Teuchos_ParameterList.hpp>
#include <metis.h>
#include <modules/core/solid_system.h>
#include <modules/solver/linear_solver.h>

#include <cmath>

namespace evar
{
  namespace
  {
    /**
     * Amesos_Mumps with MUMPS' own structure at hand: Amesos passes only
     * CNTL(1..5), and the block low-rank threshold is CNTL(7).
     */
    class Mumps : public Amesos_Mumps
    {
    public:
      using Amesos_Mumps::Amesos_Mumps;
      DMUMPS_STRUC_C &
      data()
      {
        return MDS;
      }
    };

    /**
     * A METIS nested-dissection ordering (METIS_NodeND with its default
     * options, which compress vertices of equal adjacency: a node's three
     * dofs) of the graph of A + A^T, as MUMPS' PERM_IN: perm_in[i] = the
     * position (from 1) of unknown i in the pivot order. On rank 0 (MUMPS'
     * host, which gathers the pattern for its sequential analysis as well);
     * empty on the other ranks. Collective.
     */
    std::vector<int>
    metis_ordering(const Epetra_CrsMatrix &A, const MPI_Comm comm)
    {
      // This rank's rows as (row, length, columns without the diagonal)...
      std::vector<int> mine;
      for (int i = 0; i < A.NumMyRows(); ++i)
        {
          int     n   = 0;
          double *val = nullptr;
          int    *idx = nullptr;
          A.ExtractMyRowView(i, n, val, idx);
          const int row = static_cast<int>(A.GRID64(i));
          mine.push_back(row);
          const std::size_t length = mine.size();
          mine.push_back(0);
          for (int j = 0; j < n; ++j)
            {
              const int col = static_cast<int>(A.GCID64(idx[j]));
              if (col != row)
                mine.push_back(col);
            }
          mine[length] = static_cast<int>(mine.size() - length - 1);
        }
      // ... gathered on rank 0.
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      int              size = static_cast<int>(mine.size());
      std::vector<int> sizes(rank == 0 ? n_ranks : 0), offsets;
      MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, comm);
      std::vector<int> all;
      if (rank == 0)
        {
          offsets.resize(n_ranks, 0);
          for (unsigned int r = 1; r < n_ranks; ++r)
            offsets[r] = offsets[r - 1] + sizes[r - 1];
          all.resize(offsets.back() + sizes.back());
        }
      MPI_Gatherv(mine.data(),
                  size,
                  MPI_INT,
                  all.data(),
                  sizes.data(),
                  offsets.data(),
                  MPI_INT,
                  0,
                  comm);
      std::vector<int>().swap(mine);
      if (rank != 0)
        return {};

      // The symmetric graph in compressed rows (METIS wants no self loops
      // and each edge in both directions).
      const idx_t        N = static_cast<idx_t>(A.NumGlobalRows64());
      std::vector<idx_t> xadj(N + 1, 0);
      for (std::size_t k = 0; k < all.size(); k += 2 + all[k + 1])
        for (int j = 0; j < all[k + 1]; ++j)
          ++xadj[all[k] + 1], ++xadj[all[k + 2 + j] + 1];
      for (idx_t i = 0; i < N; ++i)
        xadj[i + 1] += xadj[i];
      std::vector<idx_t> adjncy(xadj[N]);
      std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
      for (std::size_t k = 0; k < all.size(); k += 2 + all[k + 1])
        for (int j = 0; j < all[k + 1]; ++j)
          {
            const idx_t r = all[k], c = all[k + 2 + j];
            adjncy[fill[r]++] = c;
            adjncy[fill[c]++] = r;
          }
      std::vector<int>().swap(all);
      std::vector<idx_t>().swap(fill);
      // Duplicates (an entry of both A and A^T) removed in place.
      idx_t end = 0;
      for (idx_t i = 0; i < N; ++i)
        {
          const idx_t begin = end, first = xadj[i], last = xadj[i + 1];
          std::sort(adjncy.begin() + first, adjncy.begin() + last);
          for (idx_t k = first; k < last; ++k)
            if (k == first || adjncy[k] != adjncy[k - 1])
              adjncy[end++] = adjncy[k];
          xadj[i] = begin;
        }
      xadj[N] = end;
      adjncy.resize(end);

      idx_t options[METIS_NOPTIONS];
      METIS_SetDefaultOptions(options);
      options[METIS_OPTION_NUMBERING] = 0;
      idx_t              n            = N;
      std::vector<idx_t> perm(N), iperm(N);
      const int          status = METIS_NodeND(&n,
                                      xadj.data(),
                                      adjncy.data(),
                                      nullptr,
                                      options,
                                      perm.data(),
                                      iperm.data());
      AssertThrow(status == METIS_OK,
                  dealii::ExcMessage("Linear solver: METIS_NodeND failed (" +
                                     std::to_string(status) + ")."));
      // METIS: unknown i is the iperm[i]-th pivot (from 0).
      std::vector<int> perm_in(N);
      for (idx_t i = 0; i < N; ++i)
        perm_in[i] = static_cast<int>(iperm[i]) + 1;
      return perm_in;
    }
  } // namespace

  namespace
  {
    /**
     * GMRES with old factors: stops as failed as soon as the mean rate of
     * the residual so far would need more than the iteration limit (after
     * two iterations), so a reuse that will not converge costs few solves.
     */
    class ReuseControl : public SolverControl
    {
    public:
      ReuseControl(const unsigned int n, const double tol)
        : SolverControl(n, tol, false, false)
      {}

      State
      check(const unsigned int step, const double value) override
      {
        if (step == 0)
          first = value;
        const State state = SolverControl::check(step, value);
        if (state != iterate || step < 2 || !(first > 0.) || !(value > 0.))
          return state;
        const double rate = std::pow(value / first, 1. / step);
        if (rate >= 1. ||
            step + std::log(tolerance() / value) / std::log(rate) > max_steps())
          return failure;
        return state;
      }

    private:
      double first = 0.;
    };
  } // namespace

  /** The factors of a direct solver as a preconditioner: vmult() is one
   * MUMPS solve (forward and backward substitution) of the factorised
   * matrix. */
  struct LinearSolver::FactorsPreconditioner
  {
    DirectState *state;

    void
    vmult(TrilinosWrappers::MPI::Vector       &dst,
          const TrilinosWrappers::MPI::Vector &src) const
    {
      state->problem->SetLHS(&dst.trilinos_vector());
      state->problem->SetRHS(
        const_cast<Epetra_MultiVector *>(&src.trilinos_vector()));
      const int err = state->solver->Solve();
      AssertThrow(err == 0,
                  ExcMessage(
                    "Linear solver/Type = direct: the MUMPS solve failed."));
    }
  };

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
    prm.declare_entry(
      "AMG smoother sweeps",
      "4",
      Patterns::Integer(1),
      "The degree of ML's Chebyshev smoother (before and after each coarse "
      "correction). 4 rather than 2: on prm/vessel_prestress.prm 5,831 instead of "
      "9,327 GMRES iterations and 72 instead of 92 s, the same MULF hold sequence "
      "(a GMRES iteration's cost is mostly the orthogonalisation against up to "
      "'GMRES restart' basis vectors, which the smoother does not add to). "
      "Range: >= 1.");
    prm.declare_entry(
      "Use rigid body modes",
      "true",
      Patterns::Bool(),
      "Pass the six rigid-body modes to ML as near null space (else the three "
      "translations only).");
    prm.declare_entry(
      "Direct solver work space margin",
      "20",
      Patterns::Integer(0, 10000),
      "MUMPS ICNTL(14): percent of work space added to MUMPS' own estimate at the "
      "start of the run (MUMPS' default: 20). A factorisation that runs out of it "
      "(INFOG(1) = -8, -9, -14, -15, -17 or -20: pivots delayed beyond the estimate "
      "on an ill-conditioned contact matrix) is repeated with a new analysis and "
      "twice the margin, which the run keeps (the verbose log reports each "
      "retry and the memory of each factorisation). Type = direct only. "
      "Range: 0..10000.");
    prm.declare_entry(
      "Direct solver ordering",
      "automatic",
      Patterns::Selection("automatic|METIS|PORD|AMD|QAMD|AMF"),
      "The fill-reducing ordering of MUMPS' (sequential) analysis, which decides "
      "the factors' fill, hence the direct solver's memory and time: 'METIS': a "
      "nested dissection by METIS_NodeND computed by evar on the host and given "
      "to MUMPS (ICNTL(7) = 1), whether or not MUMPS was built with METIS (Debian "
      "12's is not); 'automatic': MUMPS chooses (ICNTL(7) = 7: PORD for large "
      "matrices, AMF for small ones, on Debian 12); 'PORD', 'AMD', 'QAMD', "
      "'AMF': MUMPS' own (ICNTL(7) = 4, 0, 6, 2). Type = direct only.");
    prm.declare_entry(
      "Direct solver low-rank tolerance",
      "0",
      Patterns::Double(0., 1e-2),
      "MUMPS' block low-rank (BLR) factorisation (ICNTL(35) = 2; P. Amestoy et "
      "al., SIAM J. Sci. Comput. 37 (2015) A1451): off-diagonal blocks of the "
      "fronts are compressed to this relative accuracy (CNTL(7), no unit), which cuts "
      "the flops and memory of large 3D factorisations; the Newton step is then "
      "solved to about this accuracy times the condition number. 0: the full-"
      "rank factorisation (exact to round-off). Type = direct only. "
      "Range: 0..0.01.");
    prm.declare_entry(
      "Reuse direct solver analysis",
      "true",
      Patterns::Bool(),
      "Type = direct: keep MUMPS' analysis (fill-reducing ordering, symbolic "
      "factorisation) while the sparsity pattern stays (until a new contact pair "
      "or coupling changes it), and refactorise only numerically in each Newton "
      "iteration; a numerical factorisation that fails on the old analysis is "
      "repeated with a new one.");
    prm.declare_entry(
      "Reuse direct solver factorisation",
      "true",
      Patterns::Bool(),
      "Type = direct: solve with GMRES preconditioned by the factors of the last "
      "factorisation (of an earlier Newton iteration or step, the same sparsity "
      "pattern) to 'Relative tolerance', and factorise the new matrix only when "
      "that takes more than 'Reused factorisation iterations'. A factorisation "
      "costs many triangular solves, and the tangent changes little between "
      "Newton iterations; Newton's rate is kept, as each solve is with the current "
      "tangent.");
    prm.declare_entry(
      "Reused factorisation iterations",
      "10",
      Patterns::Integer(1, 1000),
      "Type = direct with 'Reuse direct solver factorisation': the most GMRES "
      "iterations with the old factors before the matrix is factorised anew. "
      "Dimensionless. Range: 1 to 1000.");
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
    {
      const std::string o = prm.get("Direct solver ordering");
      direct_ordering     = o == "AMD"    ? 0 :
                            o == "AMF"    ? 2 :
                            o == "PORD"   ? 4 :
                            o == "METIS"  ? 1 : // METIS_NodeND by evar
                            o == "QAMD"   ? 6 :
                                            7;
    }
    reuse_analysis      = prm.get_bool("Reuse direct solver analysis");
    reuse_factorization = prm.get_bool("Reuse direct solver factorisation");
    reuse_iterations    = prm.get_integer("Reused factorisation iterations");
    low_rank_tolerance  = prm.get_double("Direct solver low-rank tolerance");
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
        // The analysis is kept for the system's matrix while its pattern
        // stays (the pattern generation counts the rebuilds).
        const bool is_system_matrix = &matrix == &system.system_matrix;
        info                        = solve_direct(matrix,
                            du,
                            rhs,
                            is_system_matrix,
                            system.pattern_generation,
                            tolerance);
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

  LinearSolveInfo
  LinearSolver::solve_direct(const TrilinosWrappers::SparseMatrix &matrix,
                             TrilinosWrappers::MPI::Vector        &du,
                             const TrilinosWrappers::MPI::Vector  &rhs,
                             const bool                            may_reuse,
                             const unsigned int                    generation,
                             const double                          tolerance)
  {
    // Amesos_Mumps directly (deal.II 9.4's SolverDirect takes no solver
    // parameters). The analysis (ordering, symbolic factorisation) depends on
    // the sparsity pattern only: while the pattern is the same, each Newton
    // iteration refactorises numerically. A factorisation that runs out of
    // work space (penalty contact and tying make the matrix ill-conditioned,
    // and pivots delayed beyond the analysis' estimate outgrow it) is
    // repeated with a new analysis and twice the margin ICNTL(14); any other
    // failure on an old analysis is repeated once with a new one.
    LinearSolveInfo         info;
    Timer                   timer;
    const MPI_Comm          comm = matrix.get_mpi_communicator();
    const Epetra_CrsMatrix *A    = &matrix.trilinos_matrix();
    bool same_pattern            = reuse_analysis && direct && may_reuse &&
                        direct->matrix == A && direct->generation == generation;
    // INFOG(k) of rank 0 (MUMPS' host) on every rank: each rank takes
    // the same decision.
    const auto infog = [&](const std::vector<int> &k) {
      std::vector<int> v(k.size(), 0);
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        {
          const int *g =
            static_cast<Amesos_Mumps *>(direct->solver.get())->GetINFOG();
          for (unsigned int i = 0; i < k.size(); ++i)
            v[i] = g[k[i] - 1];
        }
      MPI_Bcast(v.data(), static_cast<int>(v.size()), MPI_INT, 0, comm);
      return v;
    };
    if (reuse_factorization && same_pattern && direct->factorized)
      {
        // GMRES on this matrix, preconditioned by the old factors (one MUMPS
        // solve per iteration). Every rank sees the same GMRES residuals, so
        // all take the same branch.
        const FactorsPreconditioner   factors{direct.get()};
        TrilinosWrappers::MPI::Vector x(du);
        x = 0.;
        ReuseControl                               control(reuse_iterations,
                             (tolerance > 0. ? tolerance : relative_tolerance) *
                               rhs.l2_norm());
        SolverGMRES<TrilinosWrappers::MPI::Vector> gmres(
          control,
          SolverGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(
            reuse_iterations + 2, true)); // no restart
        bool converged = true;
        try
          {
            gmres.solve(matrix, x, rhs, factors);
          }
        catch (const SolverControl::NoConvergence &)
          {
            converged = false;
          }
        catch (const dealii::ExceptionBase &)
          {
            converged = false; // a failed MUMPS solve: factorise anew
          }
        direct->problem->SetLHS(&du.trilinos_vector());
        direct->problem->SetRHS(
          const_cast<Epetra_MultiVector *>(&rhs.trilinos_vector()));
        if (converged)
          {
            // The statistics of the factors used.
            du                                  = x;
            info.iterations                     = control.last_step();
            info.direct                         = direct->factors;
            info.direct.analysed                = false;
            info.direct.retries                 = 0;
            info.direct.failed_reuse_iterations = 0;
            ++reused_factor_solves;
            info.direct.reused_factors        = true;
            info.direct.analysis_seconds      = 0.;
            info.direct.factorization_seconds = 0.;
            info.solve_seconds                = timer.wall_time();
            return info;
          }
        info.direct.failed_reuse_iterations = control.last_step();
      }
    for (;;)
      {
        bool analysed = false;
        if (!same_pattern)
          {
            Timer analysis_timer;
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
            direct->solver = std::make_unique<Mumps>(*direct->problem);
            auto *mumps    = static_cast<Mumps *>(direct->solver.get());
            mumps->SetICNTL(14, work_space_margin);
            mumps->SetICNTL(7, direct_ordering);
            if (low_rank_tolerance > 0.)
              mumps->SetICNTL(35, 2); // BLR factors and solve
            if (direct_ordering == 1)
              {
                direct->perm_in = metis_ordering(*A, comm);
                mumps->SetOrdering(direct->perm_in.data());
              }
            direct->matrix     = A;
            direct->generation = generation;
            direct->margin     = work_space_margin;
            ++analyses;
            const int err = direct->solver->SymbolicFactorization();
            if (err != 0)
              direct.reset();
            AssertThrow(err == 0,
                        ExcMessage("Linear solver/Type = direct: the MUMPS "
                                   "analysis failed."));
            // CNTL(7) acts in the factorisation; Amesos passes CNTL(1..5)
            // only, and its analysis initialises MUMPS' structure.
            if (low_rank_tolerance > 0.)
              mumps->data().cntl[6] = low_rank_tolerance;
            const std::vector<int> g = infog({7, 16});
            direct->ordering         = g[0];
            direct->estimated_mb     = g[1];
            analysed                 = true;
            info.direct.analysis_seconds += analysis_timer.wall_time();
          }
        direct->problem->SetLHS(&du.trilinos_vector());
        direct->problem->SetRHS(
          const_cast<Epetra_MultiVector *>(&rhs.trilinos_vector()));
        Timer factorization_timer;
        ++factorizations;
        const int err = direct->solver->NumericFactorization();
        info.direct.factorization_seconds += factorization_timer.wall_time();
        if (err == 0)
          {
            info.direct.analysed = info.direct.analysed || analysed;
            direct->factorized   = true;
            break;
          }
        const int code = infog({1})[0];
        direct.reset();
        same_pattern                 = false;
        const bool out_of_work_space = code == -8 || code == -9 ||
                                       code == -14 || code == -15 ||
                                       code == -17 || code == -20;
        if (out_of_work_space && work_space_margin < 10000)
          {
            work_space_margin =
              std::min(10000, 2 * std::max(work_space_margin, 10));
            ++info.direct.retries;
            continue;
          }
        AssertThrow(!analysed,
                    ExcMessage("Linear solver/Type = direct: the MUMPS "
                               "factorization failed (INFOG(1) = " +
                               std::to_string(code) + ")."));
      }
    const std::vector<int> g       = infog({18, 21, 29, 13, 35});
    info.direct.margin             = direct->margin;
    info.direct.ordering           = direct->ordering;
    info.direct.estimated_mb       = direct->estimated_mb;
    info.direct.allocated_mb       = g[0];
    info.direct.used_mb            = g[1];
    info.direct.factor_entries     = g[2] >= 0 ? g[2] : -1e6 * g[2];
    info.direct.delayed_pivots     = g[3];
    info.direct.compressed_entries = low_rank_tolerance > 0. ?
                                       (g[4] >= 0 ? g[4] : -1e6 * g[4]) :
                                       info.direct.factor_entries;
    direct->factors                = info.direct;
    info.setup_seconds             = timer.wall_time();
    timer.restart();
    const int err = direct->solver->Solve();
    if (err != 0)
      direct.reset();
    AssertThrow(err == 0,
                ExcMessage(
                  "Linear solver/Type = direct: the MUMPS solve failed."));
    info.solve_seconds = timer.wall_time();
    info.iterations    = 1;
    return info;
  }
} // namespace evar
