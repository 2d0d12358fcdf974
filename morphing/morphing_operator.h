#pragma once

#include <deal.II/base/types.h>

#include <modules/core/solid_system.h>
#include <morphing/morpher.h>

#include <map>
#include <memory>

namespace evar
{
  using namespace dealii;

  /**
   * The morphing maps of METHOD section 2 applied to one body of the
   * SolidSystem. A Morpher is set up from the body's locally relevant nodes
   * (id = the node's x dof, position = its stress-free reference position).
   * - map m (current configuration): add_dirichlet_targets() prescribes
   *   u = x_target - X_ref at every node still in a set A^j;
   * - map M (reference configuration): apply_to_reference() moves the body's
   *   stress-free reference to the morphed positions through the core's
   *   reference-change mechanism (the current configuration stays and then
   *   follows by equilibrium).
   * Each rank handles its locally relevant nodes; the targets depend only on
   * the curves and the node's own position, so results do not depend on the
   * number of ranks.
   */
  class MorphingOperator
  {
  public:
    MorphingOperator(SolidSystem<3> &         system,
                     const types::material_id body,
                     const MorpherParameters &parameters,
                     const ControlCurve &     initial_curve,
                     const ControlCurve &     target_curve,
                     const MorphingSchedule & schedule);

    /** Map m at pseudo-time xi: target displacements of the constrained nodes. */
    void
    add_dirichlet_targets(const double xi, std::map<types::global_dof_index, double> &targets);

    /** Map M at pseudo-time xi: new stress-free reference of the body. */
    void
    apply_to_reference(const double xi);

    Morpher &
    morpher()
    {
      return *morph;
    }

    types::material_id
    body() const
    {
      return body_id;
    }

  private:
    SolidSystem<3> &         system;
    const types::material_id body_id;
    std::unique_ptr<Morpher> morph;
  };
} // namespace evar
