#include <deal.II/base/exceptions.h>
#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>

#include <modules/core/checkpoint.h>
#include <morphing/morpher.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace evar
{
  MorpherParameters::MorpherParameters()
  {
    first_normal[0] = 1.;
  }



  void
  MorpherParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Self-intersection tolerance",
      "1.5",
      Patterns::Double(1.),
      "eps_r of the self-intersection guard (E11): the curvature radius of "
      "the control curve at each point must exceed eps_r times the largest "
      "node radius of its set, otherwise the curve is smoothed locally (E12). "
      "Dimensionless, > 1. Not published; 1.5 keeps the inner side of a bent "
      "tube from folding with a margin for the faceting of the mesh.");
    prm.declare_entry("Maximum smoothing sweeps",
                      "10000",
                      Patterns::Integer(1),
                      "Upper bound on the Laplacian smoothing sweeps of the "
                      "guard (E12) per curve evaluation; exceeding it is an "
                      "error. Dimensionless, >= 1.");
    prm.declare_entry(
      "First normal",
      "1, 0, 0",
      Patterns::List(Patterns::Double(), 3, 3),
      "Direction (x, y, z; any length, dimensionless) whose "
      "part normal to the first tangent gives the normal n^1 "
      "of the freely chosen first frame (E7). If it is (nearly) "
      "parallel to the tangent, the coordinate axis least "
      "aligned with the tangent is used instead.");
    prm.declare_entry(
      "Guard target curve at set-up",
      "true",
      Patterns::Bool(),
      "Apply the self-intersection guard (E11, E12) to the target curve C_T "
      "once at set-up (with the largest radius change of the schedule), so "
      "that the interpolated curves (E10) normally need no guarding and the "
      "morph stays smooth in pseudo-time. The guard is applied at every "
      "pseudo-time in any case; where it acts there, the targets change in "
      "small jumps from one pseudo-time step to the next.");
    prm.declare_entry("Maximum frame rotation per sub-step",
                      "2",
                      Patterns::Double(0.),
                      "Largest rotation of the first tangent between two "
                      "transports of the first frame in pseudo-time (E8); "
                      "larger pseudo-time steps are subdivided. Units: "
                      "degrees, > 0.");
    prm.declare_entry(
      "Slab interpolation",
      "linear",
      Patterns::Selection("linear|rigid"),
      "How a node follows the frames of the control curve. 'rigid' (METHOD 2 "
      "as published): rigidly with the frame of its own curve point (E9), so "
      "the map jumps at each slab boundary by the rotation between two "
      "neighbouring frames, r dphi, and inverts elements thinner than that "
      "whose nodes straddle a boundary in a bend. 'linear': the blend of the "
      "rigid motions of its own and the neighbouring point, linear in its "
      "axial coordinate, continuous across the boundaries (the rigid map on "
      "straight parts of the curve).");
  }



  void
  MorpherParameters::parse_parameters(ParameterHandler &prm)
  {
    self_intersection_tolerance = prm.get_double("Self-intersection tolerance");
    AssertThrow(self_intersection_tolerance > 1.,
                ExcMessage("'Self-intersection tolerance' eps_r (E11) must be "
                           "greater than 1."));
    max_smoothing_sweeps = prm.get_integer("Maximum smoothing sweeps");
    const auto v         = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("First normal")));
    for (unsigned int d = 0; d < 3; ++d)
      first_normal[d] = v[d];
    max_frame_rotation = prm.get_double("Maximum frame rotation per sub-step") *
                         numbers::PI / 180.;
    AssertThrow(max_frame_rotation > 0.,
                ExcMessage("'Maximum frame rotation per sub-step' must be "
                           "positive (degrees)."));
    guard_target_curve = prm.get_bool("Guard target curve at set-up");
    interpolate_slabs  = (prm.get("Slab interpolation") == "linear");
  }



  Morpher::Morpher(const MorpherParameters     &parameters,
                   const ControlCurve          &initial_curve,
                   const ControlCurve          &target_curve,
                   const MorphingSchedule      &schedule,
                   const std::vector<NodeId>   &node_ids,
                   const std::vector<Point<3>> &node_positions,
                   const MPI_Comm               comm)
    : Morpher(parameters,
              initial_curve,
              target_curve,
              schedule,
              node_ids,
              node_positions,
              node_positions,
              comm)
  {}

  Morpher::Morpher(const MorpherParameters     &parameters,
                   const ControlCurve          &initial_curve,
                   const ControlCurve          &target_curve,
                   const MorphingSchedule      &schedule,
                   const std::vector<NodeId>   &node_ids,
                   const std::vector<Point<3>> &node_positions,
                   const std::vector<Point<3>> &slab_positions,
                   const MPI_Comm               comm)
    : parameters_(parameters)
    , initial_curve_(initial_curve)
    , target_curve_(target_curve)
    , schedule_(schedule)
    , ids_(node_ids)
  {
    const unsigned int n_C = initial_curve.n_points();
    AssertThrow(target_curve.n_points() == n_C,
                ExcMessage("Morpher: initial and target curves need the same "
                           "number of points (correspondence by index)."));
    AssertThrow(node_ids.size() == node_positions.size() &&
                  slab_positions.size() == node_positions.size(),
                ExcMessage("Morpher: one position per node id needed."));
    dr0_ = schedule_.radius_change(0.);

    // The configuration the nodes are given in: C(s(0)), unguarded.
    const ControlCurve assignment_curve =
      interpolate(initial_curve_, target_curve_, schedule_.curve_parameter(0.));
    const auto &x = assignment_curve.points();
    const auto  t = curve_tangents(x);
    const auto  frames =
      rotation_minimising_frames(assignment_curve,
                                 initial_frame(t[0], parameters_.first_normal));
    std::vector<double> h_minus(n_C), h_plus(n_C);
    for (unsigned int j = 0; j < n_C; ++j)
      {
        h_minus[j] = (j == 0 ? std::numeric_limits<double>::infinity() :
                               0.5 * x[j].distance(x[j - 1]));
        h_plus[j]  = (j == n_C - 1 ? std::numeric_limits<double>::infinity() :
                                     0.5 * x[j + 1].distance(x[j]));
      }

    // Slab assignment (E9) and local cylindrical coordinates.
    coordinates_.resize(ids_.size());
    max_radius_.assign(n_C, 0.);
    for (unsigned int i = 0; i < ids_.size(); ++i)
      {
        AssertThrow(index_.emplace(ids_[i], i).second,
                    ExcMessage("Morpher: node id " + std::to_string(ids_[i]) +
                               " passed twice."));
        const Point<3> &p          = slab_positions[i];
        unsigned int    best       = n_C;
        double          best_d2    = std::numeric_limits<double>::infinity();
        unsigned int    nearest    = 0;
        double          nearest_d2 = std::numeric_limits<double>::infinity();
        for (unsigned int j = 0; j < n_C; ++j)
          {
            const Tensor<1, 3> d  = p - x[j];
            const double       d2 = d.norm_square();
            if (d2 < nearest_d2)
              {
                nearest_d2 = d2;
                nearest    = j;
              }
            const double z = d * t[j];
            if (z >= -h_minus[j] && z < h_plus[j] && d2 < best_d2)
              {
                best_d2 = d2;
                best    = j;
              }
          }
        const unsigned int j = (best < n_C ? best : nearest);
        const Tensor<1, 3> d = node_positions[i] - x[j];
        LocalCoordinates  &c = coordinates_[i];
        c.curve_point        = j;
        c.z                  = d * frames[j].tangent;
        const double dn      = d * frames[j].normal;
        const double db      = d * frames[j].binormal;
        c.r                  = std::sqrt(dn * dn + db * db);
        c.theta              = std::atan2(db, dn);
        max_radius_[j]       = std::max(max_radius_[j], c.r);
        // Slab interpolation: the neighbour on the node's side of x_C^j and
        // the weight of its frame, from the same position as the assignment.
        const double z_slab = (p - x[j]) * t[j];
        const int    k      = (z_slab >= 0. ? int(j) + 1 : int(j) - 1);
        if (parameters_.interpolate_slabs && k >= 0 && k < int(n_C))
          {
            const Tensor<1, 3> dk = node_positions[i] - x[k];
            c.blend_point         = k;
            c.blend_weight =
              std::clamp(std::abs(z_slab) / x[k].distance(x[j]), 0., 1.);
            c.blend_z        = dk * frames[k].tangent;
            const double dnk = dk * frames[k].normal;
            const double dbk = dk * frames[k].binormal;
            c.blend_r        = std::sqrt(dnk * dnk + dbk * dbk);
            c.blend_theta    = std::atan2(dbk, dnk);
          }
      }
    // The guard needs the outermost node of each set on every rank.
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      {
        std::vector<double> global(n_C);
        Utilities::MPI::max(max_radius_, comm, global);
        max_radius_ = global;
      }

    // Radius for the guard: (E11) is undefined at a point whose set is
    // empty (n_C finer than the body's node layers); the body passes such a
    // point all the same, so it takes the larger r_max of the nearest
    // non-empty sets on either side. Points beyond the body's ends keep 0.
    guard_radius_ = max_radius_;
    {
      std::vector<double> left(n_C, 0.), right(n_C, 0.);
      std::vector<bool>   has_left(n_C, false), has_right(n_C, false);
      for (unsigned int j = 0; j < n_C; ++j)
        if (max_radius_[j] > 0.)
          left[j] = max_radius_[j], has_left[j] = true;
        else if (j > 0)
          left[j] = left[j - 1], has_left[j] = has_left[j - 1];
      for (unsigned int j = n_C; j-- > 0;)
        if (max_radius_[j] > 0.)
          right[j] = max_radius_[j], has_right[j] = true;
        else if (j + 1 < n_C)
          right[j] = right[j + 1], has_right[j] = has_right[j + 1];
      for (unsigned int j = 0; j < n_C; ++j)
        if (max_radius_[j] == 0. && has_left[j] && has_right[j])
          guard_radius_[j] = std::max(left[j], right[j]);
    }

    // Guard C_T once (see MorpherParameters::guard_target_curve) with the
    // largest radius the schedule reaches (on 101 pseudo-times).
    if (parameters_.guard_target_curve && parameters_.smooth_curve)
      {
        double dr_max = 0.;
        for (unsigned int k = 0; k <= 100; ++k)
          dr_max = std::max(dr_max, schedule_.radius_change(k / 100.) - dr0_);
        std::vector<double> radius(n_C, 0.);
        for (unsigned int j = 0; j < n_C; ++j)
          if (guard_radius_[j] > 0.)
            radius[j] = guard_radius_[j] + dr_max;
        std::vector<Point<3>> y = target_curve_.points();
        target_guard_result_ =
          apply_self_intersection_guard(y,
                                        radius,
                                        parameters_.self_intersection_tolerance,
                                        parameters_.max_smoothing_sweeps);
        target_curve_ = ControlCurve(y);
        AssertThrow(target_guard_result_.n_sweeps == 0 ||
                      schedule_.curve_parameter(0.) == 0.,
                    ExcMessage(
                      "Morpher: the body is given along a curve through C_T "
                      "(curve parameter s(0) > 0), but C_T violates the "
                      "self-intersection guard (E11) and had to be "
                      "smoothed; the body cannot be given along it. Set the "
                      "body up on C_I (s(0) = 0) or give a smoother C_T."));
      }

    // State at xi = 0: the freely chosen first frame.
    state_.xi          = 0.;
    state_.first_frame = frames[0];
    restore(state_);
    AssertThrow(guard_result_.n_sweeps == 0,
                ExcMessage("Morpher: the control curve at xi = 0 (where the "
                           "body's nodes are given) violates the "
                           "self-intersection guard (E11); the body cannot be "
                           "given along it. Start from a curve whose "
                           "curvature radius exceeds eps_r times the body "
                           "radius (normally the straight C_I)."));
  }



  std::vector<Point<3>>
  Morpher::guarded_curve(const double                 xi,
                         SelfIntersectionGuardResult &report) const
  {
    const unsigned int    n_C = initial_curve_.n_points();
    std::vector<Point<3>> x =
      interpolate(initial_curve_, target_curve_, schedule_.curve_parameter(xi))
        .points();
    const double        dr = schedule_.radius_change(xi) - dr0_;
    std::vector<double> radius(n_C, 0.);
    for (unsigned int j = 0; j < n_C; ++j)
      if (guard_radius_[j] > 0. && !schedule_.is_released(j, n_C, xi))
        radius[j] = std::max(0., guard_radius_[j] + dr);
    if (!parameters_.smooth_curve)
      {
        // No smoothing: only check that no slab folds (eps_r = 1).
        const auto ratio = self_intersection_ratios(x, radius);
        report           = SelfIntersectionGuardResult();
        report.min_ratio = std::numeric_limits<double>::infinity();
        for (unsigned int j = 0; j < n_C; ++j)
          {
            report.min_ratio = std::min(report.min_ratio, ratio[j]);
            if (!(ratio[j] > 1.))
              {
                std::ostringstream msg;
                msg << std::setprecision(6) << "Morpher: at xi = " << xi
                    << " the curve's curvature radius at point " << j << " of "
                    << n_C << " (" << ratio[j] * radius[j]
                    << " mm) is not larger than the body's radius there ("
                    << radius[j]
                    << " mm): the map would fold the body on the inside of "
                       "the bend (the curve of this map is not smoothed).";
                AssertThrow(false, ExcMessage(msg.str()));
              }
          }
        return x;
      }
    report =
      apply_self_intersection_guard(x,
                                    radius,
                                    parameters_.self_intersection_tolerance,
                                    parameters_.max_smoothing_sweeps);
    return x;
  }



  void
  Morpher::restore(const State &state)
  {
    state_  = state;
    curve_  = ControlCurve(guarded_curve(state_.xi, guard_result_));
    frames_ = rotation_minimising_frames(curve_, state_.first_frame);
    dr_     = schedule_.radius_change(state_.xi);
    released_.resize(curve_.n_points());
    for (unsigned int j = 0; j < released_.size(); ++j)
      released_[j] = schedule_.is_released(j, released_.size(), state_.xi);
  }



  void
  Morpher::advance_to(const double xi)
  {
    AssertThrow(xi >= 0. && xi <= 1.,
                ExcMessage("Morpher: pseudo-time xi = " + std::to_string(xi) +
                           " outside [0, 1]."));
    SelfIntersectionGuardResult report;
    const auto                  x_new = guarded_curve(xi, report);
    const Tensor<1, 3>          t_new = curve_tangents(x_new)[0];
    const double                angle =
      std::acos(std::clamp(state_.first_frame.tangent * t_new, -1., 1.));
    const unsigned int n_sub =
      std::max(1., std::ceil(angle / parameters_.max_frame_rotation));

    // First-frame transport in pseudo-time (E8), in sub-steps.
    CurveFrame frame = state_.first_frame;
    for (unsigned int k = 1; k < n_sub; ++k)
      {
        const double xi_k = state_.xi + (xi - state_.xi) * k / n_sub;
        SelfIntersectionGuardResult r;
        frame =
          transport_frame(frame, curve_tangents(guarded_curve(xi_k, r))[0]);
      }
    frame = transport_frame(frame, t_new);

    State s;
    s.xi          = xi;
    s.first_frame = frame;
    restore(s);
  }



  void
  Morpher::set_schedule(const MorphingSchedule &schedule)
  {
    const CurveFrame frame = state_.first_frame;
    schedule_              = schedule;
    State s;
    s.xi = 0.;
    SelfIntersectionGuardResult r;
    s.first_frame =
      transport_frame(frame, curve_tangents(guarded_curve(0., r))[0]);
    restore(s);
  }



  const Morpher::LocalCoordinates &
  Morpher::local_coordinates(const NodeId id) const
  {
    const auto it = index_.find(id);
    AssertThrow(it != index_.end(),
                ExcMessage("Morpher: unknown node id " + std::to_string(id) +
                           "."));
    return coordinates_[it->second];
  }



  bool
  Morpher::is_constrained(const NodeId id) const
  {
    return !released_[local_coordinates(id).curve_point];
  }



  Point<3>
  Morpher::target_position(const NodeId id) const
  {
    const LocalCoordinates &c = local_coordinates(id);
    AssertThrow(!released_[c.curve_point],
                ExcMessage("Morpher: node " + std::to_string(id) +
                           " is released at xi = " + std::to_string(state_.xi) +
                           "; it has no target."));
    const Point<3> x = rigid_target(id, c.curve_point, c.r, c.theta, c.z);
    if (c.blend_weight == 0.)
      return x;
    const Point<3> x_k =
      rigid_target(id, c.blend_point, c.blend_r, c.blend_theta, c.blend_z);
    return Point<3>((1. - c.blend_weight) * x + c.blend_weight * x_k);
  }



  Point<3>
  Morpher::rigid_target(const NodeId       id,
                        const unsigned int j,
                        const double       r0,
                        const double       theta,
                        const double       z) const
  {
    const double r = r0 + dr_ - dr0_;
    AssertThrow(r >= 0.,
                ExcMessage("Morpher: the radius change (E13) makes the radius "
                           "of node " +
                           std::to_string(id) + " negative (" +
                           std::to_string(r) +
                           " mm). Check 'Radius change' of the schedule."));
    const CurveFrame  &f = frames_[j];
    const Tensor<1, 3> e_r =
      std::cos(theta) * f.normal + std::sin(theta) * f.binormal;
    return curve_.point(j) + r * e_r + z * f.tangent;
  }



  std::vector<std::pair<Morpher::NodeId, Point<3>>>
  Morpher::target_positions() const
  {
    std::vector<std::pair<NodeId, Point<3>>> result;
    result.reserve(ids_.size());
    for (unsigned int i = 0; i < ids_.size(); ++i)
      if (!released_[coordinates_[i].curve_point])
        result.emplace_back(ids_[i], target_position(ids_[i]));
    return result;
  }

  void
  write_morpher_state(CheckpointOut &out, const Morpher::State &state)
  {
    out.write(state.xi);
    out.write(state.first_frame.tangent);
    out.write(state.first_frame.normal);
    out.write(state.first_frame.binormal);
  }

  Morpher::State
  read_morpher_state(CheckpointIn &in)
  {
    Morpher::State s;
    in.read(s.xi);
    in.read(s.first_frame.tangent);
    in.read(s.first_frame.normal);
    in.read(s.first_frame.binormal);
    return s;
  }
} // namespace evar
