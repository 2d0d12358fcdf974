#include <morphing/morphing_operator.h>

namespace evar
{
  MorphingOperator::MorphingOperator(const SolidSystem<3>               &s,
                                     const std::set<types::material_id> &bodies,
                                     const Positions          positions,
                                     const MorpherParameters &parameters,
                                     const ControlCurve      &initial_curve,
                                     const ControlCurve      &target_curve,
                                     const MorphingSchedule  &schedule)
    : system(s)
    , body_ids(bodies)
  {
    std::vector<Morpher::NodeId> ids;
    std::vector<Point<3>>        x, slab;
    for (const auto &node : system.nodes)
      if (body_ids.count(node.body))
        {
          ids.push_back(node.dofs[0]);
          x.push_back(positions == Positions::reference ?
                        system.reference_position(node) :
                        system.current_position(node));
          slab.push_back(positions == Positions::current ?
                           system.current_position(node) :
                           system.reference_position(node));
        }
    morph = std::make_unique<Morpher>(parameters,
                                      initial_curve,
                                      target_curve,
                                      schedule,
                                      ids,
                                      x,
                                      slab,
                                      system.mpi_communicator);
  }

  MorphingOperator::MorphingOperator(SolidSystem<3>          &s,
                                     const types::material_id body,
                                     const MorpherParameters &parameters,
                                     const ControlCurve      &initial_curve,
                                     const ControlCurve      &target_curve,
                                     const MorphingSchedule  &schedule)
    : MorphingOperator(s,
                       {body},
                       Positions::reference,
                       parameters,
                       initial_curve,
                       target_curve,
                       schedule)
  {
    mutable_system = &s;
  }

  void
  MorphingOperator::add_dirichlet_targets(
    const double                               xi,
    std::map<types::global_dof_index, double> &targets)
  {
    morph->advance_to(xi);
    for (const auto &node : system.nodes)
      if (body_ids.count(node.body) && morph->is_constrained(node.dofs[0]))
        {
          const Point<3> x = morph->target_position(node.dofs[0]);
          const Point<3> X = system.reference_position(node);
          for (unsigned int d = 0; d < 3; ++d)
            targets[node.dofs[d]] = x[d] - X[d];
        }
  }

  void
  MorphingOperator::apply_to_reference(const double           xi,
                                       const ReferenceChange &change)
  {
    morph->advance_to(xi);
    for (const auto body : body_ids)
      change(body, [&](const Node<3> &node, const Point<3> &X) {
        return morph->is_constrained(node.dofs[0]) ?
                 morph->target_position(node.dofs[0]) :
                 X;
      });
  }

  void
  MorphingOperator::apply_to_reference(const double xi)
  {
    AssertThrow(
      mutable_system != nullptr,
      ExcMessage(
        "MorphingOperator::apply_to_reference(xi) needs the one-body constructor with a "
        "changeable system; pass the reference change otherwise."));
    apply_to_reference(
      xi,
      [this](
        const types::material_id                                          b,
        const std::function<Point<3>(const Node<3> &, const Point<3> &)> &map) {
        mutable_system->change_reference_configuration(b, map);
      });
  }

  unsigned int
  MorphingOperator::n_constrained_nodes() const
  {
    unsigned int n = 0;
    for (const auto &node : system.nodes)
      if (body_ids.count(node.body) && morph->is_constrained(node.dofs[0]))
        ++n;
    return n;
  }
} // namespace evar
