#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/core/solid_system.h>
#include <modules/geometry/model_geometry.h>
#include <morphing/control_curve.h>
#include <morphing/morpher.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

/**
 * @file
 * What the EVAR stages of METHOD section 4 share: the control curves C_I and
 * C_T, the lumen around a curve, the covered part of a curve, and the
 * checks that stop a run with a message naming the parameter.
 */
namespace evar
{
  namespace stent_graft
  {
    /** The model geometry of the run, or a message naming what is missing (@p
     * stage needs it). */
    const ModelGeometry &
    model_geometry(const std::shared_ptr<const ModelGeometry> &geometry,
                   const std::string                          &stage);

    /** C_I (METHOD 2, 4): the straight SG centreline of the model with its n_C
     * points. */
    ControlCurve
    initial_curve(const ModelGeometry &geometry);

    /**
     * C_T (METHOD 4): the vessel centreline from arc length @p landing_position
     * over the SG length with as many points as C_I. Throws naming
     * @p parameter if the span leaves the vessel centreline.
     */
    ControlCurve
    target_curve(const ModelGeometry &geometry,
                 const double         landing_position,
                 const std::string   &parameter);

    /** The arc length of the proximal landing position of the model (start of
     * its proximal landing zone). */
    double
    default_landing_position(const ModelGeometry &geometry);

    /**
     * Smallest distance (mm) from each point x_C^j of @p curve to the vessel
     * lumen (nodes of faces with ids @p lumen_ids, current positions) in the
     * slab of j (between the planes normal to t^j halfway to its
     * neighbours), over all ranks; slabs without a lumen node between two
     * that have one take the linear interpolation of those (the slabs of a
     * fine control curve are thinner than the lumen's node rings), slabs
     * beyond the lumen's first and last node +inf. Collective.
     */
    std::vector<double>
    lumen_radius_along(const SolidSystem<3>               &system,
                       const ControlCurve                 &curve,
                       const std::set<types::boundary_id> &lumen_ids);

    /**
     * Where the point @p p projects onto the polyline @p curve: its arc
     * length if the nearest point of the polyline is inside it, or a value
     * outside [0, length] (negative before the first point, larger than the
     * length after the last) if the nearest point is an end point and @p p
     * lies beyond it.
     */
    double
    projected_arc_length(const ControlCurve &curve, const Point<3> &p);

    /**
     * The curve point whose slab (between the planes normal to t^j halfway
     * to its neighbours) holds @p p, the nearest such point if several do;
     * numbers::invalid_unsigned_int if none (beyond the ends). @p tangents
     * are curve_tangents(curve.points()).
     */
    unsigned int
    slab_of(const ControlCurve              &curve,
            const std::vector<Tensor<1, 3>> &tangents,
            const Point<3>                  &p);

    /**
     * Mean diameter (mm) of the nodes of @p bodies (current positions) about
     * each point of @p curve: twice the mean distance from the curve's
     * tangent line of the nodes in the slab of j, over all ranks; NaN where
     * the slab holds no node (METHOD 6: stent diameter along the arc length).
     * Collective.
     */
    std::vector<double>
    diameter_profile(const SolidSystem<3>               &system,
                     const std::set<types::material_id> &bodies,
                     const ControlCurve                 &curve);

    /** Declare MorpherParameters in a subsection 'Morphing' of the current one
     * (a stage's morphing settings). */
    void
    declare_morpher_parameters(ParameterHandler &prm);

    /** Parse what declare_morpher_parameters() declared into @p parameters. */
    void
    parse_morpher_parameters(ParameterHandler  &prm,
                             MorpherParameters &parameters);

    /** Body ids of the names in @p names (a stage parameter @p parameter); throws naming the unknown name. */
    std::set<types::material_id>
    body_ids(
      const std::vector<std::string>                               &names,
      const std::vector<std::string>                               &known,
      const std::function<types::material_id(const std::string &)> &id_of,
      const std::string                                            &parameter);
  } // namespace stent_graft
} // namespace evar
