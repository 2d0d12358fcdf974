#pragma once

#include <deal.II/base/types.h>

#include <modules/core/solid_system.h>
#include <morphing/morpher.h>

#include <functional>
#include <map>
#include <memory>
#include <set>

namespace evar
{
  using namespace dealii;

  /**
   * The morphing maps of METHOD section 2 applied to bodies of the
   * SolidSystem, with one Morpher (one set of frames, one guarded target
   * curve) over all their nodes. The Morpher is set up from the bodies'
   * locally relevant nodes (id = the node's x dof) at the positions they
   * have when the operator is built: their *current* positions x = X_ref + u
   * (a map m that starts from where the body is, e.g. placement after
   * predeformation) or their stress-free *reference* positions (a map M, e.g.
   * predeformation and continuation, whose curve stays at C_I).
   * - map m (current configuration): add_dirichlet_targets() prescribes
   *   u = x_target - X_ref at every node still in a set A^j;
   * - map M (reference configuration): apply_to_reference() moves the
   *   bodies' stress-free reference to the morphed positions through the
   *   core's reference-change mechanism (the current configuration stays and
   *   then follows by equilibrium).
   * Each rank handles its locally relevant nodes; the targets depend only on
   * the curves and the node's own position, so results do not depend on the
   * number of ranks. The constructor is collective (Morpher).
   */
  class MorphingOperator
  {
  public:
    /** Which positions the Morpher starts from. */
    enum class Positions
    {
      current,
      reference,
      /**
       * Current positions, each node in the slab of its reference position:
       * a map m that moves every node with the same rigid slab motion as a
       * map M (Positions::reference) of the same curves moves its reference
       * (the placement of a 'Bend-free body'), and that keeps the nodes of a
       * thickness edge, one position along the axis in the reference, in one
       * slab however the body has deformed.
       */
      current_in_reference_slabs
    };

    /** A reference change of one body: what
     * SolidSystem::change_reference_configuration() takes. */
    using ReferenceChange = std::function<
      void(const types::material_id,
           const std::function<Point<3>(const Node<3> &, const Point<3> &)> &)>;

    MorphingOperator(const SolidSystem<3>               &system,
                     const std::set<types::material_id> &bodies,
                     const Positions                     positions,
                     const MorpherParameters            &parameters,
                     const ControlCurve                 &initial_curve,
                     const ControlCurve                 &target_curve,
                     const MorphingSchedule             &schedule);

    /** One body, starting from its reference positions, with a system this
     * operator may change. */
    MorphingOperator(SolidSystem<3>          &system,
                     const types::material_id body,
                     const MorpherParameters &parameters,
                     const ControlCurve      &initial_curve,
                     const ControlCurve      &target_curve,
                     const MorphingSchedule  &schedule);

    /** Map m at pseudo-time xi: target displacements of the constrained nodes.
     */
    void
    add_dirichlet_targets(const double                               xi,
                          std::map<types::global_dof_index, double> &targets);

    /** Map M at pseudo-time xi: new stress-free reference of the bodies, through @p change. */
    void
    apply_to_reference(const double xi, const ReferenceChange &change);

    /** Map M with the system given to the one-body constructor. */
    void
    apply_to_reference(const double xi);

    /** Number of this rank's locally relevant nodes still in a set A^j. */
    unsigned int
    n_constrained_nodes() const;

    Morpher &
    morpher()
    {
      return *morph;
    }

    const Morpher &
    morpher() const
    {
      return *morph;
    }

    const std::set<types::material_id> &
    bodies() const
    {
      return body_ids;
    }

  private:
    const SolidSystem<3>              &system;
    SolidSystem<3>                    *mutable_system = nullptr;
    const std::set<types::material_id> body_ids;
    std::unique_ptr<Morpher>           morph;
  };
} // namespace evar
