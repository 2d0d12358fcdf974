#include <deal.II/base/mpi.h>

#include <deal.II/lac/solver_control.h>

#include <modules/solver/newton_solver.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace evar
{
  void
  NewtonParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry(
      "Maximum iterations",
      "20",
      Patterns::Integer(1),
      "Newton iterations per step before the step counts as failed and is cut "
      "back. Range: >= 1.");
    prm.declare_entry(
      "Relative residual tolerance",
      "1e-9",
      Patterns::Double(0., 1.),
      "Convergence: |R| <= tol |R|_ref, |R|_ref the largest of: the residual norms "
      "of the step's iterations and of the earlier steps of the same stage, and the "
      "force level of the current state (the norm of the element force vectors "
      "before assembly), so that a step starting near equilibrium under load (a "
      "stage after MULF) is not driven into round-off. Dimensionless. Range: (0, 1).");
    prm.declare_entry(
      "Relative increment tolerance",
      "1e-9",
      Patterns::Double(0., 1.),
      "Convergence also needs |du| <= tol |du|_ref, |du|_ref the largest "
      "increment of the step or of any earlier step of the same stage. With the "
      "increment converged, a residual below 1000 x the residual tolerance that no "
      "longer halves counts as converged (round-off floor of near-incompressible "
      "bodies). Dimensionless. Range: (0, 1).");
    prm.declare_entry(
      "Correction estimate",
      "true",
      Patterns::Bool(),
      "The increment test needs the correction the next linear solve would give, "
      "which a converged step only confirms. true: once the residual test holds and "
      "the residual falls fast (|R_k| <= 0.1 |R_k-1|, Newton's quadratic regime), the "
      "next correction is estimated as |du_k-1| |R_k| / |R_k-1| (du = K^-1 R) and "
      "the step is accepted if that "
      "passes the increment test, without that solve. false: the increment test on "
      "the computed correction only (one more assembly and solve per step).");
    prm.declare_entry(
      "Predictor",
      "linear",
      Patterns::Selection("constant|linear"),
      "The initial guess of each step of a stage's step loop. constant: the last "
      "converged state (prescribed dofs move to their new values in the first "
      "iteration). linear: that state plus the current configuration's motion over "
      "the step before, scaled by the ratio of the step lengths (Abaqus' default "
      "extrapolation): a smooth path, e.g. the continuation's diameter or a "
      "ramped load, starts each step near its end. Not in a stage's first step, "
      "its hold, relaxation and closing steps, or a stage with a predictor of its "
      "own (predeformation). Per stage: 'Stage <name>/Predictor'.");
    prm.declare_entry(
      "Absolute residual tolerance",
      "1e-12",
      Patterns::Double(0.),
      "A residual norm below this counts as converged regardless of the relative "
      "tests (unloaded steps). Units: N. Range: >= 0.");
    prm.declare_entry(
      "Maximum cutbacks",
      "5",
      Patterns::Integer(0, 30),
      "How often a failed step is halved before the run stops; the step never "
      "goes below the stage's nominal step halved this many times (after a "
      "converged step the count restarts, the smallest step does not: a run "
      "that cannot pass a load stops instead of creeping towards it). Range: "
      "0..30.");
    prm.declare_entry(
      "Maximum step halvings",
      "0",
      Patterns::Integer(0, 30),
      "Step-length control within a Newton iteration: an iterate that inverts an "
      "element, gives NaN or (with a 'Residual growth limit') a residual above that "
      "many times the previous one is replaced by the previous iterate plus half the "
      "increment, this many times at most before the step fails (and is cut back). "
      "0: off, the full Newton step always (a failing iterate fails the step). The "
      "EVAR cases use 5. Range: 0..30.");
    prm.declare_entry(
      "Residual growth limit",
      "0",
      Patterns::Double(0.),
      "See 'Maximum step halvings'; 0: no residual test (the first iterate's residual is "
      "often far above the load residual it starts from, by design of Newton). Not "
      "applied to an increment that closes a gap of prescribed dofs (a morphing or "
      "Dirichlet target moved). A stage may set its own. Dimensionless. Range: 0 or >= 1.");
    prm.declare_entry(
      "Tangent check",
      "false",
      Patterns::Bool(),
      "Diagnosis of a Newton iteration that stalls: after every linear solve, the "
      "residual is evaluated at u + a du for a = 1e-2, 1e-4, 1e-6 and compared with "
      "its linearisation (1 - a) R(u) on the free dofs. The defect "
      "|R(u + a du) - (1 - a) R(u)| / a falls linearly with a for a consistent tangent "
      "of a differentiable residual; a defect that stays at a fraction of |R| as a "
      "falls means a wrong tangent or a kink or jump of the residual (a contact or "
      "friction switch) at the dof printed with it. Then the curvature R''(du, du) / 2 "
      "by finite differences, split into each coupling and the cells and loads: where a "
      "stalling iteration's nonlinearity sits. 3 + 3 (couplings + 1) residual assemblies "
      "per iteration; printed with 'Verbose'. A stage may switch it on for itself.");
    prm.leave_subsection();
  }

  void
  NewtonParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Nonlinear solver");
    max_iterations        = prm.get_integer("Maximum iterations");
    residual_tolerance    = prm.get_double("Relative residual tolerance");
    increment_tolerance   = prm.get_double("Relative increment tolerance");
    absolute_tolerance    = prm.get_double("Absolute residual tolerance");
    max_cutbacks          = prm.get_integer("Maximum cutbacks");
    max_step_halvings     = prm.get_integer("Maximum step halvings");
    residual_growth_limit = prm.get_double("Residual growth limit");
    tangent_check         = prm.get_bool("Tangent check");
    correction_estimate   = prm.get_bool("Correction estimate");
    predictor             = prm.get("Predictor");
    AssertThrow(
      residual_growth_limit == 0. || residual_growth_limit >= 1.,
      ExcMessage(
        "Nonlinear solver/Residual growth limit: 0 (off) or at least 1, got " +
        prm.get("Residual growth limit") + "."));
    prm.leave_subsection();
  }

  namespace
  {
    /**
     * Verbose diagnosis of a diverging or slow iteration: the node with the
     * largest increment (body, current position, |du| there), found over
     * all ranks (MPI_MAXLOC) and printed by rank 0.
     */
    void
    print_largest_increment(const SolidSystem<3>                &s,
                            const TrilinosWrappers::MPI::Vector &du,
                            const ConditionalOStream            &pcout,
                            const std::string &label = "largest increment",
                            const std::string &unit  = "mm")
    {
      struct
      {
        double value;
        int    rank;
      } local{-1.,
              static_cast<int>(
                Utilities::MPI::this_mpi_process(s.mpi_communicator))},
        global{};
      std::array<double, 4> where{{0., 0., 0., 0.}};
      for (const auto &node : s.nodes)
        if (node.owned)
          {
            double n2 = 0.;
            for (const auto d : node.dofs)
              n2 += du[d] * du[d];
            if (std::sqrt(n2) > local.value)
              {
                local.value      = std::sqrt(n2);
                const Point<3> x = s.current_position(node);
                where = {{x[0], x[1], x[2], static_cast<double>(node.body)}};
              }
          }
      MPI_Allreduce(
        &local, &global, 1, MPI_DOUBLE_INT, MPI_MAXLOC, s.mpi_communicator);
      if (global.value < 0.)
        return;
      MPI_Bcast(where.data(), 4, MPI_DOUBLE, global.rank, s.mpi_communicator);
      pcout << "           " << label << " " << std::scientific
            << std::setprecision(3) << global.value << " " << unit
            << " in body "
            << s.body(static_cast<types::material_id>(where[3])).name << " at ("
            << std::defaultfloat << std::setprecision(4) << where[0] << ", "
            << where[1] << ", " << where[2] << ")" << std::endl;
    }

    /**
     * 'Tangent check' along the Newton increment du (after the linear solve,
     * so K du = -R on the free dofs):
     * - the defect of the linearisation |R(u + a du) - (1 - a) R(u)| / a for
     *   a = 1e-2, 1e-4, 1e-6, and where the largest entry of the last one
     *   sits. It falls linearly with a for a consistent tangent of a smooth
     *   residual (down to round-off / a); one that does not fall means a
     *   wrong tangent or a kink (a contact or friction switch) within a du;
     * - where a large defect comes from: the curvature R''(du, du) / 2 ~
     *   (R(u) - 2 R(u + b du) + R(u + 2b du)) / (2 b^2), b = 1e-2, which
     *   needs no tangent and so splits by contribution: of everything, of
     *   each coupling (everything minus everything without it) and of the
     *   cells and loads (the rest). A curvature far above |R| means Newton
     *   is outside its convergence radius along du (a soft, strongly
     *   nonlinear mode: a near-degenerate element, a buckling graft).
     * Leaves the solution at u; the residual vector and cell states are
     * those of the last evaluation (the next iteration assembles anew).
     * 3 + 3 (couplings + 1) residual assemblies.
     */
    void
    check_tangent(SolidSystem<3>                      &s,
                  const TrilinosWrappers::MPI::Vector &du,
                  const AffineConstraints<double>     &constraints,
                  const AffineConstraints<double>     &zero_constraints,
                  const std::vector<BoundaryLoad>     &loads,
                  const std::vector<double>           &load_values,
                  const ConditionalOStream            &pcout)
    {
      const MPI_Comm                comm = s.mpi_communicator;
      TrilinosWrappers::MPI::Vector u0(s.locally_owned_dofs, comm),
        r0(s.locally_owned_dofs, comm), u(s.locally_owned_dofs, comm),
        v(s.locally_owned_dofs, comm), r1(s.locally_owned_dofs, comm),
        r2(s.locally_owned_dofs, comm);
      u0 = s.solution;
      r0 = s.residual;
      // R(u0 + c du) into r; false (on every rank) if not evaluable there.
      const auto evaluate = [&](const double                   c,
                                TrilinosWrappers::MPI::Vector &r) {
        u = u0;
        u.add(c, du);
        s.set_solution(u);
        const bool ok =
          s.assemble(loads, load_values, constraints, zero_constraints, false);
        r = s.residual;
        return !Utilities::MPI::logical_or(!ok, comm);
      };
      const auto free_dofs_only = [&](TrilinosWrappers::MPI::Vector &r) {
        for (const auto i : r.locally_owned_elements())
          if (zero_constraints.is_constrained(i))
            r[i] = 0.;
      };

      pcout << "           tangent check, |R| " << std::scientific
            << std::setprecision(3) << r0.l2_norm()
            << ", defect |R(u + a du) - (1 - a) R(u)| / a:";
      for (const double a : {1e-2, 1e-4, 1e-6})
        {
          if (!evaluate(a, v))
            {
              pcout << "  a = " << std::setprecision(0) << a
                    << ": not evaluable";
              continue;
            }
          v.add(-(1. - a), r0);
          v /= a;
          free_dofs_only(v);
          pcout << "  a = " << std::setprecision(0) << a << ": "
                << std::setprecision(3) << v.l2_norm();
        }
      pcout << std::defaultfloat << std::endl;
      print_largest_increment(s, v, pcout, "largest defect (a = 1e-6)", "N");

      const double b         = 1e-2;
      const auto   curvature = [&](TrilinosWrappers::MPI::Vector &k) {
        if (!(evaluate(0., k) && evaluate(b, r1) && evaluate(2. * b, r2)))
          return false;
        k.add(-2., r1, 1., r2);
        k /= 2. * b * b;
        free_dofs_only(k);
        return true;
      };
      TrilinosWrappers::MPI::Vector all(s.locally_owned_dofs, comm);
      if (curvature(all))
        {
          pcout << "           curvature |R''(du, du)| / 2 of everything: "
                << std::scientific << std::setprecision(3) << all.l2_norm()
                << std::defaultfloat << std::endl;
          print_largest_increment(s, all, pcout, "  largest", "N");
          TrilinosWrappers::MPI::Vector rest(all);
          // The flag is set directly: switching a coupling off and on through
          // the system would reset its state.
          for (auto &c : s.couplings)
            if (c->active)
              {
                c->active     = false;
                const bool ok = curvature(v);
                c->active     = true;
                if (!ok)
                  continue;
                v.sadd(-1., 1., all); // everything minus everything without it
                rest -= v;
                pcout << "           curvature of coupling '" << c->name
                      << "': " << std::scientific << std::setprecision(3)
                      << v.l2_norm() << std::defaultfloat << std::endl;
                print_largest_increment(s, v, pcout, "  largest", "N");
              }
          pcout << "           curvature of the cells and loads: "
                << std::scientific << std::setprecision(3) << rest.l2_norm()
                << std::defaultfloat << std::endl;
          print_largest_increment(s, rest, pcout, "  largest", "N");
        }
      s.set_solution(u0);
    }
  } // namespace

  NewtonSolver::NewtonSolver(const NewtonParameters   &parameters,
                             LinearSolver             &linear_solver,
                             TimerOutput              &timer,
                             const ConditionalOStream &pcout,
                             const bool                verbose)
    : parameters(parameters)
    , linear_solver(linear_solver)
    , timer(timer)
    , pcout(pcout)
    , verbose(verbose)
  {}

  StepRecord
  NewtonSolver::solve(SolidSystem<3>                                  &s,
                      const std::map<types::global_dof_index, double> &targets,
                      const std::vector<BoundaryLoad>                 &loads,
                      const std::vector<double> &load_values,
                      ConvergenceScales         &scales) const
  {
    const MPI_Comm            comm = s.mpi_communicator;
    AffineConstraints<double> zero_constraints(s.locally_relevant_dofs);
    for (const auto &c : targets)
      zero_constraints.add_line(c.first);
    zero_constraints.close();

    StepRecord                    r;
    TrilinosWrappers::MPI::Vector du(s.locally_owned_dofs, comm);
    TrilinosWrappers::MPI::Vector u(s.locally_owned_dofs, comm);
    // A step that starts near equilibrium (a MULF hold step, a tiny load
    // increment) must not demand a residual below round-off: the reference
    // is also never smaller than the largest residual of the stage so far.
    double residual_ref = scales.residual, increment_ref = scales.increment,
           last_increment = 0.;
    // Step-length control: the last accepted iterate, the increment from it,
    // its fraction.
    TrilinosWrappers::MPI::Vector u_accepted(s.locally_owned_dofs, comm);
    double                        alpha = 1., accepted_res = 0.;
    unsigned int                  halvings = 0;
    // The kernels' state (enhanced parameters) at the last accepted iterate.
    std::map<types::material_id, std::any> accepted_kernel_states;
    bool                                   increment_moves_constraints = false;
    // The model's size (diagonal of the bounding box of the current
    // positions) for the divergence test below.
    double model_size = 0.;
    {
      std::array<double, 6> box;
      box.fill(-std::numeric_limits<double>::max());
      for (const auto &n : s.nodes)
        if (n.owned)
          {
            const Point<3> x = s.current_position(n);
            for (unsigned int d = 0; d < 3; ++d)
              box[d]     = std::max(box[d], x[d]),
              box[3 + d] = std::max(box[3 + d], -x[d]);
          }
      std::array<double, 6> global_box;
      Utilities::MPI::max(ArrayView<const double>(box.data(), box.size()),
                          comm,
                          ArrayView<double>(global_box.data(), box.size()));
      box = global_box;
      for (unsigned int d = 0; d < 3; ++d)
        model_size += std::pow(std::max(0., box[d] + box[3 + d]), 2);
      model_size = std::sqrt(model_size);
    }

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
        gap = Utilities::MPI::max(gap, comm);

        bool ok;
        {
          TimerOutput::Scope ts(timer, "assembly");
          ok =
            s.assemble(loads, load_values, constraints, zero_constraints, true);
        }
        const double res = ok ? s.residual.l2_norm() : 0.;
        // The residual-growth test only for increments that do not move
        // prescribed dofs: an increment that closes a Dirichlet gap (a
        // morphing target) raises the residual by design.
        const bool grew = parameters.residual_growth_limit > 0. &&
                          !increment_moves_constraints &&
                          res > parameters.residual_growth_limit * accepted_res;
        if (it > 0 && (!ok || !std::isfinite(res) || grew) &&
            halvings < parameters.max_step_halvings)
          {
            // Not acceptable: go back along the increment.
            alpha *= 0.5;
            ++halvings;
            u = u_accepted;
            u.add(alpha, du);
            s.set_solution(u);
            s.restore_kernel_states(accepted_kernel_states);
            if (verbose)
              {
                std::string what = "residual grew";
                if (!ok && s.inverted_bodies().empty())
                  what = "a coupling or an element could not be evaluated";
                else if (!ok)
                  {
                    what = "element inverted in";
                    for (const auto b : s.inverted_bodies())
                      what += " " + s.body(b).name;
                  }
                pcout << "    it " << std::setw(2) << it << "  " << what
                      << ": increment halved to " << alpha << std::endl;
              }
            --it;
            continue;
          }
        if (!ok)
          {
            // The message the error points to (printed by the ranks it
            // happened on, unless assemble() printed it already).
            if (!s.print_failures)
              s.print_last_failures();
            std::string bodies;
            for (const auto b : s.inverted_bodies())
              bodies += (bodies.empty() ? "" : ", ") + s.body(b).name;
            if (bodies.empty())
              throw NewtonFailure(
                "a coupling or an element could not be evaluated in Newton iteration " +
                std::to_string(it) + " (its message above names it)");
            throw NewtonFailure(
              "an element inverted (det F <= 0) in Newton iteration " +
              std::to_string(it) + " (in body " + bodies + ")");
          }
        if (!std::isfinite(res))
          throw NewtonFailure(
            "the residual is not a number in Newton iteration " +
            std::to_string(it));
        alpha        = 1.;
        halvings     = 0;
        accepted_res = res;
        if (parameters.max_step_halvings > 0)
          accepted_kernel_states = s.kernel_states();
        residual_ref = std::max(residual_ref, res);
        r.residual_history.push_back(res);
        r.increment_history.push_back(last_increment);
        r.residual = res;

        // Round-off floor: near-incompressible bodies carry internal forces of
        // order K * volume strain, so |R| can stall at eps times those, above
        // the relative tolerance. Once the increment has converged, a residual
        // below 1000 x the tolerance that no longer halves counts as converged.
        const double previous_res =
          r.residual_history.size() > 1 ?
            r.residual_history[r.residual_history.size() - 2] :
            std::numeric_limits<double>::max();
        // The force level of the state also sets the scale: a step that starts
        // in equilibrium under load (a stage after MULF at the same pressure)
        // converges relative to the forces it carries, not to round-off.
        const double force_ref =
          std::max(residual_ref, s.internal_force_norm());
        const bool stalled_at_round_off =
          res <= 1e3 * parameters.residual_tolerance * force_ref &&
          res > 0.5 * previous_res;
        const double target =
          std::max(parameters.residual_tolerance * force_ref,
                   parameters.absolute_tolerance);
        const bool residual_ok = res <= target || stalled_at_round_off;
        // Before any increment: converged only if the state is already in
        // equilibrium to the tolerance relative to the forces it carries.
        // The next correction, estimated from the rate (du_k = K^-1 R_k, so
        // |du_k| ~ |du_k-1| |R_k| / |R_k-1|), in the fast regime only.
        const bool estimate_ok =
          parameters.correction_estimate && it >= 1 && res <= target &&
          res <= 0.1 * previous_res &&
          last_increment * (res / previous_res) <=
            parameters.increment_tolerance * increment_ref;
        const bool increment_ok =
          (it == 0) ?
            res <= std::max(parameters.absolute_tolerance,
                            parameters.residual_tolerance *
                              s.internal_force_norm()) :
            (last_increment <= parameters.increment_tolerance * increment_ref ||
             estimate_ok ||
             (stalled_at_round_off &&
              last_increment <=
                parameters.increment_tolerance * scales.previous_increment));
        const bool constraints_ok = gap <= 1e-14 * (1. + s.max_displacement());
        if (verbose)
          pcout << "    it " << std::setw(2) << it << "  |R| "
                << std::scientific << std::setprecision(3) << res
                << "  |R|/|R|ref "
                << (residual_ref > 0 ? res / residual_ref : 0.) << "  |du| "
                << last_increment << "  f_e " << s.internal_force_norm()
                << std::defaultfloat << std::endl;
        if (residual_ok && increment_ok && constraints_ok)
          {
            r.newton_iterations = it;
            scales.residual     = std::max(scales.residual, residual_ref);
            scales.increment    = std::max(scales.increment, increment_ref);
            return r;
          }
        if (it == parameters.max_iterations)
          throw NewtonFailure("Newton did not converge in " +
                              std::to_string(parameters.max_iterations) +
                              " iterations (|R| = " + std::to_string(res) +
                              ")");

        du = 0.;
        // A failing linear solve fails the step on every rank: the failure is
        // reduced over the ranks before anyone throws, so no rank goes on to
        // the next iteration's collectives alone (a hang).
        std::string linear_failure;
        try
          {
            TimerOutput::Scope ts(timer, "linear solve");
            // The first iteration's previous residual: none (the forcing
            // term starts at its largest).
            const LinearSolveInfo info = linear_solver.solve(
              s,
              s.system_matrix,
              du,
              s.system_rhs,
              linear_solver.forcing(it,
                                    res,
                                    r.residual_history.size() > 1 ?
                                      previous_res :
                                      0.,
                                    target));
            r.linear_iterations.push_back(info.iterations);
            if (verbose && info.direct.reused_factors)
              pcout << "    MUMPS: the last factors precondition GMRES, "
                    << info.iterations << " iterations" << std::endl;
            if (verbose && info.direct.failed_reuse_iterations > 0)
              pcout
                << "    MUMPS: GMRES with the last factors did not converge "
                   "in "
                << info.direct.failed_reuse_iterations
                << " iterations: factorised anew" << std::endl;
            if (verbose && (info.direct.analysed || info.direct.retries > 0))
              {
                // Its own stream: 3 digits without changing pcout's format.
                const auto        &d = info.direct;
                std::ostringstream line;
                line << std::setprecision(3)
                     << "    MUMPS: new analysis (ordering " << d.ordering
                     << ", work space margin " << d.margin << " %";
                if (d.retries > 0)
                  line << ", after " << d.retries
                       << " factorisation(s) out of work space";
                line << "): " << d.factor_entries << " factor entries";
                if (d.compressed_entries < d.factor_entries)
                  line << " (" << d.compressed_entries << " low-rank)";
                line << ", " << d.delayed_pivots
                     << " delayed pivots; MB per rank (largest): estimate "
                     << d.estimated_mb << ", allocated " << d.allocated_mb
                     << ", used " << d.used_mb << "; analysis "
                     << d.analysis_seconds << " s, factorisation "
                     << d.factorization_seconds << " s";
                pcout << line.str() << std::endl;
              }
          }
        catch (const SolverControl::NoConvergence &e)
          {
            linear_failure = "the linear solver did not converge (" +
                             std::to_string(e.last_step) +
                             " iterations, residual " +
                             std::to_string(e.last_residual) + ")";
          }
        catch (const ExceptionBase &e)
          {
            // E.g. MUMPS running out of its estimated work space (INFOG(1) =
            // -9) on an ill-conditioned contact matrix.
            linear_failure =
              std::string("the linear solver failed: ") + e.get_exc_name();
          }
        if (Utilities::MPI::logical_or(!linear_failure.empty(), comm))
          throw NewtonFailure(linear_failure.empty() ?
                                "the linear solver failed on another rank" :
                                linear_failure);
        constraints.distribute(du);
        increment_moves_constraints = gap > 1e-14 * (1. + s.max_displacement());
        last_increment              = du.l2_norm();
        if (!std::isfinite(last_increment))
          throw NewtonFailure("the Newton increment is not a number");
        // Divergence: a dof moved further than the whole model beyond what
        // the prescribed dofs were moved (a quasi-static iterate never does;
        // it comes from a singular or indefinite tangent, e.g. after an
        // exponential law overflowed). Such an iterate is not assembled: its
        // geometry is nonsense, and the contact search on it finds pairs
        // between everything (the paper preset's placement ran out of memory
        // there), nor is it halved back (half of 1e9 mm is no better).
        {
          const double du_max = du.linfty_norm();
          if (du_max > model_size + gap)
            {
              std::ostringstream m;
              m << "Newton diverged in iteration " << it
                << ": the increment moves a dof by " << std::setprecision(3)
                << du_max << " mm, more than the model's size (" << model_size
                << " mm)";
              if (gap > 0.)
                m << " plus the prescribed moves (" << gap << " mm)";
              throw NewtonFailure(m.str());
            }
        }
        increment_ref = std::max(increment_ref, last_increment);
        if (verbose)
          print_largest_increment(s, du, pcout);
        if (verbose && parameters.tangent_check)
          check_tangent(
            s, du, constraints, zero_constraints, loads, load_values, pcout);
        u_accepted = s.solution;
        u          = u_accepted;
        u += du;
        s.set_solution(u);
      }
  }
} // namespace evar
