// Stage "prestress": MULF prestressing (METHOD 4.1).
#include <deal.II/base/conditional_ostream.h>

#include <modules/core/parameter_tools.h>
#include <modules/solver/stage.h>

#include <algorithm>
#include <limits>

namespace evar
{
  /**
   * MULF, the modified updated Lagrangian formulation (Gee, Foerster, Wall
   * 2010; METHOD 4.1): after every converged load step
   * F_p <- (I + Grad u) F_p at every quadrature point of the prestressed
   * bodies and u = 0 there, so the geometry stays the imaged one while the
   * stress builds up. At the end the load is held and the fold repeated
   * until max |u| of a hold step is below the tolerance.
   */
  class PrestressStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Prestressed bodies",
        "",
        Patterns::List(Patterns::Anything()),
        "Names of the bodies whose deformation is folded into F_p (at least one).");
      prm.declare_entry(
        "Maximum hold steps",
        "20",
        Patterns::Integer(0),
        "Extra steps at the final load, each followed by a fold, until the step's "
        "displacement is below the tolerance. Range: >= 0.");
      prm.declare_entry(
        "Prestress displacement tolerance",
        "1e-10",
        Patterns::Double(0.),
        "Stop holding when max |u| of a hold step is below this or below the "
        "relative tolerance times the smallest cell size. Units: mm. Range: >= 0.");
      prm.declare_entry(
        "Prestress relative tolerance",
        "0",
        Patterns::Double(0.),
        "Stop holding when max |u| of a hold step is below this times the "
        "smallest vertex distance of the prestressed bodies' cells (their "
        "geometry is then the imaged one to that fraction of the mesh "
        "resolution; e.g. 1e-4), or below the displacement tolerance. 0: the "
        "displacement tolerance only. Range: >= 0.");
      prm.declare_entry(
        "Hold acceleration",
        "Aitken",
        Patterns::Selection("none|Aitken"),
        "'none': each hold step folds its displacement u (plain MULF: max |u| "
        "falls by the same factor per step, slowly on soft, thick walls). "
        "'Aitken': the fold of hold step k moves w_k u_k, w_k by Aitken's "
        "delta-squared rule on the hold displacements (Irons and Tuck 1969; "
        "Kuettler and Wall 2008), w_1 = 1, w_k in [0.2, 10]: the same fixed "
        "point (u = 0 under the held load), in fewer steps.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names         = get_names(prm, "Prestressed bodies");
      max_hold_steps     = prm.get_integer("Maximum hold steps");
      tolerance          = prm.get_double("Prestress displacement tolerance");
      relative_tolerance = prm.get_double("Prestress relative tolerance");
      aitken             = prm.get("Hold acceleration") == "Aitken";
      AssertThrow(
        !body_names.empty(),
        ExcMessage("Stage " + settings().name +
                   " is a prestress stage but names no 'Prestressed bodies'."));
    }

    void
    start() override
    {
      bodies.clear();
      for (const auto &b : body_names)
        {
          const auto names = get_body_names();
          AssertThrow(std::find(names.begin(), names.end(), b) != names.end(),
                      ExcMessage("Stage " + settings().name +
                                 "/Prestressed bodies: '" + b +
                                 "' is not one of the 'Bodies'."));
          bodies.insert(get_body_id(b));
        }
      // The smallest vertex distance of the prestressed bodies' cells.
      const SolidSystem<3> &s = get_system();
      double                h = std::numeric_limits<double>::max();
      for (const auto &cell : s.triangulation.active_cell_iterators())
        if (cell->is_locally_owned() && bodies.count(cell->material_id()))
          h = std::min(h, cell->minimum_vertex_distance());
      smallest_cell = Utilities::MPI::min(h, get_mpi_communicator());
      holding       = false;
      has_previous  = false;
      previous_u.clear();
    }

    void
    after_step(const double) override
    {
      const double w = holding && aitken ? aitken_relaxation() : 1.;
      if (holding && aitken && w != 1.)
        get_pcout() << "  MULF hold: Aitken relaxation " << w << std::endl;
      fold_prestress(bodies, w);
    }

    void
    end() override
    {
      const double limit =
        std::max(tolerance, relative_tolerance * smallest_cell);
      holding = true;
      for (unsigned int h = 0; h < max_hold_steps; ++h)
        {
          const StepRecord r = solve_held_step(settings().name + " hold");
          get_pcout() << "  MULF hold " << h + 1
                      << ": max |u| = " << r.max_displacement << " mm"
                      << std::endl;
          if (r.max_displacement <= limit)
            {
              holding = false;
              return;
            }
          AssertThrow(
            h + 1 < max_hold_steps,
            ExcMessage(
              "Stage '" + settings().name +
              "': MULF did not reach the prestress displacement tolerance in 'Maximum hold "
              "steps' (max |u| = " +
              std::to_string(r.max_displacement) + " mm)."));
        }
    }

  private:
    /**
     * w_k of the fold after hold step k: with r_k the hold displacement u_k
     * on the prestressed bodies' owned dofs, dr = r_k - r_{k-1},
     * w_k = -w_{k-1} (r_{k-1} . dr) / (dr . dr) (vector Aitken), w_1 = 1,
     * clipped to [0.2, 10]. For a fold that contracts u by rho per step
     * (r_k = rho r_{k-1}) it is w_{k-1} / (1 - rho): the whole remaining
     * geometric series in one fold.
     */
    double
    aitken_relaxation()
    {
      const SolidSystem<3> &s = get_system();
      std::vector<double>   u;
      for (const auto &node : s.nodes)
        if (node.owned && bodies.count(node.body))
          for (unsigned int d = 0; d < 3; ++d)
            u.push_back(s.solution[node.dofs[d]]);
      double w = 1.;
      // The same on every rank (a rank may own no prestressed node): the
      // reductions below are collective.
      if (has_previous)
        {
          AssertThrow(previous_u.size() == u.size(), ExcInternalError());
          double rd = 0., dd = 0.;
          for (unsigned int i = 0; i < u.size(); ++i)
            {
              const double du = u[i] - previous_u[i];
              rd += previous_u[i] * du;
              dd += du * du;
            }
          rd = Utilities::MPI::sum(rd, get_mpi_communicator());
          dd = Utilities::MPI::sum(dd, get_mpi_communicator());
          if (dd > 0.)
            w = std::clamp(-previous_w * rd / dd, 0.2, 10.);
        }
      previous_u   = std::move(u);
      has_previous = true;
      previous_w   = w;
      return w;
    }

    std::vector<std::string>     body_names;
    std::set<types::material_id> bodies;
    unsigned int                 max_hold_steps     = 20;
    double                       tolerance          = 1e-10;
    double                       relative_tolerance = 0.;
    bool                         aitken             = true;
    double                       smallest_cell      = 0.;
    /** In the hold steps (end()); the hold displacement and w of the last
     * hold step. */
    bool                holding = false;
    std::vector<double> previous_u;
    bool                has_previous = false;
    double              previous_w   = 1.;
  };

  EVAR_REGISTER_STAGE(
    PrestressStage,
    "prestress",
    "MULF prestressing (METHOD 4.1): after each converged step the deformation of the "
    "'Prestressed bodies' is folded into F_p and u reset, then the final load is held "
    "until max |u| of a hold step is below the tolerance.")
} // namespace evar
