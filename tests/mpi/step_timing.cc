// timing.csv (StepTiming): what a row says is what the ranks counted.
//  - Synthetic counters that differ by rank: a row holds the differences
//    since the row before, each part the largest over the ranks; "other" is
//    the wall time less assembly, linear set-up, linear solve and output;
//    work_max / work_mean are the largest and the mean of the cells and the
//    couplings' evaluation (not their preparation); linear iterations are
//    summed and their largest kept; the peak memory summed over the ranks is
//    at least the largest; the stage summary adds the rows up.
//  - A run: one 'setup' row and one row per converged step, whose Newton
//    iterations and residuals are those of history.csv, and whose parts add
//    up to no more than the wall time on one rank.
#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/solver/simulation.h>
#include <modules/solver/step_timing.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace dealii;
using namespace evar;

namespace
{
  unsigned int
  rank()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  }

  unsigned int
  n_ranks()
  {
    return Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  }

  std::vector<std::string>
  split(const std::string &s, const char c)
  {
    std::vector<std::string> r;
    std::string              item;
    std::istringstream       in(s);
    while (std::getline(in, item, c))
      r.push_back(item);
    if (!s.empty() && s.back() == c)
      r.push_back("");
    return r;
  }

  /** The rows of a CSV file as maps from the header's names. */
  std::vector<std::map<std::string, std::string>>
  read_csv(const std::string &path)
  {
    std::ifstream in(path);
    std::string   line;
    std::getline(in, line);
    const auto                                      header = split(line, ',');
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line))
      {
        const auto fields = split(line, ',');
        EXPECT_EQ(fields.size(), header.size()) << line;
        std::map<std::string, std::string> row;
        for (unsigned int i = 0; i < std::min(fields.size(), header.size());
             ++i)
          row[header[i]] = fields[i];
        rows.push_back(row);
      }
    return rows;
  }

  double
  number(const std::map<std::string, std::string> &row, const std::string &k)
  {
    const auto it = row.find(k);
    EXPECT_NE(it, row.end()) << "no column " << k;
    return it == row.end() ? 0. : std::stod(it->second);
  }
} // namespace

TEST(StepTiming, RowsAreTheRanksDifferencesAndMaxima)
{
  const std::string dir = "step_timing_unit." + std::to_string(n_ranks());
  if (rank() == 0)
    {
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
    }
  MPI_Barrier(MPI_COMM_WORLD);
  const std::vector<std::string> parts = {"assembly",
                                          "cells a",
                                          "coupling c prepare",
                                          "coupling c",
                                          "linear setup",
                                          "linear solve",
                                          "output"};
  StepTiming   timing(MPI_COMM_WORLD, dir + "/timing.csv", parts, false);
  const double r = rank(), n = n_ranks(), last = n - 1;

  // Rank r's cumulative counters at the end of the set-up and of two steps.
  StepTiming::Counters c0, c1, c2;
  c0.wall  = 1. + r;
  c1.wall  = c0.wall + 10. + r;
  c1.parts = {{"assembly", 4. + r},
              {"cells a", 1. + r},
              {"coupling c prepare", 0.5 + r},
              {"coupling c", 2. * (r + 1.)},
              {"linear setup", 1.},
              {"linear solve", 2.},
              {"output", 0.5}};
  c2.wall  = c1.wall + 3.;
  c2.parts = c1.parts;
  c2.parts["assembly"] += 1.;
  c2.parts["cells a"] += 0.25 * (r + 1.);
  c2.parts["linear solve"] += 1.5;

  StepRecord setup;
  setup.stage = "setup";
  timing.write_row("setup", setup, c0);
  StepRecord s1;
  s1.stage             = "press";
  s1.step              = 1;
  s1.newton_iterations = 3;
  s1.cutbacks          = 1;
  s1.linear_iterations = {5, 7, 2};
  s1.residual_history  = {1., 1e-3, 2e-7, 1e-12};
  timing.write_row("press", s1, c1);
  StepRecord s2        = s1;
  s2.step              = 2;
  s2.newton_iterations = 2;
  s2.cutbacks          = 0;
  s2.linear_iterations = {4, 9};
  s2.residual_history  = {2., 1e-4, 1e-11};
  timing.write_row("press", s2, c2);

  std::ostringstream       summary;
  const ConditionalOStream out(summary, rank() == 0);
  timing.print_stage_summary("press", out);
  if (rank() != 0)
    return;

  const auto rows = read_csv(dir + "/timing.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("stage"), "setup");
  EXPECT_DOUBLE_EQ(number(rows[0], "wall"), 1. + last);
  EXPECT_DOUBLE_EQ(number(rows[0], "other"), 1. + last);

  const auto &a = rows[1];
  EXPECT_EQ(a.at("stage"), "press");
  EXPECT_EQ(a.at("step"), "1");
  EXPECT_EQ(number(a, "newton_iterations"), 3);
  EXPECT_EQ(number(a, "linear_iterations"), 14);
  EXPECT_EQ(number(a, "max_linear_iterations"), 7);
  EXPECT_EQ(number(a, "cutbacks"), 1);
  EXPECT_DOUBLE_EQ(number(a, "wall"), 10. + last);
  EXPECT_DOUBLE_EQ(number(a, "assembly"), 4. + last);
  EXPECT_DOUBLE_EQ(number(a, "cells_a"), 1. + last);
  EXPECT_DOUBLE_EQ(number(a, "coupling_c_prepare"), 0.5 + last);
  EXPECT_DOUBLE_EQ(number(a, "coupling_c"), 2. * n);
  EXPECT_DOUBLE_EQ(number(a, "linear_solve"), 2.);
  // other = wall - (assembly + linear setup + linear solve + output)
  EXPECT_DOUBLE_EQ(number(a, "other"), (10. + last) - (4. + last + 3.5));
  // work: cells + coupling evaluation = 3 + 3 r
  EXPECT_DOUBLE_EQ(number(a, "work_max"), 3. + 3. * last);
  EXPECT_DOUBLE_EQ(number(a, "work_mean"), 3. + 1.5 * last);
  EXPECT_GT(number(a, "peak_memory_max_mb"), 1.);
  EXPECT_GE(number(a, "peak_memory_sum_mb"),
            number(a, "peak_memory_max_mb") * (n > 1 ? 1.5 : 1.));
  EXPECT_EQ(split(a.at("residuals"), ';').size(), 4u);
  EXPECT_DOUBLE_EQ(std::stod(split(a.at("residuals"), ';').back()), 1e-12);

  // The second row: only what changed since the first.
  const auto &b = rows[2];
  EXPECT_DOUBLE_EQ(number(b, "wall"), 3.);
  EXPECT_DOUBLE_EQ(number(b, "assembly"), 1.);
  EXPECT_DOUBLE_EQ(number(b, "cells_a"), 0.25 * n);
  EXPECT_DOUBLE_EQ(number(b, "coupling_c"), 0.);
  EXPECT_DOUBLE_EQ(number(b, "linear_setup"), 0.);
  EXPECT_DOUBLE_EQ(number(b, "linear_solve"), 1.5);
  EXPECT_DOUBLE_EQ(number(b, "other"), 0.5);
  EXPECT_DOUBLE_EQ(number(b, "work_max"), 0.25 * n);
  EXPECT_DOUBLE_EQ(number(b, "work_mean"), 0.25 * (n + 1.) / 2.);
  EXPECT_EQ(number(b, "linear_iterations"), 13);

  // The stage's totals: 2 steps, 5 Newton and 27 linear iterations.
  const std::string line = summary.str();
  EXPECT_NE(line.find("2 steps, 5 Newton iterations (2.5 per step), 27 "
                      "linear iterations (at most 9 per Newton iteration)"),
            std::string::npos)
    << line;
  std::ostringstream wall;
  wall << std::fixed << std::setprecision(1) << 13. + last << " s:";
  EXPECT_NE(line.find(wall.str()), std::string::npos) << line;
}

TEST(StepTiming, ARunWritesARowPerConvergedStep)
{
  const std::string out = "step_timing_run." + std::to_string(n_ranks());
  if (rank() == 0)
    std::filesystem::remove_all(out);
  MPI_Barrier(MPI_COMM_WORLD);
  {
    const std::string prm =
      "set Bodies = block\nset Loads = top\nset Stages = press\n"
      "set Step observers = history\nset Verbose = false\n"
      "set Output directory = " +
      out +
      "\n"
      "subsection Mesh\n set Type = block\n set Block size = 2, 2, 2\n"
      " set Block cells = 2, 2, 4\nend\n"
      "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n"
      "  set beta = 1\n end\nend\n"
      "subsection Load top\n set Boundary ids = 5\n set Value = 0\n"
      " set Unit = MPa\nend\n"
      "subsection Dirichlet boundary conditions\n"
      " set Fixed components = 4: xyz\nend\n"
      "subsection Stage press\n set End time = 1\n set Number of steps = 3\n"
      " set Load values = top: 0.2*xi\nend\n";
    Simulation sim(MPI_COMM_WORLD, prm, true);
    sim.run();
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() != 0)
    return;
  const auto timing  = read_csv(out + "/timing.csv");
  const auto history = read_csv(out + "/history.csv");
  ASSERT_EQ(timing.size(), 4u);
  ASSERT_EQ(history.size(), 3u);
  EXPECT_EQ(timing[0].at("stage"), "setup");
  EXPECT_GT(number(timing[0], "wall"), 0.);
  for (unsigned int i = 1; i < 4; ++i)
    {
      const auto &t = timing[i], &h = history[i - 1];
      EXPECT_EQ(t.at("stage"), "press");
      EXPECT_EQ(t.at("step"), std::to_string(i));
      const unsigned int its = number(t, "newton_iterations");
      EXPECT_GE(its, 2u);
      EXPECT_EQ(its, number(h, "newton_iterations"));
      // |R| of iteration 0 (before any solve) and after each solve; the last
      // is history.csv's residual.
      const auto residuals = split(t.at("residuals"), ';');
      ASSERT_EQ(residuals.size(), its + 1);
      EXPECT_NEAR(std::stod(residuals.back()),
                  number(h, "residual"),
                  1e-2 * number(h, "residual"));
      EXPECT_LT(std::stod(residuals.back()), 1e-6 * std::stod(residuals[0]));
      // At least one linear iteration per Newton iteration.
      EXPECT_GE(number(t, "linear_iterations"), its);
      EXPECT_GT(number(t, "wall"), 0.);
      EXPECT_GT(number(t, "assembly"), 0.);
      EXPECT_GT(number(t, "cells_block"), 0.);
      EXPECT_LE(number(t, "cells_block"), number(t, "assembly") + 1e-6);
      EXPECT_GE(number(t, "work_max"), number(t, "work_mean") - 1e-6);
      if (n_ranks() == 1)
        {
          EXPECT_LE(number(t, "assembly") + number(t, "linear_setup") +
                      number(t, "linear_solve") + number(t, "output") +
                      number(t, "other"),
                    number(t, "wall") * (1. + 1e-5) + 1e-5);
        }
    }
}
