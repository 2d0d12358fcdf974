// A test stage for the stage hooks reactions_needed / set_reactions /
// add_nodal_forces (the release ramp of DeploymentStage uses them): the
// constraints of the stage before it on the top face (boundary id 5) are
// gone; their reactions, taken at the first step, act as dead forces
// scaled by (1 - xi).
#include <modules/solver/stage.h>

namespace evar::test_plugins
{
  class ReleaseStage : public Stage
  {
  public:
    void
    start() override
    {
      top_dofs.clear();
      reactions.clear();
      const auto &s = get_system();
      for (const auto &cell : s.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == 5)
              for (unsigned int v = 0; v < 4; ++v)
                for (unsigned int d = 0; d < 3; ++d)
                  {
                    const auto i = cell->face(f)->vertex_dof_index(v, d);
                    if (s.locally_owned_dofs.is_element(i))
                      top_dofs.insert(i);
                  }
    }

    std::vector<types::global_dof_index>
    reactions_needed(const double) const override
    {
      if (!reactions.empty())
        return {};
      return {top_dofs.begin(), top_dofs.end()};
    }

    void
    set_reactions(const std::map<types::global_dof_index, double> &r) override
    {
      reactions = r;
    }

    void
    add_nodal_forces(
      const double                               xi,
      std::map<types::global_dof_index, double> &forces) const override
    {
      for (const auto &f : reactions)
        forces[f.first] = (1. - xi) * f.second;
    }

  private:
    std::set<types::global_dof_index>         top_dofs;
    std::map<types::global_dof_index, double> reactions;
  };

  EVAR_REGISTER_STAGE(
    ReleaseStage,
    "test release",
    "Test stage: the reactions of the top face's released constraints ramped down as "
    "dead forces (1 - xi) R.")
} // namespace evar::test_plugins
