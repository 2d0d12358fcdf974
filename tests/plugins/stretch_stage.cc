// A stage type added from tests/ with one registration line (architecture
// issue): pulls the top face (boundary id 5) of a block to u_z = xi * Stretch.
#include <modules/solver/stage.h>

#include "plugin_log.h"

namespace evar::test_plugins
{
  class StretchStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Stretch",
                        "0.1",
                        Patterns::Double(),
                        "Displacement of the top face at xi = 1 (mm).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      stretch = prm.get_double("Stretch");
    }

    void
    start() override
    {
      log().push_back("start " + settings().name);
    }

    void
    before_step(const double xi) override
    {
      log().push_back("before " + std::to_string(xi));
    }

    void
    add_constraints(const double                               xi,
                    std::map<types::global_dof_index, double> &targets) override
    {
      const auto &s = get_system();
      for (const auto &cell : s.dof_handler.active_cell_iterators())
        if (!cell->is_artificial())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == 5)
              for (unsigned int v = 0; v < 4; ++v)
                targets[cell->face(f)->vertex_dof_index(v, 2)] = xi * stretch;
    }

    void
    after_step(const double xi) override
    {
      log().push_back("after " + std::to_string(xi));
    }

    void
    end() override
    {
      log().push_back("end " + settings().name);
    }

  private:
    double stretch = 0.;
  };

  EVAR_REGISTER_STAGE(
    StretchStage,
    "test stretch",
    "Test stage: the top face of a block pulled to xi * Stretch.")
} // namespace evar::test_plugins
