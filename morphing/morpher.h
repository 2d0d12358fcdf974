#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <morphing/control_curve.h>
#include <morphing/curve_frames.h>
#include <morphing/morphing_schedule.h>
#include <morphing/self_intersection_guard.h>

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace evar
{
  using namespace dealii;

  /** Parameters of the morphing operator (subsection of the caller's choice).
   */
  struct MorpherParameters
  {
    /** eps_r > 1 of (E11). */
    double self_intersection_tolerance = 1.5;
    /** Upper bound of smoothing sweeps of the guard (E12). */
    unsigned int max_smoothing_sweeps = 10000;
    /** Hint for the normal n^1 of the freely chosen first frame (E7). */
    Tensor<1, 3> first_normal;
    /**
     * Largest rotation of the first tangent per transport sub-step of (E8),
     * rad: advance_to() subdivides a pseudo-time step so that the first
     * frame is transported in steps of at most this angle.
     */
    double max_frame_rotation = 2. * numbers::PI / 180.;
    /**
     * Apply the guard (E11, E12) to C_T once at set-up, with the largest
     * radius change of the schedule, so that the curves of the path (E10)
     * between C_I and the guarded C_T normally need no guarding: the guard
     * at each xi (always applied as a safety) is discontinuous in xi
     * whenever it acts (the smoothed sets and the number of sweeps change
     * in steps), the path of a pre-guarded C_T is smooth.
     */
    bool guard_target_curve = true;
    /**
     * Smooth a curve that violates (E11) (the guard, E12). False for a map
     * whose curve does not move (C_I = C_T, e.g. the continuation of a
     * reference that lies along a bent curve): smoothing would move the
     * body's reference sideways where it is bent. Such a map only must not
     * fold a slab, so every evaluation checks r_kappa^j > r_max^j + dr (the
     * guard's condition with eps_r = 1) and throws naming the curve point
     * otherwise; guard_target_curve is then ignored.
     */
    bool smooth_curve = true;
    /**
     * How a node's target follows the frames (see Morpher): false (METHOD
     * 2 as published, 'rigid') moves each node rigidly with the frame of its
     * own curve point; true ('linear') blends the rigid motions of its own
     * and of the neighbouring curve point on its side, linearly in its
     * axial distance, so the map is continuous across the slab boundaries.
     */
    bool interpolate_slabs = true;

    MorpherParameters();

    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm);
  };

  /**
   * The morphing operator of METHOD section 2: moves the nodes of a
   * tube-like body so that it follows a control curve C(xi) driven by a
   * MorphingSchedule, purely geometrically. It only sees node reference
   * positions and returns target positions; how they are used (Dirichlet
   * targets for a map m on the current configuration, or new reference
   * coordinates for a map M on the stress-free configuration) is the
   * caller's business.
   *
   * Set-up (constructor): each node i (identified by a global id) is
   * assigned to the curve point j of the curve C(s(0)) whose slab contains
   * it (E9): the slab of j lies between the planes normal to t^j at half
   * the distance to the neighbouring points, -h_-^j <= (x - x_C^j).t^j <
   * h_+^j, infinite radially; the end slabs extend to infinity so nodes
   * beyond the ends go to the end points. If several slabs contain a node
   * (curved C) the nearest curve point wins, if none does (convex side of a
   * curved C) the nearest curve point is taken; ties go to the lower j. The
   * node keeps local cylindrical coordinates (r, theta, z) in the frame of
   * its point, x = x_C^j + r (n^j cos theta + b^j sin theta) + z t^j (E9).
   *
   * Slab interpolation (MorpherParameters::interpolate_slabs, default): the
   * rigid slab map of (E9) jumps at a slab boundary by the rotation between
   * two neighbouring frames, r dphi (0.1 mm at r = 12.5 mm in a 60 deg bend
   * over 0.26 mm slabs), which inverts an element thinner than that whose
   * nodes straddle the boundary (the paper preset's 0.165 mm wire
   * elements). With interpolation a node of slab j whose axial coordinate
   * in the assignment configuration is z also keeps its coordinates
   * (r_k, theta_k, z_k) in the frame of the neighbour k = j + 1 (z >= 0) or
   * j - 1 (z < 0), and its target is the blend
   * x = (1 - w) x^j + w x^k, w = |z| / |x_C^k - x_C^j| (clamped to [0, 1];
   * w = 0 beyond the end points) of the two rigid targets (E9, E13). On a
   * straight assignment curve w = 1/2 from both sides of a boundary, so the
   * map is continuous; it is the identity at xi = 0 for any curve, rigid
   * (and equal to E9) where the curve is straight, and differs from E9 in a
   * bend by O(r dphi), the jump it removes.
   * Assignment, coordinates and frames depend only on the curves and on the
   * node's own position, so a rank may pass any subset of the nodes (e.g.
   * its locally relevant ones) and gets the same targets for them as in a
   * serial run. The only collective operation is the constructor, which
   * reduces the largest node radius of each set A^j over @p comm for the
   * guard (E11).
   *
   * Unless disabled (MorpherParameters::guard_target_curve), C_T is guarded
   * (E11, E12) once at set-up with the schedule's largest radius.
   *
   * At pseudo-time xi (advance_to()): C(xi) = (1-s) C_I + s C_T, s = s(xi)
   * (E10); the self-intersection guard (E11, E12) with radii
   * r^i + dr(xi) - dr(0) over the sets not yet released (guard_radius()); the
   * first frame is transported from the previous pseudo-time (E8, in sub-steps
   * of at most max_frame_rotation) and the others follow by (E7); targets x^i =
   * x_C^j + (r^i + dr(xi) - dr(0)) e_r + z^i t^j (E9, E13) for the nodes of
   * sets not released.
   *
   * The node positions passed to the constructor are the configuration at
   * xi = 0 of the first schedule: they must lie along C(s(0)) (normally
   * C_I), which must satisfy (E11) (checked). To continue from one EVAR
   * stage to the next without a jump in the frames (e.g. placement, then
   * deployment) keep the object and call set_schedule().
   */
  class Morpher
  {
  public:
    /** Global node id (a DoF or vertex index; any unique 64-bit number). */
    using NodeId = std::uint64_t;

    /** Local cylindrical coordinates (E9) of a node in the frame of point j. */
    struct LocalCoordinates
    {
      unsigned int curve_point = 0;
      double       r           = 0.; ///< mm, at xi = 0
      double       theta       = 0.; ///< rad, from n^j towards b^j
      double       z           = 0.; ///< mm, along t^j
      /** Slab interpolation: the neighbouring point k, the weight w of its
       * rigid target and the node's coordinates in its frame (w = 0: none).
       */
      unsigned int blend_point  = 0;
      double       blend_weight = 0.;
      double       blend_r      = 0.;
      double       blend_theta  = 0.;
      double       blend_z      = 0.;
    };

    /** What is needed to return to an earlier pseudo-time (step cutting). */
    struct State
    {
      double     xi = 0.;
      CurveFrame first_frame;
    };

    Morpher(const MorpherParameters     &parameters,
            const ControlCurve          &initial_curve,
            const ControlCurve          &target_curve,
            const MorphingSchedule      &schedule,
            const std::vector<NodeId>   &node_ids,
            const std::vector<Point<3>> &node_positions,
            const MPI_Comm               comm = MPI_COMM_SELF);

    /**
     * As above, but each node is assigned to the slab that holds
     * @p slab_positions[i], while its local coordinates are those of
     * @p node_positions[i] in that slab's frame. With the current positions
     * as @p slab_positions and the reference positions as @p node_positions,
     * a map M moves every node's reference with the same rigid slab motion
     * as a map m of the same curves moves its current position (no node is
     * split between two slabs by the gap between x and X).
     */
    Morpher(const MorpherParameters     &parameters,
            const ControlCurve          &initial_curve,
            const ControlCurve          &target_curve,
            const MorphingSchedule      &schedule,
            const std::vector<NodeId>   &node_ids,
            const std::vector<Point<3>> &node_positions,
            const std::vector<Point<3>> &slab_positions,
            const MPI_Comm               comm);

    /**
     * Continue with another schedule (the next EVAR stage); its xi starts at
     * 0 again, the first frame is transported on from the current state, and
     * radii keep referring to dr(0) of the first schedule's configuration
     * plus the new schedule's dr(xi) (so a new schedule should start where
     * the previous one ended).
     */
    void
    set_schedule(const MorphingSchedule &schedule);

    /**
     * Move to pseudo-time @p xi of the current schedule (forwards or
     * backwards): curve, guard, first-frame transport (E8) from the current
     * state, frames (E7). Not collective.
     */
    void
    advance_to(const double xi);

    /** The current pseudo-time xi of the current schedule. */
    double
    pseudo_time() const
    {
      return state_.xi;
    }

    /** The current state, to restore() after a failed step. */
    State
    state() const
    {
      return state_;
    }

    /** Reset to a state returned by state() (e.g. after a failed step). */
    void
    restore(const State &state);

    /** The control curve at the current pseudo-time (after the guard). */
    const ControlCurve &
    curve() const
    {
      return curve_;
    }

    /** Rotation-minimising frames along curve(). */
    const std::vector<CurveFrame> &
    frames() const
    {
      return frames_;
    }

    /** What the guard did to C_T at set-up (guard_target_curve). */
    const SelfIntersectionGuardResult &
    target_guard_result() const
    {
      return target_guard_result_;
    }

    /** C_T as used (after the set-up guard, if enabled). */
    const ControlCurve &
    target_curve() const
    {
      return target_curve_;
    }

    /** What the guard did at the current pseudo-time. */
    const SelfIntersectionGuardResult &
    guard_result() const
    {
      return guard_result_;
    }

    /** Number of nodes this object knows. */
    unsigned int
    n_nodes() const
    {
      return ids_.size();
    }

    /** Whether node @p id was passed to the constructor. */
    bool
    knows(const NodeId id) const
    {
      return index_.count(id) > 0;
    }

    /** Curve point j and local cylindrical coordinates (E9) of node @p id. */
    const LocalCoordinates &
    local_coordinates(const NodeId id) const;

    /** Whether node @p id is still in a set A^j (prescribed) at the current xi.
     */
    bool
    is_constrained(const NodeId id) const;

    /**
     * Target position (E9, E13), mm, of node @p id at the current xi; throws
     * if the node is unknown or released.
     */
    Point<3>
    target_position(const NodeId id) const;

    /**
     * Target positions of all nodes this object knows that are still in a
     * set, in the order of the constructor's list. For a map m: Dirichlet
     * value u = target - X of the node; for a map M: the new reference
     * position of the node.
     */
    std::vector<std::pair<NodeId, Point<3>>>
    target_positions() const;

    /** Largest node radius r_max^j of each set at xi = 0 (over all ranks), mm.
     */
    const std::vector<double> &
    max_radius() const
    {
      return max_radius_;
    }

    /**
     * Radius per curve point used by the guard (E11) at xi = 0, mm:
     * max_radius(), except at points with an empty set between non-empty
     * ones (n_C finer than the body's node layers), which take the larger
     * r_max of the nearest non-empty sets on either side; without this the
     * guard would leave those points unconstrained and the smoothing would
     * pile the curvature up there.
     */
    const std::vector<double> &
    guard_radius() const
    {
      return guard_radius_;
    }

  private:
    /** Rigid target (E9, E13) of a node at radius @p r0 (at xi = 0), angle
     * @p theta and axial coordinate @p z in the frame of curve point @p j. */
    Point<3>
    rigid_target(const NodeId       id,
                 const unsigned int j,
                 const double       r0,
                 const double       theta,
                 const double       z) const;

    /** C(xi) after the guard, and the guard's report. */
    std::vector<Point<3>>
    guarded_curve(const double xi, SelfIntersectionGuardResult &report) const;

    MorpherParameters parameters_;
    ControlCurve      initial_curve_;
    ControlCurve      target_curve_;
    MorphingSchedule  schedule_;
    double            dr0_ = 0.;

    std::vector<NodeId>                  ids_;
    std::vector<LocalCoordinates>        coordinates_;
    std::unordered_map<NodeId, unsigned> index_;
    std::vector<double>                  max_radius_;
    std::vector<double>                  guard_radius_;

    State                       state_;
    ControlCurve                curve_;
    std::vector<CurveFrame>     frames_;
    std::vector<bool>           released_;
    double                      dr_ = 0.;
    SelfIntersectionGuardResult guard_result_;
    SelfIntersectionGuardResult target_guard_result_;
  };

  class CheckpointOut;
  class CheckpointIn;

  /** A Morpher::State into a checkpoint (xi and the first frame). */
  void
  write_morpher_state(CheckpointOut &out, const Morpher::State &state);

  Morpher::State
  read_morpher_state(CheckpointIn &in);
} // namespace evar
