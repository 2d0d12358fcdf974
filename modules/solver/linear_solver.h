#pragma once

#include <deal.II/base/parameter_handler.h>

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Amesos_BaseSolver.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>

#include <memory>
#include <string>
#include <vector>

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

    /** The direct solver's statistics of this solve (MUMPS' INFOG, the same
     * on every rank); zero for AMG-GMRES. */
    struct Direct
    {
      /** Whether this solve ran a new analysis (ordering, symbolic
       * factorisation), and how many factorisations failed for want of
       * work space before the one that passed (each raised the margin). */
      bool         analysed = false;
      unsigned int retries  = 0;
      /** Whether this solve reused the factors of an earlier matrix as
       * GMRES' preconditioner ('Reuse direct solver factorisation'; then
       * iterations counts GMRES' iterations and nothing was factorised),
       * and the GMRES iterations of a reuse that did not converge in
       * 'Reused factorisation iterations' before the refactorisation. */
      bool         reused_factors          = false;
      unsigned int failed_reuse_iterations = 0;
      /** ICNTL(14) of the factorisation, percent. */
      int margin = 0;
      /** INFOG(7): the ordering the analysis used (MUMPS' code). */
      int ordering = 0;
      /** Memory of the factorisation per rank, largest over the ranks
       * (MB): the analysis' estimate INFOG(16), allocated INFOG(18),
       * effectively used INFOG(21). */
      int estimated_mb = 0, allocated_mb = 0, used_mb = 0;
      /** INFOG(29): entries in the factors (all ranks); INFOG(13): delayed
       * pivots. */
      double factor_entries = 0.;
      int    delayed_pivots = 0;
      /** INFOG(35): entries in the factors after the block low-rank
       * compression ('Direct solver low-rank tolerance'; factor_entries
       * without it). */
      double compressed_entries = 0.;
      /** Wall time of the analysis (with evar's METIS ordering) and of the
       * numerical factorisation(s) of this solve, seconds (rank 0's clock;
       * both are collective). */
      double analysis_seconds = 0., factorization_seconds = 0.;
    } direct;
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

    /** Solve K du = rhs to |r| <= tol |rhs|, tol = @p tolerance if it is
     * positive (an inexact Newton's forcing term, forcing()), else
     * 'Relative tolerance'; throws SolverControl::NoConvergence on failure.
     * The direct solver ignores the tolerance. */
    LinearSolveInfo
    solve(const SolidSystem<3>                 &system,
          const TrilinosWrappers::SparseMatrix &matrix,
          TrilinosWrappers::MPI::Vector        &du,
          const TrilinosWrappers::MPI::Vector  &rhs,
          const double                          tolerance = 0.);

    /**
     * Solve @p matrix du = @p rhs with MUMPS (Type = direct): a new
     * analysis unless @p may_reuse, 'Reuse direct solver analysis' and the
     * last analysis was of this matrix at pattern generation @p generation.
     * With 'Reuse direct solver factorisation' (and the same analysis), the
     * factors of the last factorisation first precondition GMRES on
     * @p matrix, to |r| <= tol |rhs| (tol = @p tolerance if positive, else
     * 'Relative tolerance') in at most 'Reused factorisation iterations';
     * only if that fails is @p matrix factorised. Throws an ExcMessage if MUMPS fails (also after the retries with a
     * larger work space). Collective.
     */
    LinearSolveInfo
    solve_direct(const TrilinosWrappers::SparseMatrix &matrix,
                 TrilinosWrappers::MPI::Vector        &du,
                 const TrilinosWrappers::MPI::Vector  &rhs,
                 const bool                            may_reuse,
                 const unsigned int                    generation,
                 const double                          tolerance = 0.);

    /**
     * The relative tolerance of the linear solve of Newton iteration @p it
     * at residual @p residual (@p previous: of iteration it - 1), whose step
     * converges at @p target (N). 'Tolerance control = fixed': 'Relative
     * tolerance'. 'Eisenstat-Walker' (inexact Newton; S.C. Eisenstat,
     * H.F. Walker, SIAM J. Sci. Comput. 17 (1996) 16-32, choice 2 with
     * gamma = 0.9, alpha = 2 and their safeguard): eta_0 = eta_max,
     * eta_k = 0.9 (|R_k| / |R_k-1|)^2, at least 0.9 eta_k-1^2 when that is
     * above 0.1, at most eta_max ('Maximum forcing term'), and no tighter
     * than 0.5 target / |R_k| (C.T. Kelley, Iterative Methods for Linear
     * and Nonlinear Equations, SIAM 1995, 6.3: a solve beyond the Newton
     * tolerance is wasted) nor than 'Relative tolerance'. A linear residual
     * eta |R_k| keeps Newton's rate where the residual falls fast (eta_k
     * follows |R_k|^2) and spends few Krylov iterations where it does not.
     * Remembers eta_k for the next call.
     */
    double
    forcing(const unsigned int it,
            const double       residual,
            const double       previous,
            const double       target);

    /**
     * The solver of the next solves: "default" ('Type' of subsection "Linear
     * solver"), "AMG-GMRES" or "direct" (a stage's 'Linear solver'). Leaving
     * the direct solver frees its factorisation.
     */
    void
    select(const std::string &stage_type);

    std::string type = "AMG-GMRES";
    /** 'Type' as parsed. */
    std::string configured_type = "AMG-GMRES";

    /** This rank's totals over all solves so far (failed ones included):
     * iterations, preconditioner or factorisation set-up and solve seconds. */
    LinearSolveInfo totals;
    /** This rank's counts over all solves so far (Type = direct): MUMPS
     * analyses and numerical factorisations (retries included), and the
     * solves that reused old factors ('Reuse direct solver factorisation'). */
    unsigned int analyses = 0, factorizations = 0, reused_factor_solves = 0;

    /** Whether the direct solver reuses MUMPS' analysis (ordering and
     * symbolic factorisation) while the sparsity pattern does not change. */
    bool reuse_analysis = true;
    /** Whether the direct solver first tries the factors of an earlier
     * matrix as GMRES' preconditioner, and in how many iterations at most. */
    bool         reuse_factorization = true;
    unsigned int reuse_iterations    = 10;

  private:
    /** The direct solver of the last solve and what it factorised: the
     * matrix and the system's pattern_generation at its analysis. */
    struct DirectState
    {
      /** Amesos' destructor asks the problem's matrix for its communicator,
       * and the system's matrix may be gone by then (a new pattern, the end
       * of the run): the problem points to @p placeholder (an empty matrix
       * on the same communicator) before the solver is destroyed. */
      ~DirectState();

      std::unique_ptr<Epetra_LinearProblem> problem;
      std::unique_ptr<Amesos_BaseSolver>    solver;
      std::unique_ptr<Epetra_Map>           placeholder_map;
      std::unique_ptr<Epetra_CrsMatrix>     placeholder;
      const Epetra_CrsMatrix               *matrix     = nullptr;
      unsigned int                          generation = 0;
      /** Whether the solver holds factors (of an earlier matrix of this
       * pattern once the values changed). */
      bool factorized = false;
      /** The statistics of the factorisation it holds. */
      LinearSolveInfo::Direct factors;
      /** ICNTL(14) of the analysis; INFOG(7) and INFOG(16) after it. */
      int margin = 0, ordering = 0, estimated_mb = 0;
      /** 'Direct solver ordering = METIS': MUMPS' PERM_IN (on the host). */
      std::vector<int> perm_in;
    };
    std::shared_ptr<DirectState> direct;
    struct FactorsPreconditioner;

    LinearSolveInfo
    solve_once(const SolidSystem<3>                 &system,
               const TrilinosWrappers::SparseMatrix &matrix,
               TrilinosWrappers::MPI::Vector        &du,
               const TrilinosWrappers::MPI::Vector  &rhs,
               const double                          tolerance,
               LinearSolveInfo                      &info);

    double      relative_tolerance = 1e-10;
    std::string tolerance_control  = "fixed";
    double      max_forcing        = 0.1;
    /** ICNTL(7) of 'Direct solver ordering'. */
    int          direct_ordering       = 7;
    double       last_forcing          = 0.;
    unsigned int max_iterations        = 1000;
    unsigned int restart               = 200;
    double       aggregation_threshold = 1e-4;
    unsigned int smoother_sweeps       = 4;
    bool         use_rigid_body_modes  = true;
    /** ICNTL(14) of the next analysis: 'Direct solver work space margin',
     * doubled after a factorisation runs out of work space (and kept for
     * the rest of the run). */
    int work_space_margin = 20;
    /** CNTL(7) of 'Direct solver low-rank tolerance'; 0: full rank. */
    double low_rank_tolerance = 0.;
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
