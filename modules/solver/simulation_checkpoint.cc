// Checkpoints and restart of a Simulation (doc/architecture.md, "Checkpoint
// and restart"; README "Checkpoints and restart").
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <modules/core/checkpoint.h>
#include <modules/solver/simulation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <set>
#include <sstream>

namespace evar
{
  namespace fs = std::filesystem;

  namespace
  {
    /** Fingerprint key of a stage's end time and steps: this + its name. */
    const std::string stage_key_prefix = "stage ";

    /**
     * Runs @p action on this rank; if it throws on any rank, throws on every
     * rank (the message where it failed), so that no rank waits alone in
     * the next collective call.
     */
    void
    on_every_rank(const MPI_Comm comm, const std::function<void()> &action)
    {
      std::string error;
      try
        {
          action();
        }
      catch (const std::exception &e)
        {
          error = e.what();
          if (error.empty())
            error = "unknown error";
        }
      const int failed = Utilities::MPI::max(error.empty() ? 0 : 1, comm);
      if (failed)
        throw std::runtime_error(
          error.empty() ? std::string("Checkpoint: an error on another rank.") :
                          error);
    }

    std::string
    numbered(const std::string &prefix,
             const unsigned int n,
             const unsigned int width)
    {
      std::ostringstream s;
      s << prefix << std::setw(width) << std::setfill('0') << n;
      return s.str();
    }

    /**
     * A fresh directory @p tmp (rank 0 makes it), then this rank's file
     * state_<rank>.bin in it, written by @p write. Collective.
     */
    void
    write_rank_files(const MPI_Comm                              comm,
                     const fs::path                             &tmp,
                     const DoFHandler<3>                        &dof_handler,
                     const std::function<void(CheckpointOut &)> &write)
    {
      const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
      on_every_rank(comm, [&]() {
        if (rank == 0)
          {
            fs::remove_all(tmp);
            fs::create_directories(tmp);
          }
      });
      on_every_rank(comm, [&]() {
        CheckpointOut out((tmp / numbered("state_", rank, 4)).string() + ".bin",
                          dof_handler);
        write(out);
        out.close();
      });
    }

    /** The rank files state_<r>.bin of a checkpoint (sub)directory, in rank
     * order. */
    std::vector<std::string>
    state_files(const std::string &dir)
    {
      std::vector<std::pair<unsigned int, std::string>> found;
      AssertThrow(fs::is_directory(dir),
                  ExcMessage("The checkpoint directory '" + dir +
                             "' is missing."));
      for (const auto &e : fs::directory_iterator(dir))
        {
          const std::string n = e.path().filename().string();
          if (n.rfind("state_", 0) == 0 && n.size() > 10 &&
              n.substr(n.size() - 4) == ".bin")
            found.emplace_back(std::stoul(n.substr(6, n.size() - 10)),
                               e.path().string());
        }
      std::sort(found.begin(), found.end());
      AssertThrow(!found.empty(),
                  ExcMessage("The checkpoint directory '" + dir +
                             "' has no state_<rank>.bin files."));
      std::vector<std::string> files;
      for (unsigned int r = 0; r < found.size(); ++r)
        {
          AssertThrow(found[r].first == r,
                      ExcMessage("The checkpoint directory '" + dir +
                                 "' misses the file of rank " +
                                 std::to_string(r) + "."));
          files.push_back(found[r].second);
        }
      return files;
    }

    /** Hard links (a copy where the file system has none) of every file of @p from in @p to. */
    void
    link_files(const fs::path &from, const fs::path &to)
    {
      fs::create_directories(to);
      for (const auto &e : fs::directory_iterator(from))
        if (e.is_regular_file())
          {
            std::error_code ec;
            fs::create_hard_link(e.path(), to / e.path().filename(), ec);
            if (ec)
              fs::copy_file(e.path(),
                            to / e.path().filename(),
                            fs::copy_options::overwrite_existing);
          }
    }

    /** Is @p p inside (or equal to) @p dir? */
    bool
    inside(const fs::path &p, const fs::path &dir)
    {
      const auto a = fs::weakly_canonical(p).string(),
                 b = fs::weakly_canonical(dir).string();
      return a.size() >= b.size() && a.compare(0, b.size(), b) == 0 &&
             (a.size() == b.size() || a[b.size()] == '/');
    }

    std::uintmax_t
    size_of(const fs::path &dir)
    {
      std::uintmax_t n = 0;
      for (const auto &e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file())
          n += e.file_size();
      return n;
    }

    void
    write_record(CheckpointOut &out, const StepRecord &r)
    {
      out.write(r.stage);
      out.write(r.step);
      out.write(r.time);
      out.write(r.xi);
      out.write(r.newton_iterations);
      out.write(r.residual);
      out.write(r.wall_time);
      out.write(r.hold);
      out.write(r.cutbacks);
      out.write(r.max_displacement);
      out.write(r.force_level);
      out.write(r.stabilisation_force);
      out.write(r.stabilisation_work);
      out.write(r.constrained_dofs);
      out.write(r.residual_history);
      out.write(r.linear_iterations);
    }

    StepRecord
    read_record(CheckpointIn &in)
    {
      StepRecord r;
      in.read(r.stage);
      in.read(r.step);
      in.read(r.time);
      in.read(r.xi);
      in.read(r.newton_iterations);
      in.read(r.residual);
      in.read(r.wall_time);
      in.read(r.hold);
      in.read(r.cutbacks);
      in.read(r.max_displacement);
      in.read(r.force_level);
      in.read(r.stabilisation_force);
      in.read(r.stabilisation_work);
      in.read(r.constrained_dofs);
      in.read(r.residual_history);
      in.read(r.linear_iterations);
      return r;
    }

    const char *const meta_header = "evar checkpoint";
  } // namespace

  void
  CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    prm.declare_entry(
      "Directory",
      "",
      Patterns::Anything(),
      "Where checkpoints go: checkpoint_<NNNNNN>/ (each complete or absent) and stage_starts/ "
      "(the state at each stage start, which a restart needs; checkpoints hold hard links to "
      "it). Empty (the default): no checkpoints; a SIGTERM/SIGINT then stops the run after the "
      "current step without one. Continue a run with "
      "'evar case.prm --restart <Directory>' (the newest) or '--restart <Directory>/checkpoint_<N>'.");
    prm.declare_entry("At stage ends",
                      "true",
                      Patterns::Bool(),
                      "Write a checkpoint at the end of every stage.");
    prm.declare_entry(
      "Every steps",
      "0",
      Patterns::Integer(0, 100000),
      "Write a checkpoint after every this many converged steps of the stages' step loops "
      "(not the MULF hold, relaxation and equilibrium steps of a stage end); 0: never. "
      "Range: 0..100000.");
    prm.declare_entry(
      "Keep",
      "2",
      Patterns::Integer(1, 1000),
      "How many of the newest checkpoints stay on disk (older ones are removed once a new one "
      "is complete). Range: 1..1000.");
    prm.leave_subsection();
  }

  void
  CheckpointParameters::parse_parameters(ParameterHandler  &prm,
                                         const std::string &output_directory)
  {
    prm.enter_subsection("Checkpoint");
    directory     = prm.get("Directory");
    at_stage_ends = prm.get_bool("At stage ends");
    every_steps   = prm.get_integer("Every steps");
    keep          = prm.get_integer("Keep");
    prm.leave_subsection();
    (void)output_directory;
  }

  std::vector<std::pair<std::string, std::string>>
  Simulation::fingerprint() const
  {
    const SolidSystem<3>                            &s = *solid;
    std::vector<std::pair<std::string, std::string>> f;
    const auto join = [](const std::vector<std::string> &v) {
      std::string t;
      for (const auto &x : v)
        t += (t.empty() ? "" : "; ") + x;
      return t;
    };
    std::vector<std::string> bodies, stages, couplings;
    for (const auto &name : lists.bodies)
      {
        const auto  id = body_ids.at(name);
        const auto &b  = s.body(id);
        bodies.push_back(name + " (id " + std::to_string(id) + ", " +
                         b.law_name + ", " + b.kernel_name + ")");
      }
    // The stage list by name and type; each stage's end time and step count
    // under its own key, "stage <name>", compared on restart only for the
    // stages the checkpoint has started (a stage not yet started may be
    // given other steps).
    std::vector<std::pair<std::string, std::string>> stage_steps;
    for (const auto &st : stage_list)
      {
        stages.push_back(st->settings().name + " (" + st->settings().type +
                         ")");
        std::ostringstream t;
        t << std::setprecision(17) << "end time " << st->settings().end_time
          << ", " << st->settings().n_steps << " steps";
        stage_steps.emplace_back(stage_key_prefix + st->settings().name,
                                 t.str());
      }
    for (const auto &c : lists.couplings)
      couplings.push_back(c + " (" + lists.coupling_types.at(c) + ")");
    f.emplace_back("bodies", join(bodies));
    f.emplace_back("stages", join(stages));
    f.insert(f.end(), stage_steps.begin(), stage_steps.end());
    f.emplace_back("couplings", join(couplings));
    f.emplace_back("loads", join(lists.loads));
    f.emplace_back("step observers", join(lists.observers));
    f.emplace_back("finite element degree", std::to_string(s.fe.degree));
    f.emplace_back("cells",
                   std::to_string(s.triangulation.n_global_active_cells()));
    f.emplace_back("dofs", std::to_string(s.dof_handler.n_dofs()));
    // Nodes per body and a hash of their mesh positions (rounded to 1e-9 mm),
    // summed over the nodes: neither depends on the partition.
    std::map<types::material_id, unsigned long long> count;
    std::uint64_t                                    hash = 0;
    for (const auto &n : s.nodes)
      if (n.owned)
        {
          ++count[n.body];
          std::uint64_t h   = 1469598103934665603ull;
          const auto    mix = [&h](const long long v) {
            for (unsigned int b = 0; b < 8; ++b)
              {
                h ^= static_cast<std::uint64_t>((v >> (8 * b)) & 0xff);
                h *= 1099511628211ull;
              }
          };
          for (unsigned int d = 0; d < 3; ++d)
            mix(std::llround(n.mesh_position[d] * 1e9));
          mix(n.body);
          hash += h;
        }
    std::uint64_t total_hash = 0;
    MPI_Allreduce(
      &hash, &total_hash, 1, MPI_UINT64_T, MPI_SUM, mpi_communicator);
    std::vector<std::string> per_body;
    for (const auto &name : lists.bodies)
      {
        const auto id = body_ids.at(name);
        per_body.push_back(
          name + " " +
          std::to_string(Utilities::MPI::sum(
            count.count(id) ? count.at(id) : 0ull, mpi_communicator)));
      }
    f.emplace_back("nodes per body", join(per_body));
    std::ostringstream h;
    h << std::hex << std::setw(16) << std::setfill('0') << total_hash;
    f.emplace_back("node position hash", h.str());
    return f;
  }

  void
  Simulation::save_simulation_state(CheckpointOut &out) const
  {
    out.write(current_time);
    out.write(scales.residual);
    out.write(scales.increment);
    out.write(scales.previous_increment);
    out.write(predictor_dxi);
    if (predictor_dxi > 0.)
      out.write_vector(predictor_motion);
    out.write(published_results);
    std::vector<std::pair<bool, double>> held;
    for (const auto &v : held_load_values)
      held.emplace_back(v.has_value(), v.value_or(0.));
    out.write(held);
    out.write(current_load_values);
    out.write(static_cast<unsigned int>(records.size()));
    for (const auto &r : records)
      write_record(out, r);
    solid->save_checkpoint(out);
  }

  void
  Simulation::load_simulation_state(CheckpointIn &in)
  {
    in.read(current_time);
    in.read(scales.residual);
    in.read(scales.increment);
    in.read(scales.previous_increment);
    in.read(predictor_dxi);
    if (predictor_dxi > 0.)
      {
        predictor_motion.reinit(solid->locally_owned_dofs, mpi_communicator);
        in.read_vector(predictor_motion);
      }
    in.read(published_results);
    std::vector<std::pair<bool, double>> held;
    in.read(held);
    AssertThrow(held.size() == held_load_values.size(),
                ExcMessage("The checkpoint has other loads."));
    for (unsigned int l = 0; l < held.size(); ++l)
      held_load_values[l] =
        held[l].first ? std::optional<double>(held[l].second) : std::nullopt;
    in.read(current_load_values);
    const auto n = in.read<unsigned int>();
    records.clear();
    for (unsigned int i = 0; i < n; ++i)
      records.push_back(read_record(in));
    solid->load_checkpoint(in);
  }

  void
  Simulation::save_stage_start(const unsigned int index)
  {
    if (checkpoint_parameters.directory.empty())
      return;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const fs::path root =
      fs::path(checkpoint_parameters.directory) / "stage_starts";
    const fs::path dir = root / numbered("stage_", index, 2);
    const fs::path tmp = root / numbered(".partial_stage_", index, 2);
    write_rank_files(mpi_communicator,
                     tmp,
                     solid->dof_handler,
                     [&](CheckpointOut &out) { save_simulation_state(out); });
    on_every_rank(mpi_communicator, [&]() {
      if (rank == 0)
        {
          fs::remove_all(dir);
          fs::rename(tmp, dir);
        }
    });
    stage_start_dirs[index] = dir.string();
  }

  std::string
  Simulation::write_checkpoint(const bool in_stage)
  {
    Timer              clock(mpi_communicator, true);
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    ++checkpoint_counter;
    const fs::path root  = checkpoint_parameters.directory;
    const fs::path name  = numbered("checkpoint_", checkpoint_counter, 6);
    const fs::path tmp   = root / (".partial_" + name.string());
    const fs::path final = root / name;
    const auto     print = fingerprint(); // collective
    write_rank_files(mpi_communicator,
                     tmp,
                     solid->dof_handler,
                     [&](CheckpointOut &out) {
                       out.write(in_stage);
                       out.write(current_stage);
                       out.write(next_stage);
                       out.write(progress.t_begin);
                       out.write(progress.dt);
                       out.write(progress.step);
                       out.write(progress.cutbacks);
                       out.write(checkpoint_counter);
                       for (unsigned int j = 0; j < next_stage; ++j)
                         stage_list[j]->save_checkpoint(out);
                       save_simulation_state(out);
                       for (const auto &o : observers)
                         o->save_checkpoint(out);
                     });
    std::uintmax_t own_bytes = 0, start_bytes = 0;
    on_every_rank(mpi_communicator, [&]() {
      if (rank != 0)
        return;
      for (unsigned int j = 0; j < next_stage; ++j)
        {
          AssertThrow(stage_start_dirs.count(j),
                      ExcMessage("Checkpoint: the start state of stage " +
                                 std::to_string(j) + " is missing."));
          link_files(stage_start_dirs.at(j),
                     tmp / numbered("stage_start_", j, 2));
        }
      // The CSV and .pvd files of the output directory, so that a restart
      // continues them from this step.
      if (fs::is_directory(output.directory))
        for (auto it = fs::recursive_directory_iterator(output.directory);
             it != fs::recursive_directory_iterator();
             ++it)
          {
            if (it->is_directory() && inside(it->path(), root))
              {
                it.disable_recursion_pending();
                continue;
              }
            const auto ext = it->path().extension().string();
            if (it->is_regular_file() && (ext == ".csv" || ext == ".pvd"))
              {
                const fs::path target =
                  tmp / "output" / fs::relative(it->path(), output.directory);
                fs::create_directories(target.parent_path());
                fs::copy_file(it->path(),
                              target,
                              fs::copy_options::overwrite_existing);
              }
          }
      {
        std::ofstream meta(tmp / "meta.txt");
        meta << meta_header << '\n'
             << "format = " << checkpoint_format_version << '\n';
        for (const auto &p : print)
          meta << p.first << " = " << p.second << '\n';
        meta << "ranks = " << Utilities::MPI::n_mpi_processes(mpi_communicator)
             << '\n'
             << "stages started = " << next_stage << '\n';
        std::ostringstream where;
        where << std::setprecision(12) << "stage '"
              << stage_list[current_stage]->settings().name << "' "
              << (in_stage ? "after step " + std::to_string(progress.step) :
                             std::string("at its end"))
              << ", t = " << current_time;
        meta << "position = " << where.str() << '\n';
        meta.close();
        AssertThrow(meta.good(),
                    ExcMessage("Cannot write " + (tmp / "meta.txt").string() +
                               "."));
      }
      for (const auto &e : fs::directory_iterator(tmp))
        if (e.is_regular_file())
          own_bytes += e.file_size();
      for (unsigned int j = 0; j < next_stage; ++j)
        start_bytes += size_of(tmp / numbered("stage_start_", j, 2));
      fs::remove_all(final); // a checkpoint of a run that went further than the
                             // one restarted
      fs::rename(tmp, final);
      // The newest 'Keep' checkpoints stay.
      std::vector<fs::path> all;
      for (const auto &e : fs::directory_iterator(root))
        if (e.is_directory() &&
            e.path().filename().string().rfind("checkpoint_", 0) == 0)
          all.push_back(e.path());
      std::sort(all.begin(), all.end());
      for (unsigned int i = 0; i + checkpoint_parameters.keep < all.size(); ++i)
        fs::remove_all(all[i]);
    });
    clock.stop();
    steps_since_checkpoint = 0;
    last_checkpoint        = final.string();
    pcout << "  checkpoint " << final.string() << ": " << std::setprecision(3)
          << own_bytes / 1048576. << " MB (" << start_bytes / 1048576.
          << " MB more of stage starts, hard links) in " << clock.wall_time()
          << " s" << std::setprecision(6) << std::endl;
    return final.string();
  }

  void
  Simulation::restart_from(const std::string &directory)
  {
    setup();
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    // The checkpoint itself, or the newest in a directory of them.
    fs::path   ck              = directory;
    const bool given_directory = !checkpoint_parameters.directory.empty();
    if (!fs::exists(ck / "meta.txt"))
      {
        AssertThrow(fs::is_directory(ck),
                    ExcMessage("--restart " + directory +
                               ": no such directory."));
        std::vector<fs::path> all;
        for (const auto &e : fs::directory_iterator(ck))
          if (e.is_directory() &&
              e.path().filename().string().rfind("checkpoint_", 0) == 0 &&
              fs::exists(e.path() / "meta.txt"))
            all.push_back(e.path());
        AssertThrow(!all.empty(),
                    ExcMessage(
                      "--restart " + directory +
                      ": neither a checkpoint (meta.txt) nor a directory with "
                      "checkpoint_<N> directories in it."));
        std::sort(all.begin(), all.end());
        ck = all.back();
      }
    // Version and fingerprint.
    std::map<std::string, std::string> meta;
    {
      std::ifstream in(ck / "meta.txt");
      std::string   line;
      AssertThrow(std::getline(in, line) && line == meta_header,
                  ExcMessage("'" + (ck / "meta.txt").string() +
                             "' is not an evar checkpoint."));
      while (std::getline(in, line))
        {
          const auto eq = line.find(" = ");
          if (eq != std::string::npos)
            meta[line.substr(0, eq)] = line.substr(eq + 3);
        }
    }
    AssertThrow(meta["format"] == std::to_string(checkpoint_format_version),
                ExcMessage("The checkpoint '" + ck.string() + "' has format " +
                           meta["format"] + "; this evar reads format " +
                           std::to_string(checkpoint_format_version) + "."));
    // A stage the checkpoint has not started may differ in its end time and
    // steps (its key "stage <name>"); without "stages started" (an older
    // checkpoint) every stage counts as started.
    std::set<std::string> not_started;
    if (meta.count("stages started"))
      for (unsigned int j = std::stoul(meta["stages started"]);
           j < stage_list.size();
           ++j)
        not_started.insert(stage_key_prefix + stage_list[j]->settings().name);
    std::string differences;
    for (const auto &p : fingerprint())
      if (meta[p.first] != p.second && not_started.count(p.first) == 0)
        differences += "\n  " + p.first + ": checkpoint '" + meta[p.first] +
                       "', this case '" + p.second + "'";
    AssertThrow(
      differences.empty(),
      ExcMessage("The checkpoint '" + ck.string() +
                 "' was written for another case; what differs:" + differences +
                 "\nRestart with the parameter file it was written with."));

    CheckpointIn in(state_files(ck.string()), solid->dof_handler);
    const bool   in_stage = in.read<bool>();
    unsigned int stage_at = 0, stages_started = 0;
    in.read(stage_at);
    in.read(stages_started);
    StageProgress saved;
    in.read(saved.t_begin);
    in.read(saved.dt);
    in.read(saved.step);
    in.read(saved.cutbacks);
    in.read(checkpoint_counter);

    // Replay every stage start at the state it started from, so that each
    // stage (and every later stage that reads it) has what start() built,
    // then its own state as of the checkpoint.
    const bool quiet = pcout.is_active();
    pcout.set_condition(false);
    for (unsigned int j = 0; j < stages_started; ++j)
      {
        const std::string start =
          (ck / numbered("stage_start_", j, 2)).string();
        {
          CheckpointIn s(state_files(start), solid->dof_handler);
          load_simulation_state(s);
        }
        current_stage = j;
        next_stage    = j + 1;
        begin_stage(j);
        stage_list[j]->load_checkpoint(in);
      }
    if (!in_stage)
      held_targets.clear();
    load_simulation_state(in);
    current_stage = stage_at;
    next_stage    = stages_started;
    progress      = saved;
    if (in_stage)
      for (const auto &o : observers)
        o->stage_start(*stage_list[current_stage]);
    for (const auto &o : observers)
      o->load_checkpoint(in);
    pcout.set_condition(quiet);

    // The output files as they were, and the stage starts where this run's
    // checkpoints find them: 'Checkpoint/Directory', or where the checkpoint
    // is.
    if (!given_directory)
      checkpoint_parameters.directory = ck.parent_path().string();
    const fs::path root =
      fs::path(checkpoint_parameters.directory) / "stage_starts";
    on_every_rank(mpi_communicator, [&]() {
      if (rank != 0)
        return;
      const fs::path saved_output = ck / "output";
      if (fs::is_directory(saved_output))
        for (const auto &e : fs::recursive_directory_iterator(saved_output))
          if (e.is_regular_file())
            {
              const fs::path target = fs::path(output.directory) /
                                      fs::relative(e.path(), saved_output);
              fs::create_directories(target.parent_path());
              const fs::path t = target.string() + ".tmp";
              fs::copy_file(e.path(), t, fs::copy_options::overwrite_existing);
              fs::rename(t, target);
            }
      for (unsigned int j = 0; j < stages_started; ++j)
        {
          const fs::path dir = root / numbered("stage_", j, 2);
          const fs::path tmp = root / numbered(".partial_stage_", j, 2);
          fs::remove_all(tmp);
          link_files(ck / numbered("stage_start_", j, 2), tmp);
          fs::remove_all(dir);
          fs::rename(tmp, dir);
        }
    });
    for (unsigned int j = 0; j < stages_started; ++j)
      stage_start_dirs[j] = (root / numbered("stage_", j, 2)).string();

    resume_in_stage = in_stage;
    // The run's clock continues from the checkpoint's last record; the step
    // timing counted this process's set-up on the clock before the shift, so
    // its next row covers the set-up, not the original run's time as well.
    const double offset = (records.empty() ? 0. : records.back().wall_time) -
                          wall_timer.wall_time();
    if (step_timing)
      step_timing->shift_clock(offset - wall_time_offset);
    wall_time_offset = offset;
    last_checkpoint  = ck.string();
    std::ostringstream where;
    where << "stage '" << stage_list[current_stage]->settings().name << "' "
          << (in_stage ? "after step " + std::to_string(progress.step) :
                         std::string("at its end"))
          << ", t = " << current_time;
    pcout << "evar: restart from " << ck.string() << " (" << where.str()
          << ", written on " << meta["ranks"] << " ranks, read from "
          << in.n_files() << " file" << (in.n_files() > 1 ? "s" : "")
          << " on rank 0)" << std::endl;
  }
} // namespace evar
