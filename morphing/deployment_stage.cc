#include <deal.II/base/mpi.h>

#include <modules/core/parameter_tools.h>
#include <morphing/curve_frames.h>
#include <morphing/placement_stage.h>
#include <morphing/stent_graft_stage_tools.h>

#include <memory>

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
   */
  class DeploymentStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Stent-graft bodies", "stent, graft", Patterns::List(Patterns::Anything()),
                        "The bodies whose constraint sets are released.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names = get_names(prm, "Stent-graft bodies");
    }

    void
    check_prerequisites(const std::vector<const Stage *> &before) const override
    {
      require_stage_before<PlacementStage>(before, *this,
                                           "placement stage before it in 'Stages': deployment releases the "
                                           "constraints that placement imposes.");
    }

    void
    start() override
    {
      const auto *        p     = find_last_stage<PlacementStage>(get_stages_before());
      const ControlCurve &c_t   = p->target_curve();
      const auto          t     = curve_tangents(c_t.points());
      const unsigned int  n_c   = c_t.n_points();
      bodies = stent_graft::body_ids(body_names, get_body_names(),
                                     [this](const std::string &n) { return get_body_id(n); },
                                     "Stage " + settings().name + "/Stent-graft bodies");
      n_sets = n_c;
      held.clear();
      set_of.clear();
      for (const auto &node : get_system().nodes)
        if (bodies.count(node.body))
          {
            const Point<3> x = get_system().current_position(node);
            unsigned int   j = stent_graft::slab_of(c_t, t, x);
            if (j == numbers::invalid_unsigned_int)
              j = x.distance(c_t.points().front()) <= x.distance(c_t.points().back()) ? 0 : n_c - 1;
            set_of[node.dofs[0]] = j;
            for (unsigned int d = 0; d < 3; ++d)
              held[node.dofs[d]] = get_system().solution[node.dofs[d]];
          }
    }

    void
    add_constraints(const double xi, std::map<types::global_dof_index, double> &targets) override
    {
      for (const auto &node : get_system().nodes)
        if (bodies.count(node.body) && !released(set_of.at(node.dofs[0]), xi))
          for (unsigned int d = 0; d < 3; ++d)
            targets[node.dofs[d]] = held.at(node.dofs[d]);
    }

    void
    end() override
    {
      unsigned int n = 0;
      for (const auto &node : get_system().nodes)
        if (node.owned && bodies.count(node.body) && !released(set_of.at(node.dofs[0]), 1.))
          ++n;
      n = Utilities::MPI::sum(n, get_mpi_communicator());
      get_pcout() << "  deployment: " << n << " stent-graft nodes still prescribed at the stage end" << std::endl;
    }

  private:
    /** A^j (0-based j) is empty once xi >= (j + 1)/n_C. */
    bool
    released(const unsigned int j, const double xi) const
    {
      return xi >= static_cast<double>(j + 1) / n_sets - 1e-12;
    }

    std::vector<std::string>                        body_names;
    std::set<types::material_id>                    bodies;
    unsigned int                                    n_sets = 1;
    std::map<types::global_dof_index, double>       held;
    std::map<types::global_dof_index, unsigned int> set_of;
  };

  EVAR_REGISTER_STAGE(DeploymentStage,
                      "deployment",
                      "SG deployment (METHOD 4.5): the placement constraint sets released from proximal to "
                      "distal over the stage; at xi = 1 no SG node is prescribed.")
} // namespace evar
