#include <deal.II/base/mpi.h>

#include <modules/core/checkpoint.h>
#include <modules/core/parameter_tools.h>
#include <morphing/curve_frames.h>
#include <morphing/placement_stage.h>
#include <morphing/stent_graft_stage_tools.h>

#include <algorithm>
#include <any>
#include <memory>
#include <tuple>
#include <utility>

namespace evar
{
  /**
   * SG deployment (METHOD 4.5): no curve motion, no radius change; the
   * constraint sets of the placement are emptied one after another from the
   * proximal end, A^j empty once xi >= j/n_C (1-based j, the release rule
   * of MorphingSchedule), so at xi = 1 no SG node is prescribed and the SG
   * rests by contact and friction. A node still in a set keeps the
   * displacement it had at the stage start (where placement left it). The
   * sets are the slabs of the placement's C_T (between the planes normal to
   * t^j halfway to the neighbours; a node beyond the ends belongs to the
   * nearest end point) at the SG's positions at the stage start. No Morpher
   * is built: nothing moves, so the self-intersection guard, which a C_T in
   * a tight neck bend can violate for the SG radius, does not apply.
   *
   * Release ramp (a documented deviation from METHOD 4.5, default off):
   * the placed SG is far from equilibrium where C_T bends (map m moves each
   * slab rigidly, so a stent ring in the neck bend is stretched by about
   * r kappa, tens of per cent at 40 GPa), and removing a constraint set
   * abruptly is a jump that a smaller step does not make smaller: the
   * first Newton residual of a release step in the demo's neck bend is
   * 1e3 times that of the straight landing zone and the graft inverts. With
   * 'Release ramp' = r > 0 the set A^j is emptied at xi_j = (1 - r)(j+1)/n_C
   * and its reaction at that moment (the force the constraint carried, R at
   * its dofs with the set free) is applied as a dead nodal force, ramped
   * linearly to zero over the next r of the stage, as a general-purpose
   * code removes a boundary condition (Abaqus: reactions ramped down over
   * the step). The release path is then continuous, a cutback halves the
   * change, and at xi = 1 the SG carries neither a constraint nor a ramp
   * force, as METHOD requires.
   */
  class DeploymentStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Stent-graft bodies",
                        "stent, graft",
                        Patterns::List(Patterns::Anything()),
                        "The bodies whose constraint sets are released.");
      prm.declare_entry(
        "Release ramp",
        "0",
        Patterns::Double(0., 1.),
        "Fraction r of the stage over which the reaction of a released constraint set "
        "is ramped down as a dead nodal force; sets are released at xi_j = (1 - r)(j+1)/n_C "
        "so that every ramp ends by xi = 1. 0: METHOD's abrupt release at xi_j = (j+1)/n_C. "
        "Range: [0, 1).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names = get_names(prm, "Stent-graft bodies");
      ramp       = prm.get_double("Release ramp");
      AssertThrow(ramp < 1.,
                  ExcMessage("Stage " + settings().name +
                             "/Release ramp must be < 1, is " +
                             std::to_string(ramp) + "."));
    }

    void
    check_prerequisites(const std::vector<const Stage *> &before) const override
    {
      require_stage_before<PlacementStage>(
        before,
        *this,
        "placement stage before it in 'Stages': deployment releases the "
        "constraints that placement imposes.");
    }

    void
    start() override
    {
      const auto *p = find_last_stage<PlacementStage>(get_stages_before());
      const ControlCurve &c_t = p->target_curve();
      const auto          t   = curve_tangents(c_t.points());
      const unsigned int  n_c = c_t.n_points();
      bodies                  = stent_graft::body_ids(
        body_names,
        get_body_names(),
        [this](const std::string &n) { return get_body_id(n); },
        "Stage " + settings().name + "/Stent-graft bodies");
      n_sets = n_c;
      held.clear();
      set_of.clear();
      reactions.clear();
      xi_done = 0.;
      for (const auto &node : get_system().nodes)
        if (bodies.count(node.body))
          {
            const Point<3> x = get_system().current_position(node);
            unsigned int   j = stent_graft::slab_of(c_t, t, x);
            if (j == numbers::invalid_unsigned_int)
              j = x.distance(c_t.points().front()) <=
                      x.distance(c_t.points().back()) ?
                    0 :
                    n_c - 1;
            for (unsigned int d = 0; d < 3; ++d)
              {
                set_of[node.dofs[d]] = j;
                held[node.dofs[d]]   = get_system().solution[node.dofs[d]];
              }
          }
    }

    void
    add_constraints(const double                               xi,
                    std::map<types::global_dof_index, double> &targets) override
    {
      for (const auto &node : get_system().nodes)
        if (bodies.count(node.body) && !released(set_of.at(node.dofs[0]), xi))
          for (unsigned int d = 0; d < 3; ++d)
            targets[node.dofs[d]] = held.at(node.dofs[d]);
    }

    std::any
    save_state() const override
    {
      return std::make_pair(xi_done, reactions);
    }

    void
    restore_state(const std::any &state) override
    {
      std::tie(xi_done, reactions) = std::any_cast<
        std::pair<double, std::map<types::global_dof_index, double>>>(state);
    }

    void
    save_checkpoint(CheckpointOut &out) const override
    {
      out.write(xi_done);
      out.write_dof_map(reactions);
    }

    void
    load_checkpoint(CheckpointIn &in) override
    {
      in.read(xi_done);
      in.read_dof_map(reactions);
    }

    std::vector<types::global_dof_index>
    reactions_needed(const double xi) const override
    {
      std::vector<types::global_dof_index> dofs;
      if (ramp > 0.)
        for (const auto &node : get_system().nodes)
          if (node.owned && bodies.count(node.body))
            {
              const unsigned int j = set_of.at(node.dofs[0]);
              if (released(j, xi) && !released(j, xi_done))
                for (unsigned int d = 0; d < 3; ++d)
                  dofs.push_back(node.dofs[d]);
            }
      return dofs;
    }

    void
    set_reactions(const std::map<types::global_dof_index, double> &r) override
    {
      for (const auto &f : r)
        reactions[f.first] = f.second;
    }

    void
    add_nodal_forces(
      const double                               xi,
      std::map<types::global_dof_index, double> &forces) const override
    {
      if (ramp == 0.)
        return;
      for (const auto &f : reactions)
        {
          const double factor =
            std::clamp(1. - (xi - release_xi(set_of.at(f.first))) / ramp,
                       0.,
                       1.);
          if (factor > 0.)
            forces[f.first] = factor * f.second;
        }
    }

    void
    after_step(const double xi) override
    {
      xi_done = xi;
    }

    /** Each release of a constraint set (and the end of its ramp) changes
     * where the SG moves: the motion of a step does not predict the next
     * one's across a release (with as many sets as curve points, the
     * predictor is then used only between releases, in steps finer than the
     * sets). */
    std::vector<double>
    path_kinks() const override
    {
      std::vector<double> k;
      for (unsigned int j = 0; j < n_sets; ++j)
        {
          k.push_back(release_xi(j));
          if (ramp > 0.)
            k.push_back(release_xi(j) + ramp);
        }
      return k;
    }

    void
    end() override
    {
      unsigned int n = 0;
      for (const auto &node : get_system().nodes)
        if (node.owned && bodies.count(node.body) &&
            !released(set_of.at(node.dofs[0]), 1.))
          ++n;
      n = Utilities::MPI::sum(n, get_mpi_communicator());
      get_pcout() << "  deployment: " << n
                  << " stent-graft nodes still prescribed at the stage end"
                  << std::endl;
    }

  private:
    /** A^j (0-based j) is emptied at xi_j = (1 - ramp)(j + 1)/n_C. */
    double
    release_xi(const unsigned int j) const
    {
      return (1. - ramp) * static_cast<double>(j + 1) / n_sets;
    }

    bool
    released(const unsigned int j, const double xi) const
    {
      return xi >= release_xi(j) - 1e-12;
    }

    std::vector<std::string>                        body_names;
    std::set<types::material_id>                    bodies;
    unsigned int                                    n_sets = 1;
    std::map<types::global_dof_index, double>       held;
    std::map<types::global_dof_index, unsigned int> set_of;
    double                                          ramp = 0.;
    /** xi of the last converged step; reactions (N) of released dofs (owned),
     * taken at their release. */
    double                                    xi_done = 0.;
    std::map<types::global_dof_index, double> reactions;
  };

  EVAR_REGISTER_STAGE(
    DeploymentStage,
    "deployment",
    "SG deployment (METHOD 4.5): the placement constraint sets released from proximal to "
    "distal over the stage; at xi = 1 no SG node is prescribed.")
} // namespace evar
