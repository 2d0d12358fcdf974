#include <deal.II/base/mpi.h>

#include <modules/core/parameter_tools.h>
#include <morphing/placement_stage.h>
#include <morphing/stent_graft_stage_tools.h>

#include <memory>

namespace evar
{
  /**
   * SG deployment (METHOD 4.5): no curve motion, no radius change; the
   * constraint sets of the placement map are emptied one after another from
   * the proximal end, A^j empty once xi >= j/n_C (1-based j), so at xi = 1
   * no SG node is prescribed and the SG rests by contact and friction. A
   * node still in a set keeps the displacement it had at the stage start
   * (where placement left it). The sets are those of the placement's C_T at
   * the SG's current positions.
   */
  class DeploymentStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Stent-graft bodies", "stent, graft", Patterns::List(Patterns::Anything()),
                        "The bodies whose constraint sets are released.");
      stent_graft::declare_morpher_parameters(prm);
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names = get_names(prm, "Stent-graft bodies");
      stent_graft::parse_morpher_parameters(prm, morpher_parameters);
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
      const auto *p = find_last_stage<PlacementStage>(get_stages_before());
      bodies = stent_graft::body_ids(body_names, get_body_names(),
                                     [this](const std::string &n) { return get_body_id(n); },
                                     "Stage " + settings().name + "/Stent-graft bodies");
      morphing = std::make_unique<MorphingOperator>(get_system(), bodies, MorphingOperator::Positions::current,
                                                    morpher_parameters, p->target_curve(), p->target_curve(),
                                                    MorphingSchedule("0", "0", "xi"));
      held.clear();
      for (const auto &node : get_system().nodes)
        if (bodies.count(node.body))
          for (unsigned int d = 0; d < 3; ++d)
            held[node.dofs[d]] = get_system().solution[node.dofs[d]];
    }

    std::any
    save_state() const override
    {
      return morphing->morpher().state();
    }

    void
    restore_state(const std::any &state) override
    {
      morphing->morpher().restore(std::any_cast<const Morpher::State &>(state));
    }

    void
    add_constraints(const double xi, std::map<types::global_dof_index, double> &targets) override
    {
      morphing->morpher().advance_to(xi);
      for (const auto &node : get_system().nodes)
        if (bodies.count(node.body) && morphing->morpher().is_constrained(node.dofs[0]))
          for (unsigned int d = 0; d < 3; ++d)
            targets[node.dofs[d]] = held.at(node.dofs[d]);
    }

    void
    end() override
    {
      const unsigned int n = Utilities::MPI::sum(morphing->n_constrained_nodes(), get_mpi_communicator());
      get_pcout() << "  deployment: " << n << " stent-graft nodes still prescribed at the stage end" << std::endl;
    }

  private:

    std::vector<std::string>                  body_names;
    std::set<types::material_id>              bodies;
    MorpherParameters                         morpher_parameters;
    std::unique_ptr<MorphingOperator>         morphing;
    std::map<types::global_dof_index, double> held;
  };

  EVAR_REGISTER_STAGE(DeploymentStage,
                      "deployment",
                      "SG deployment (METHOD 4.5): the placement constraint sets released from proximal to "
                      "distal over the stage; at xi = 1 no SG node is prescribed.")
} // namespace evar
