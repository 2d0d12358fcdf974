// The direct solver (Linear solver/Type = direct, MUMPS through Amesos) on a
// matrix built here: a 7-point convection-diffusion operator on an
// n x n x n grid (unsymmetric, like the frictional contact matrices), rows
// split into contiguous blocks over the ranks.
//  - it solves A x = A x* to round-off;
//  - the analysis is kept while the pattern generation is the same and
//    redone when it changes (or for another matrix);
//  - 'Direct solver ordering' reaches MUMPS (INFOG(7) reports the ordering
//    the analysis used), and evar's METIS nested dissection fills less than
//    minimum degree on the grid;
//  - 'Direct solver low-rank tolerance' reaches MUMPS (Amesos passes only
//    CNTL(1..5), the threshold is CNTL(7); with the threshold left to
//    Amesos, nothing is compressed and this fails): on a 3D grid with fronts of
//    a few hundred unknowns the block low-rank factors hold fewer entries than
//    the full-rank ones, the more the looser the threshold, and the
//    solution is as accurate as the threshold (times a modest condition
//    number); without it the factors are full;
//  - 'Reuse direct solver factorisation': the factors of a matrix
//    precondition GMRES on a nearby matrix of the same pattern, which then
//    is solved to 'Relative tolerance' in a few iterations without a
//    factorisation; a matrix too far from the factors' is factorised
//    after a few iterations, and its factors are used from then on; an
//    independent reference (the plain direct solve) agrees;
//  - the statistics are MUMPS' own: the factors hold at least A's entries,
//    the memory estimate, allocation and use are positive and the use does
//    not exceed the allocation, the margin is 'Direct solver work space
//    margin'.
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <gtest/gtest.h>
#include <modules/solver/linear_solver.h>

#include <cmath>
#include <map>

#include "../linear_solver_tools.h"

using namespace dealii;
using namespace evar;

namespace
{
  /** A direct solver with the further entries @p settings. */
  LinearSolver
  solver(const std::string &settings)
  {
    return test_tools::linear_solver("set Type = direct\n" + settings);
  }

  struct Problem
  {
    IndexSet                       owned;
    TrilinosWrappers::SparseMatrix A;
    TrilinosWrappers::MPI::Vector  x_exact, b;
    unsigned long long             nonzeros = 0;
  };

  /** -Laplace(u) + c . grad(u) on an n^3 grid (h = 1), central
   * differences: A is unsymmetric for c != 0. */
  Problem
  make_problem(const unsigned int n)
  {
    const MPI_Comm     comm = MPI_COMM_WORLD;
    const unsigned int N    = n * n * n;
    const unsigned int p    = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int r    = Utilities::MPI::this_mpi_process(comm);
    Problem            pr;
    pr.owned.set_size(N);
    pr.owned.add_range(r * N / p, (r + 1) * N / p);
    pr.owned.compress();

    const auto index = [n](const int i, const int j, const int k) {
      return static_cast<types::global_dof_index>((k * n + j) * n + i);
    };
    const std::array<double, 3>       c = {{0.4, -0.3, 0.2}};
    TrilinosWrappers::SparsityPattern sp(pr.owned, comm);
    std::vector<
      std::pair<types::global_dof_index,
                std::vector<std::pair<types::global_dof_index, double>>>>
      rows;
    for (const auto g : pr.owned)
      {
        const int i = g % n, j = (g / n) % n, k = g / (n * n);
        std::vector<std::pair<types::global_dof_index, double>> row;
        row.emplace_back(g, 6.);
        for (unsigned int d = 0; d < 3; ++d)
          for (const int s : {-1, 1})
            {
              int q[3] = {i, j, k};
              q[d] += s;
              if (q[d] < 0 || q[d] >= static_cast<int>(n))
                continue;
              row.emplace_back(index(q[0], q[1], q[2]), -1. + 0.5 * s * c[d]);
            }
        for (const auto &e : row)
          sp.add(g, e.first);
        rows.emplace_back(g, std::move(row));
      }
    sp.compress();
    pr.A.reinit(sp);
    for (const auto &row : rows)
      for (const auto &e : row.second)
        pr.A.set(row.first, e.first, e.second);
    pr.A.compress(VectorOperation::insert);
    pr.nonzeros = pr.A.n_nonzero_elements();

    pr.x_exact.reinit(pr.owned, comm);
    pr.b.reinit(pr.owned, comm);
    for (const auto g : pr.owned)
      pr.x_exact[g] = std::sin(0.37 * g) + 0.01 * g;
    pr.x_exact.compress(VectorOperation::insert);
    pr.A.vmult(pr.b, pr.x_exact);
    return pr;
  }

  double
  relative_error(const Problem &pr, const TrilinosWrappers::MPI::Vector &x)
  {
    TrilinosWrappers::MPI::Vector e = x;
    e -= pr.x_exact;
    return e.l2_norm() / pr.x_exact.l2_norm();
  }
} // namespace

TEST(DirectSolver, SolvesAndKeepsItsAnalysisWhileThePatternStays)
{
  Problem                       pr = make_problem(14);
  LinearSolver                  s  = solver("");
  TrilinosWrappers::MPI::Vector x(pr.owned, MPI_COMM_WORLD);

  const LinearSolveInfo first = s.solve_direct(pr.A, x, pr.b, true, 7);
  EXPECT_LT(relative_error(pr, x), 1e-12);
  EXPECT_EQ(first.iterations, 1u);
  EXPECT_TRUE(first.direct.analysed);
  EXPECT_EQ(first.direct.retries, 0u);
  EXPECT_EQ(first.direct.margin, 20); // the default

  // Same pattern generation: numerical refactorisation only.
  x                          = 0.;
  const LinearSolveInfo same = s.solve_direct(pr.A, x, pr.b, true, 7);
  EXPECT_FALSE(same.direct.analysed);
  EXPECT_LT(relative_error(pr, x), 1e-12);
  // A new generation, or a matrix whose analysis may not be kept: anew.
  EXPECT_TRUE(s.solve_direct(pr.A, x, pr.b, true, 8).direct.analysed);
  EXPECT_TRUE(s.solve_direct(pr.A, x, pr.b, false, 8).direct.analysed);

  // MUMPS' statistics: the LU factors hold at least the pattern of A.
  EXPECT_GE(first.direct.factor_entries, static_cast<double>(pr.nonzeros));
  EXPECT_LT(first.direct.factor_entries, 1e9);
  EXPECT_GT(first.direct.estimated_mb, 0);
  EXPECT_GT(first.direct.used_mb, 0);
  EXPECT_LE(first.direct.used_mb, first.direct.allocated_mb);
  EXPECT_GE(first.direct.delayed_pivots, 0);

  // Without reuse every solve analyses.
  LinearSolver fresh = solver("set Reuse direct solver analysis = false");
  fresh.solve_direct(pr.A, x, pr.b, true, 7);
  EXPECT_TRUE(fresh.solve_direct(pr.A, x, pr.b, true, 7).direct.analysed);
}

TEST(DirectSolver, OrderingAndMarginReachMumps)
{
  Problem pr = make_problem(16);
  // MUMPS' ICNTL(7) codes, reported back in INFOG(7); 1 (given by the
  // user) for evar's METIS nested dissection.
  const std::vector<std::pair<std::string, int>> orderings = {
    {"AMD", 0}, {"AMF", 2}, {"PORD", 4}, {"QAMD", 6}, {"METIS", 1}};
  std::map<std::string, double> entries;
  for (const auto &o : orderings)
    {
      LinearSolver s = solver("set Direct solver ordering = " + o.first +
                              "\nset Direct solver work space margin = 35");
      TrilinosWrappers::MPI::Vector x(pr.owned, MPI_COMM_WORLD);
      const LinearSolveInfo info = s.solve_direct(pr.A, x, pr.b, true, 1);
      EXPECT_EQ(info.direct.ordering, o.second) << o.first;
      EXPECT_EQ(info.direct.margin, 35) << o.first;
      EXPECT_LT(relative_error(pr, x), 1e-12) << o.first;
      entries[o.first] = info.direct.factor_entries;
    }
  // On a 3D grid a nested dissection fills less than minimum degree (George
  // 1973; A. George, J.W.H. Liu, Computer Solution of Large Sparse Positive
  // Definite Systems, 1981, 8): a wrong permutation handed to MUMPS would
  // not.
  EXPECT_LT(entries["METIS"], entries["AMD"]);
  // 'automatic': one of the orderings above, chosen by MUMPS.
  LinearSolver                  s = solver("");
  TrilinosWrappers::MPI::Vector x(pr.owned, MPI_COMM_WORLD);
  const int ordering = s.solve_direct(pr.A, x, pr.b, true, 1).direct.ordering;
  EXPECT_TRUE(ordering == 0 || (ordering >= 2 && ordering <= 6)) << ordering;
}

TEST(DirectSolver, LowRankToleranceCompressesTheFactors)
{
  // 28^3 = 21,952 unknowns: the top separators of the nested dissection
  // have 28^2 = 784 unknowns, fronts that MUMPS' BLR compresses.
  const Problem                 pr = make_problem(28);
  TrilinosWrappers::MPI::Vector x(pr.owned, MPI_COMM_WORLD);
  // A fresh solve with the threshold (0: full rank); its relative error.
  const auto solve = [&](LinearSolver &s, const std::string &tolerance) {
    x                          = 0.;
    const LinearSolveInfo info = s.solve_direct(pr.A, x, pr.b, false, 0);
    const double          e    = relative_error(pr, x);
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << "low-rank tolerance " << tolerance << ": "
                << info.direct.compressed_entries << " of "
                << info.direct.factor_entries
                << " factor entries, relative error " << e << '\n';
    return std::make_pair(info, e);
  };
  const auto with = [](const std::string &tolerance) {
    return solver("set Direct solver ordering = METIS\n"
                  "set Direct solver low-rank tolerance = " +
                  tolerance);
  };
  LinearSolver full = with("0"), low_rank = with("1e-9"), loose = with("1e-4");
  const auto [exact, exact_error] = solve(full, "0");
  const auto [approx, error]      = solve(low_rank, "1e-9");
  const auto [rough, rough_error] = solve(loose, "1e-4");
  EXPECT_LT(exact_error, 1e-12);
  EXPECT_EQ(exact.direct.compressed_entries, exact.direct.factor_entries);
  EXPECT_EQ(approx.direct.factor_entries, exact.direct.factor_entries);
  EXPECT_LT(approx.direct.compressed_entries, approx.direct.factor_entries);
  EXPECT_LT(error, 1e-6);
  // A looser threshold compresses more, and the solution follows it.
  EXPECT_LT(rough.direct.compressed_entries, approx.direct.compressed_entries);
  EXPECT_GT(rough_error, error);
  EXPECT_LT(rough_error, 1e-1);
  // The factorisation of the same analysis keeps the threshold.
  x                           = 0.;
  const LinearSolveInfo again = low_rank.solve_direct(pr.A, x, pr.b, true, 0);
  EXPECT_FALSE(again.direct.analysed);
  EXPECT_EQ(again.direct.compressed_entries, approx.direct.compressed_entries);
  EXPECT_LT(relative_error(pr, x), 1e-6);
}

namespace
{
  /** A's diagonal set to @p diagonal, b = A x* (the pattern and the matrix
   * object stay). */
  void
  set_diagonal(Problem &pr, const double diagonal)
  {
    for (const auto g : pr.owned)
      pr.A.set(g, g, diagonal);
    pr.A.compress(VectorOperation::insert);
    pr.A.vmult(pr.b, pr.x_exact);
  }
} // namespace

TEST(DirectSolver, ReusedFactorsPreconditionGmresOnANearbyMatrix)
{
  Problem      pr    = make_problem(14);
  LinearSolver s     = solver("set Relative tolerance = 1e-10");
  LinearSolver plain = solver("set Reuse direct solver factorisation = false");
  TrilinosWrappers::MPI::Vector x(pr.owned, MPI_COMM_WORLD),
    reference(pr.owned, MPI_COMM_WORLD);

  const LinearSolveInfo first = s.solve_direct(pr.A, x, pr.b, true, 3);
  EXPECT_FALSE(first.direct.reused_factors);
  EXPECT_GT(first.direct.factorization_seconds, 0.);

  // 0.1 % on the diagonal: the old factors are a close preconditioner.
  set_diagonal(pr, 6.006);
  x                          = 0.;
  const LinearSolveInfo near = s.solve_direct(pr.A, x, pr.b, true, 3);
  EXPECT_TRUE(near.direct.reused_factors);
  EXPECT_FALSE(near.direct.analysed);
  EXPECT_EQ(near.direct.factorization_seconds, 0.);
  EXPECT_GE(near.iterations, 1u);
  EXPECT_LE(near.iterations, 10u);
  // The statistics are those of the factors used.
  EXPECT_EQ(near.direct.factor_entries, first.direct.factor_entries);
  // |A x - b| <= 1e-10 |b|; A is well conditioned here.
  EXPECT_LT(relative_error(pr, x), 1e-8);
  plain.solve_direct(pr.A, reference, pr.b, true, 3);
  TrilinosWrappers::MPI::Vector d = x;
  d -= reference;
  EXPECT_LT(d.l2_norm(), 1e-8 * reference.l2_norm());

  // 1.5 times the diagonal: GMRES with the old factors gives up early (its rate
  // would need more than 'Reused factorisation iterations'), the matrix is
  // factorised anew and solved to round-off.
  set_diagonal(pr, 9.);
  x                         = 0.;
  const LinearSolveInfo far = s.solve_direct(pr.A, x, pr.b, true, 3);
  EXPECT_FALSE(far.direct.reused_factors);
  EXPECT_GT(far.direct.failed_reuse_iterations, 0u);
  EXPECT_LT(far.direct.failed_reuse_iterations, 10u);
  EXPECT_FALSE(far.direct.analysed);
  EXPECT_GT(far.direct.factorization_seconds, 0.);
  EXPECT_LT(relative_error(pr, x), 1e-12);
  // ... and these factors serve the next solve of that matrix in one
  // iteration.
  x                           = 0.;
  const LinearSolveInfo again = s.solve_direct(pr.A, x, pr.b, true, 3);
  EXPECT_TRUE(again.direct.reused_factors);
  EXPECT_EQ(again.iterations, 1u);
  EXPECT_LT(relative_error(pr, x), 1e-12);

  // A new pattern generation: a new analysis, never the old factors.
  const LinearSolveInfo other = s.solve_direct(pr.A, x, pr.b, true, 4);
  EXPECT_TRUE(other.direct.analysed);
  EXPECT_FALSE(other.direct.reused_factors);
  // Without the reuse: a factorisation every time.
  set_diagonal(pr, 9.09);
  EXPECT_FALSE(
    plain.solve_direct(pr.A, x, pr.b, true, 3).direct.reused_factors);
}
