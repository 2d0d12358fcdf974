#include <deal.II/base/utilities.h>

#include <modules/core/atomic_file.h>
#include <modules/solver/step_timing.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace evar
{
  namespace
  {
    std::string
    column(std::string name)
    {
      std::replace(name.begin(), name.end(), ' ', '_');
      return name;
    }

    double
    part(const StepTiming::Counters &c, const std::string &name)
    {
      const auto it = c.parts.find(name);
      return it == c.parts.end() ? 0. : it->second;
    }
  } // namespace

  StepTiming::StepTiming(const MPI_Comm                  comm,
                         const std::string              &file,
                         const std::vector<std::string> &parts,
                         const bool                      append)
    : comm(comm)
    , file(file)
    , parts(parts)
    , marked(true) // from zero: the first row is the set-up
  {
    if (append || Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    AtomicFile out(file);
    out << "stage,step,newton_iterations,linear_iterations,"
           "max_linear_iterations,cutbacks,wall";
    for (const auto &p : parts)
      out << ',' << column(p);
    out << ",other,work_max,work_mean,peak_memory_max_mb,peak_memory_sum_mb,"
           "residuals\n";
  }

  void
  StepTiming::mark(const Counters &now)
  {
    last   = now;
    marked = true;
  }

  void
  StepTiming::write_row(const std::string &stage,
                        const StepRecord  &r,
                        const Counters    &now)
  {
    if (!marked)
      mark(now);
    // This rank's seconds since the last row: wall, the parts; then the
    // largest over the ranks, with the peak memory (max and sum).
    std::vector<double> mine;
    mine.push_back(now.wall - last.wall);
    // This rank's work without communication: the cells and the couplings'
    // assembly (the rest of the assembly waits for the other ranks).
    double work = 0.;
    for (const auto &p : parts)
      {
        mine.push_back(part(now, p) - part(last, p));
        if (p.rfind("cells ", 0) == 0 ||
            (p.rfind("coupling ", 0) == 0 &&
             p.find(" prepare") == std::string::npos))
          work += mine.back();
      }
    mine.push_back(work);
    Utilities::System::MemoryStats memory;
    Utilities::System::get_memory_stats(memory);
    const double peak_mb = memory.VmHWM / 1024.;
    mine.push_back(peak_mb);
    std::vector<double> largest(mine.size()), sum(mine.size());
    Utilities::MPI::max(mine, comm, largest);
    Utilities::MPI::sum(mine, comm, sum);
    const double peak_sum = sum.back();
    const auto   n_ranks  = Utilities::MPI::n_mpi_processes(comm);
    // The balance of the work: the largest rank's over the ranks' mean.
    const double work_max  = largest[largest.size() - 2],
                 work_mean = sum[sum.size() - 2] / n_ranks;
    last                   = now;

    double accounted = 0.;
    for (unsigned int i = 0; i < parts.size(); ++i)
      if (parts[i] == "assembly" || parts[i] == "linear setup" ||
          parts[i] == "linear solve" || parts[i] == "output")
        accounted += largest[1 + i];
    const double other = std::max(0., largest[0] - accounted);

    unsigned int linear = 0, max_linear = 0;
    for (const auto l : r.linear_iterations)
      {
        linear += l;
        max_linear = std::max(max_linear, l);
      }

    Totals &t = totals[stage];
    if (t.seconds.empty())
      t.seconds.assign(parts.size() + 2, 0.);
    ++t.steps;
    t.newton += r.newton_iterations;
    t.linear += linear;
    t.max_linear = std::max(t.max_linear, max_linear);
    for (unsigned int i = 0; i <= parts.size(); ++i)
      t.seconds[i] += largest[i];
    t.seconds.back() += other;
    t.peak_mb = std::max(t.peak_mb, largest.back());

    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    AtomicFile out(file, AtomicFile::append);
    out << r.stage << ',' << r.step << ',' << r.newton_iterations << ','
        << linear << ',' << max_linear << ',' << r.cutbacks
        << std::setprecision(6);
    for (unsigned int i = 0; i <= parts.size(); ++i)
      out << ',' << largest[i];
    out << ',' << other << ',' << work_max << ',' << work_mean << ','
        << largest.back() << ',' << peak_sum << ',' << std::setprecision(3);
    for (unsigned int i = 0; i < r.residual_history.size(); ++i)
      out << (i > 0 ? ";" : "") << r.residual_history[i];
    out << '\n';
  }

  void
  StepTiming::print_stage_summary(const std::string        &stage,
                                  const ConditionalOStream &out) const
  {
    const auto it = totals.find(stage);
    if (it == totals.end())
      return;
    const Totals      &t = it->second;
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "  timing of stage '" << stage
         << "': " << t.steps << " steps, " << t.newton << " Newton iterations ("
         << (t.steps > 0 ? double(t.newton) / t.steps : 0.) << " per step), "
         << t.linear << " linear iterations (at most " << t.max_linear
         << " per Newton iteration); " << t.seconds[0] << " s:";
    for (unsigned int i = 0; i < parts.size(); ++i)
      if (parts[i] == "assembly" ||
          (parts[i].rfind("coupling ", 0) == 0 &&
           parts[i].find(" prepare") == std::string::npos) ||
          parts[i] == "linear setup" || parts[i] == "linear solve" ||
          parts[i] == "output")
        line << ' ' << parts[i] << ' ' << t.seconds[1 + i];
    line << ", other " << t.seconds.back();
    // The counts among the parts (not seconds).
    for (unsigned int i = 0; i < parts.size(); ++i)
      if ((parts[i] == "pattern rebuilds" ||
           parts[i].rfind("direct ", 0) == 0) &&
          t.seconds[1 + i] > 0.)
        line << ", " << std::setprecision(0) << t.seconds[1 + i] << ' '
             << parts[i] << std::setprecision(1);
    line << "; peak memory " << std::setprecision(0) << t.peak_mb
         << " MB per rank";
    out << line.str() << std::endl;
  }
} // namespace evar
