#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/solver_control.h>

#include <modules/material_field_provider.h>
#include <modules/parameter_tools.h>
#include <modules/simulation.h>
#include <modules/coupling_factory.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>

namespace evar
{
  namespace
  {
    void
    declare_lists(ParameterHandler &prm)
    {
      prm.declare_entry("Bodies", "body", Patterns::List(Patterns::Anything()),
                        "Names of the bodies; each has a subsection 'Body <name>'.");
      prm.declare_entry("Loads", "", Patterns::List(Patterns::Anything()),
                        "Names of the boundary loads; each has a subsection 'Load <name>'.");
      prm.declare_entry("Stages", "load", Patterns::List(Patterns::Anything()),
                        "Names of the stages, run in this order; each has a subsection 'Stage <name>'.");
      prm.declare_entry("Couplings", "", Patterns::List(Patterns::Anything()),
                        "Names of the couplings between bodies (mortar tying, contact); each has a "
                        "subsection 'Coupling <name>'.");
    }

    void
    parse_text_or_file(ParameterHandler &prm, const std::string &source, const bool is_text,
                       const bool skip_undefined)
    {
      if (!is_text)
        {
          if (skip_undefined)
            {
              std::ifstream in(source);
              AssertThrow(in.good(),
                          ExcMessage("Cannot open the parameter file '" + source +
                                     "': check the path (relative to the current directory)."));
              prm.parse_input(source, "", true, false);
            }
          else
            parse_parameter_file(prm, source);
        }
      else
        {
          try
            {
              prm.parse_input_from_string(source, "", skip_undefined);
            }
          catch (const ExceptionBase &e)
            {
              std::ostringstream msg;
              e.print_info(msg);
              AssertThrow(false, ExcMessage("Invalid parameters:\n" + msg.str()));
            }
        }
    }
  } // namespace

  Simulation::Simulation(const MPI_Comm comm, const std::string &source, const bool is_text)
    : mpi_communicator(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , timer(comm, pcout, TimerOutput::never, TimerOutput::wall_times)
  {
    {
      ParameterHandler lists;
      declare_lists(lists);
      parse_text_or_file(lists, source, is_text, true);
      body_names  = get_names(lists, "Bodies");
      load_names  = get_names(lists, "Loads");
      stage_names = get_names(lists, "Stages");
      coupling_names = get_names(lists, "Couplings");
    }
    AssertThrow(!body_names.empty(), ExcMessage("'Bodies' is empty: name at least one body."));
    declare_parameters(prm, body_names, load_names, stage_names, coupling_names);
    parse_text_or_file(prm, source, is_text, false);

    output_directory = prm.get("Output directory");
    output_interval  = prm.get_integer("Output interval");
    verbose          = prm.get_bool("Verbose");
    mesh.parse_parameters(prm);
    dirichlet.parse_parameters(prm);
    linear_solver.parse_parameters(prm);

    prm.enter_subsection("Nonlinear solver");
    max_newton_iterations = prm.get_integer("Maximum iterations");
    residual_tolerance    = prm.get_double("Relative residual tolerance");
    increment_tolerance   = prm.get_double("Relative increment tolerance");
    absolute_tolerance    = prm.get_double("Absolute residual tolerance");
    max_cutbacks          = prm.get_integer("Maximum cutbacks");
    prm.leave_subsection();

    for (const auto &name : load_names)
      {
        prm.enter_subsection("Load " + name);
        loads.emplace_back();
        loads.back().parse_parameters(prm, name);
        prm.leave_subsection();
      }

    std::map<std::string, types::material_id> body_id;
    for (const auto &name : body_names)
      {
        prm.enter_subsection("Body " + name);
        body_id[name] = prm.get_integer("Material id");
        prm.leave_subsection();
      }

    double previous_end = 0.;
    for (const auto &name : stage_names)
      {
        prm.enter_subsection("Stage " + name);
        StageParameters s;
        s.name     = name;
        s.type     = prm.get("Type");
        s.end_time = prm.get_double("End time");
        s.n_steps  = prm.get_integer("Number of steps");
        for (const auto &b : get_names(prm, "Prestressed bodies"))
          {
            AssertThrow(body_id.count(b),
                        ExcMessage("Stage " + name + "/Prestressed bodies: '" + b +
                                   "' is not one of the 'Bodies'."));
            s.prestressed_bodies.insert(body_id[b]);
          }
        s.max_hold_steps      = prm.get_integer("Maximum hold steps");
        s.prestress_tolerance = prm.get_double("Prestress displacement tolerance");
        prm.leave_subsection();
        AssertThrow(s.end_time > previous_end,
                    ExcMessage("Stage " + name + "/End time (" + std::to_string(s.end_time) +
                               ") must be larger than the end time of the stage before (" +
                               std::to_string(previous_end) + "): pseudo-time runs forward."));
        AssertThrow(s.type != "prestress" || !s.prestressed_bodies.empty(),
                    ExcMessage("Stage " + name + " is a prestress stage but names no 'Prestressed bodies'."));
        previous_end = s.end_time;
        stage_list.push_back(s);
      }
  }

  void
  Simulation::declare_parameters(ParameterHandler &              prm,
                                 const std::vector<std::string> &bodies,
                                 const std::vector<std::string> &loads,
                                 const std::vector<std::string> &stages,
                                 const std::vector<std::string> &couplings)
  {
    declare_lists(prm);
    for (const auto &name : couplings)
      {
        prm.enter_subsection("Coupling " + name);
        CouplingFactory<3>::declare_parameters(prm);
        prm.leave_subsection();
      }
    prm.declare_entry("Output directory", "output", Patterns::Anything(),
                      "Directory of solution.pvd, the .pvtu/.vtu files and history.csv "
                      "(relative to the current directory); created if missing.");
    prm.declare_entry("Output interval", "1", Patterns::Integer(0),
                      "Write fields every this many converged steps (0: never; the last step of "
                      "each stage is always written unless 0). Range: >= 0.");
    prm.declare_entry("Finite element degree", "1", Patterns::Integer(1, 3),
                      "Polynomial degree of the FE_Q displacement. Range: 1..3.");
    prm.declare_entry("Verbose", "true", Patterns::Bool(),
                      "Print a line per Newton iteration (rank 0).");

    MeshGenerator::declare_parameters(prm);
    DirichletConditions::declare_parameters(prm);
    LinearSolver::declare_parameters(prm);

    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry("Maximum iterations", "20", Patterns::Integer(1),
                      "Newton iterations per step before the step counts as failed and is cut "
                      "back. Range: >= 1.");
    prm.declare_entry("Relative residual tolerance", "1e-9", Patterns::Double(0., 1.),
                      "Convergence: |R| <= tol |R|_ref, |R|_ref the largest residual norm of the "
                      "step's iterations (the first one unless a prescribed displacement makes a "
                      "later one larger) or of any earlier step of the run, whichever is larger "
                      "(a step starting near equilibrium is not driven into round-off). "
                      "Dimensionless. Range: (0, 1).");
    prm.declare_entry("Relative increment tolerance", "1e-9", Patterns::Double(0., 1.),
                      "Convergence also needs |du| <= tol |du|_ref, |du|_ref the largest "
                      "increment of the step or of any earlier step of the run. With the increment "
                      "converged, a residual below 1000 x the residual tolerance that no longer "
                      "halves counts as converged (round-off floor of near-incompressible bodies). "
                      "Dimensionless. Range: (0, 1).");
    prm.declare_entry("Absolute residual tolerance", "1e-12", Patterns::Double(0.),
                      "A residual norm below this counts as converged regardless of the relative "
                      "tests (unloaded steps). Units: N. Range: >= 0.");
    prm.declare_entry("Maximum cutbacks", "5", Patterns::Integer(0, 30),
                      "How often a failed step is halved before the run stops. Range: 0..30.");
    prm.leave_subsection();

    for (const auto &b : bodies)
      {
        prm.enter_subsection("Body " + b);
        prm.declare_entry("Material id", "0", Patterns::Integer(0, 254),
                          "Material id of the body's cells in the mesh. Range: 0..254.");
        prm.declare_entry("Material law", "neo-Hooke",
                          Patterns::Selection(MaterialLawFactory<3>::pattern_names()),
                          "Constitutive law of the body (its parameters: subsection of the same name).");
        prm.declare_entry("Element technology", "displacement",
                          Patterns::Selection(CellKernelFactory<3>::pattern_names()),
                          "Element kernel of the body's cells.");
        prm.declare_entry("Field providers", "", Patterns::List(Patterns::Anything()),
                          "Material field providers applied in this order at set-up (fibres, "
                          "diameter, blend weight, ILT depth, Hounsfield; METHOD section 3); each "
                          "reads subsection 'Field provider <name>'. Registered: centreline, csv.");
        MaterialFieldProviderFactory::declare_parameters(prm);
        MaterialLawFactory<3>::declare_parameters(prm);
        prm.leave_subsection();
      }
    for (const auto &l : loads)
      {
        prm.enter_subsection("Load " + l);
        BoundaryLoad::declare_parameters(prm);
        prm.leave_subsection();
      }
    for (const auto &s : stages)
      {
        prm.enter_subsection("Stage " + s);
        prm.declare_entry("Type", "equilibrium", Patterns::Selection("equilibrium|prestress"),
                          "'equilibrium': load stepping. 'prestress': MULF on the 'Prestressed "
                          "bodies' (METHOD 4.1).");
        prm.declare_entry("End time", "1.0", Patterns::Double(),
                          "Pseudo-time at the end of the stage; the stage starts where the one "
                          "before ended (the first at 0). Loads are functions of this time.");
        prm.declare_entry("Number of steps", "1", Patterns::Integer(1),
                          "Equal pseudo-time steps of the stage (before cutbacks). Range: >= 1.");
        prm.declare_entry("Prestressed bodies", "", Patterns::List(Patterns::Anything()),
                          "Prestress stage: names of the bodies whose deformation is folded into F_p.");
        prm.declare_entry("Maximum hold steps", "20", Patterns::Integer(0),
                          "Prestress stage: extra steps at the final load, each followed by a fold, "
                          "until the step's displacement is below the tolerance. Range: >= 0.");
        prm.declare_entry("Prestress displacement tolerance", "1e-10", Patterns::Double(0.),
                          "Prestress stage: stop holding when max |u| of a hold step is below this. "
                          "Units: mm. Range: >= 0.");
        prm.leave_subsection();
      }
  }

  void
  Simulation::setup()
  {
    if (is_set_up)
      return;
    TimerOutput::Scope t(timer, "setup");
    const unsigned int degree = prm.get_integer("Finite element degree");
    solid = std::make_unique<SolidSystem<3>>(mpi_communicator, degree);
    if (mesh_builder)
      mesh_builder(solid->triangulation);
    else
      mesh.create(solid->triangulation);
    for (const auto &name : body_names)
      {
        prm.enter_subsection("Body " + name);
        Body<3> b;
        b.name        = name;
        b.id          = prm.get_integer("Material id");
        b.law_name    = prm.get("Material law");
        b.kernel_name = prm.get("Element technology");
        b.law         = MaterialLawFactory<3>::create(b.law_name, prm);
        b.law_ad      = MaterialLawFactory<3>::create_ad(b.law_name, prm);
        b.kernel      = CellKernelFactory<3>::create(b.kernel_name);
        prm.leave_subsection();
        solid->add_body(std::move(b));
      }
    for (const auto &name : coupling_names)
      {
        prm.enter_subsection("Coupling " + name);
        solid->couplings.push_back(CouplingFactory<3>::create(prm));
        solid->couplings.back()->name = name;
        prm.leave_subsection();
      }
    solid->setup();
    for (const auto &name : body_names)
      {
        prm.enter_subsection("Body " + name);
        const auto providers = get_names(prm, "Field providers");
        if (!providers.empty())
          {
            const auto provider = MaterialFieldProviderFactory::create(providers, prm);
            solid->set_material_fields(prm.get_integer("Material id"),
                                       [&](const Point<3> &X, MaterialPointFields<3> &f) {
                                         provider->fill(X, f);
                                       });
          }
        prm.leave_subsection();
      }
    output = std::make_unique<OutputWriter>(output_directory);
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::filesystem::create_directories(output_directory);
        std::ofstream h(output_directory + "/history.csv");
        h << "stage,step,time,newton_iterations,residual,wall_time,cutbacks,max_displacement\n";
      }
    pcout << "evar: " << solid->triangulation.n_global_active_cells() << " cells, "
          << solid->dof_handler.n_dofs() << " dofs, "
          << Utilities::MPI::n_mpi_processes(mpi_communicator) << " MPI ranks" << std::endl;
    is_set_up = true;
  }

  StepRecord
  Simulation::newton(const double t)
  {
    SolidSystem<3> &s = *solid;
    std::map<types::global_dof_index, double> targets;
    dirichlet.collect(t, s.reference_mapping(), s.dof_handler, targets);
    if (constraint_provider)
      constraint_provider(t, targets);

    AffineConstraints<double> zero_constraints(s.locally_relevant_dofs);
    for (const auto &c : targets)
      zero_constraints.add_line(c.first);
    zero_constraints.close();

    StepRecord r;
    r.time = t;
    TrilinosWrappers::MPI::Vector du(s.locally_owned_dofs, mpi_communicator);
    TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, mpi_communicator);
    // A step that starts near equilibrium (a MULF hold step, a tiny load
    // increment) must not demand a residual below round-off: the reference
    // is also never smaller than the largest residual of the run so far.
    double residual_ref = residual_scale, increment_ref = increment_scale, last_increment = 0.;

    for (unsigned int it = 0;; ++it)
      {
        AffineConstraints<double> constraints(s.locally_relevant_dofs);
        double                    gap = 0.;
        for (const auto &c : targets)
          {
            constraints.add_line(c.first);
            const double g = c.second - s.solution[c.first];
            constraints.set_inhomogeneity(c.first, g);
            gap = std::max(gap, std::abs(g));
          }
        constraints.close();
        gap = Utilities::MPI::max(gap, mpi_communicator);

        bool ok;
        {
          TimerOutput::Scope ts(timer, "assembly");
          ok = s.assemble(t, loads, constraints, zero_constraints, true);
        }
        if (!ok)
          throw NewtonFailure("an element inverted (det F <= 0) in Newton iteration " +
                              std::to_string(it));
        const double res = s.residual.l2_norm();
        if (!std::isfinite(res))
          throw NewtonFailure("the residual is not a number in Newton iteration " + std::to_string(it));
        residual_ref = std::max(residual_ref, res);
        r.residual_history.push_back(res);
        r.residual = res;

        // Round-off floor: near-incompressible bodies carry internal forces of
        // order K * volume strain, so |R| can stall at eps times those, above
        // the relative tolerance. Once the increment has converged, a residual
        // below 1000 x the tolerance that no longer halves counts as converged.
        const double previous_res = r.residual_history.size() > 1 ?
                                      r.residual_history[r.residual_history.size() - 2] :
                                      std::numeric_limits<double>::max();
        const bool stalled_at_round_off =
          res <= 1e3 * residual_tolerance * residual_ref && res > 0.5 * previous_res;
        const bool residual_ok =
          res <= std::max(residual_tolerance * residual_ref, absolute_tolerance) || stalled_at_round_off;
        const bool increment_ok =
          (it == 0) ? res <= absolute_tolerance : last_increment <= increment_tolerance * increment_ref;
        const bool constraints_ok = gap <= 1e-14 * (1. + s.max_displacement());
        if (verbose)
          pcout << "    it " << std::setw(2) << it << "  |R| " << std::scientific
                << std::setprecision(3) << res << "  |R|/|R|ref " << (residual_ref > 0 ? res / residual_ref : 0.)
                << "  |du| " << last_increment << std::defaultfloat << std::endl;
        if (residual_ok && increment_ok && constraints_ok)
          {
            r.newton_iterations = it;
            residual_scale      = std::max(residual_scale, residual_ref);
            increment_scale     = std::max(increment_scale, increment_ref);
            return r;
          }
        if (it == max_newton_iterations)
          throw NewtonFailure("Newton did not converge in " + std::to_string(max_newton_iterations) +
                              " iterations (|R| = " + std::to_string(res) + ")");

        du = 0.;
        try
          {
            TimerOutput::Scope ts(timer, "linear solve");
            const LinearSolveInfo info = linear_solver.solve(s, s.system_matrix, du, s.system_rhs);
            r.linear_iterations.push_back(info.iterations);
          }
        catch (const SolverControl::NoConvergence &e)
          {
            throw NewtonFailure("the linear solver did not converge (" + std::to_string(e.last_step) +
                                " iterations, residual " + std::to_string(e.last_residual) + ")");
          }
        constraints.distribute(du);
        last_increment = du.l2_norm();
        if (!std::isfinite(last_increment))
          throw NewtonFailure("the Newton increment is not a number");
        increment_ref = std::max(increment_ref, last_increment);
        u = s.solution;
        u += du;
        s.set_solution(u);
      }
  }

  void
  Simulation::write_history_row(const StepRecord &r)
  {
    if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;
    std::ofstream h(output_directory + "/history.csv", std::ios::app);
    h << r.stage << ',' << r.step << ',' << std::setprecision(12) << r.time << ','
      << r.newton_iterations << ',' << r.residual << ',' << r.wall_time << ',' << r.cutbacks << ','
      << r.max_displacement << '\n';
  }

  void
  Simulation::converged_step(StepRecord &r)
  {
    r.wall_time        = wall_timer.wall_time();
    r.max_displacement = solid->max_displacement();
    records.push_back(r);
    write_history_row(r);
    solid->commit_couplings();
    for (const auto &c : solid->couplings)
      {
        const std::string line = c->report(*solid);
        if (!line.empty())
          pcout << "    " << c->name << ": " << line << std::endl;
      }
    for (const auto &obs : step_observers)
      obs(r);
  }

  void
  Simulation::run_stage(const StageParameters &stage)
  {
    setup();
    SolidSystem<3> &   s        = *solid;
    const double       t_begin  = current_time;
    const double       dt_nominal = (stage.end_time - t_begin) / stage.n_steps;
    double             dt       = dt_nominal;
    unsigned int       step     = 0;
    TrilinosWrappers::MPI::Vector u_old(s.locally_owned_dofs, mpi_communicator);
    const auto write_fields = [&](const double t, const bool last) {
      if (output_interval > 0 && (last || step % output_interval == 0))
        {
          TimerOutput::Scope ts(timer, "output");
          output->write(s, t);
        }
    };

    pcout << "Stage '" << stage.name << "' (" << stage.type << "): t = " << t_begin << " -> "
          << stage.end_time << " in " << stage.n_steps << " steps" << std::endl;
    const double eps = 1e-12 * std::max(1., std::abs(stage.end_time));
    unsigned int cutbacks = 0;
    while (current_time < stage.end_time - eps)
      {
        const double t_new = std::min(current_time + dt, stage.end_time);
        u_old              = s.solution;
        pcout << "  step " << step + 1 << "  t = " << t_new << std::endl;
        try
          {
            StepRecord r = newton(t_new);
            r.stage      = stage.name;
            r.step       = ++step;
            r.cutbacks   = cutbacks;
            current_time = t_new;
            converged_step(r); // before the fold: history shows the step's max |u|
            if (stage.type == "prestress")
              {
                s.fold_prestress(stage.prestressed_bodies);
                s.commit_couplings(); // the fold moved the prestressed bodies back
              }
            write_fields(current_time, current_time >= stage.end_time - eps);
            cutbacks = 0;
            dt       = std::min(dt_nominal, 2. * dt);
          }
        catch (const NewtonFailure &failure)
          {
            s.set_solution(u_old);
            ++cutbacks;
            AssertThrow(cutbacks <= max_cutbacks,
                        ExcMessage("Stage '" + stage.name + "': the step to t = " +
                                   std::to_string(t_new) + " failed: " + failure.what() + ", after " +
                                   std::to_string(max_cutbacks) + " cutbacks (step " +
                                   std::to_string(dt) + "). The last converged state (t = " +
                                   std::to_string(current_time) + ") is in '" + output_directory +
                                   "'. Try more steps, a smaller load, or check the boundary conditions."));
            dt *= 0.5;
            pcout << "  cutback " << cutbacks << ": " << failure.what() << "; step halved to " << dt
                  << std::endl;
          }
      }

    if (stage.type == "prestress")
      for (unsigned int h = 0; h < stage.max_hold_steps; ++h)
        {
          StepRecord r = newton(current_time);
          const double u_max = s.max_displacement();
          r.stage            = stage.name + " hold";
          r.step             = ++step;
          converged_step(r);
          s.fold_prestress(stage.prestressed_bodies);
          pcout << "  MULF hold " << h + 1 << ": max |u| = " << u_max << " mm" << std::endl;
          if (u_max <= stage.prestress_tolerance)
            break;
          AssertThrow(h + 1 < stage.max_hold_steps,
                      ExcMessage("Stage '" + stage.name + "': MULF did not reach the prestress "
                                 "displacement tolerance in 'Maximum hold steps' (max |u| = " +
                                 std::to_string(u_max) + " mm)."));
        }
  }

  void
  Simulation::run()
  {
    setup();
    // The initial state, so that a run whose first step fails still leaves output.
    if (output_interval > 0 && records.empty())
      {
        TimerOutput::Scope ts(timer, "output");
        output->write(*solid, current_time);
      }
    for (const auto &stage : stage_list)
      run_stage(stage);
    if (verbose)
      timer.print_wall_time_statistics(mpi_communicator);
  }
} // namespace evar
