#pragma once

#include <modules/solver/stage.h>
#include <morphing/morphing_operator.h>

#include <map>
#include <memory>
#include <set>

namespace evar
{
  /**
   * SG placement (METHOD 4.3): map m on the current configuration of the
   * stent-graft bodies together (one Morpher: one set of frames, one guarded
   * target curve), starting from where they are at the stage start. For
   * xi < 1/2 the control curve moves from C_I onto C_T, t(xi) = t_I +
   * 2 xi (t_T - t_I), while dr = -xi (D - D0) crimps the SG to the diameter
   * D0; for xi >= 1/2 the curve stays at C_T and dr = (xi - 1)(D - D0)
   * re-expands it to where it started, with the 'Contact couplings' switched
   * on from the first step beyond xi = 1/2. Every SG node is prescribed, so
   * contact is a Signorini problem for the vessel.
   *
   * C_T is the vessel centreline over the SG's arc length from 'Proximal
   * landing position'. Before the first step the stage checks that the
   * span lies in the vessel and that the crimped SG clears the lumen (the
   * smallest clearance over the span and where it is are printed, and a
   * clearance below 'Minimum clearance' stops the run naming 'Crimped
   * diameter').
   *
   * 'Bend-free bodies' (empty by default, METHOD as published) names bodies
   * whose stress-free reference configuration is carried along with the
   * curve while it moves onto C_T (xi <= 1/2): per body a second Morpher
   * over its *reference* positions, in the slabs of map m, with the same
   * schedule of t and no radius change (map M, each slab rigidly from C_I to
   * C_X: C_T with its curvature scaled by r_x / r_X, the ratio of the
   * current to the reference radius in the slab, so that current and
   * reference fibres are stretched alike by the bend). Such a body then
   * holds (nearly) no stress from being bent onto C_T, only from the crimp
   * and the re-expansion. The reason: the slab map bends a body like a
   * continuum tube, an axial stretch of r / R_b on the outside of a bend of
   * radius R_b (0.44 for the SG in the 60 deg neck of the synthetic AAA, a
   * von Mises stress of order 10^5 MPa in the wires and a graft compressed
   * to 0.56 on the inside), where a real sine ring takes the bend by
   * rotating its struts at small strain and a real graft folds; released in
   * deployment, that artificial state springs back and inverts the graft.
   * What is lost: the straightening moment of the bent SG (doc/method.md
   * 4.3). Later stages that change the reference about a curve
   * (continuation) take reference_curve().
   *
   * Map m assigns every node to the slab of its reference position and
   * moves it from its current one (MorphingOperator::Positions::
   * current_in_reference_slabs): the nodes of a thickness edge stay in one
   * slab, and a bend-free body's reference moves with the same slab motion.
   */
  class PlacementStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm) override;

    void
    check_prerequisites(
      const std::vector<const Stage *> &stages_before) const override;

    void
    start() override;

    std::any
    save_state() const override;

    void
    restore_state(const std::any &state) override;

    void
    save_checkpoint(CheckpointOut &out) const override;

    void
    load_checkpoint(CheckpointIn &in) override;

    void
    before_step(const double xi) override;
    /** The crimp-and-move half ends at xi = 1/2, the re-expansion with
     * contact begins. */
    std::vector<double>
    path_kinks() const override
    {
      return {0.5};
    }

    void
    add_constraints(
      const double                               xi,
      std::map<types::global_dof_index, double> &targets) override;

    void
    end() override;

    /** C_T as the SG follows it: after the self-intersection guard of set-up
     * (after start()). */
    const ControlCurve &
    target_curve() const
    {
      return morphing->morpher().target_curve();
    }

    /** The stent-graft bodies. */
    const std::vector<std::string> &
    stent_graft_bodies() const
    {
      return body_names;
    }

    /**
     * The curve about which the stress-free reference of @p body lies after
     * this stage: C_X for a 'Bend-free body', C_I for every other (after
     * start()).
     */
    const ControlCurve &
    reference_curve(const types::material_id body) const
    {
      const auto it = bend_free.find(body);
      return it != bend_free.end() ? it->second.curve : c_i;
    }

    /** The arc length of the proximal landing position on the vessel centreline
     * (after start()), mm. */
    double
    landing_position() const
    {
      return landing;
    }

  private:
    /** What a cutback restores. */
    struct State
    {
      Morpher::State                               current;
      std::map<types::material_id, Morpher::State> reference;
      bool                                         contact_on = false;
    };

    std::vector<std::string>          body_names;
    std::vector<std::string>          contact_names;
    std::vector<std::string>          bend_free_names;
    double                            crimped_diameter  = 0.;
    double                            landing           = -1.;
    double                            minimum_clearance = 0.5;
    double                            diameter          = 0.;
    MorpherParameters                 morpher_parameters;
    ControlCurve                      c_i, c_t;
    std::unique_ptr<MorphingOperator> morphing;
    /** A 'Bend-free body': the curve C_X its reference follows and the map M
     * onto it. */
    struct BendFree
    {
      ControlCurve                      curve;
      std::shared_ptr<MorphingOperator> morphing;
    };
    std::map<types::material_id, BendFree> bend_free;
    bool                                   contact_on = false;

    /**
     * Mean current over mean reference radius about C_I of @p body's nodes
     * in each slab (slabs of the reference positions; empty slabs
     * interpolated). Collective.
     */
    std::vector<double>
    radius_ratio(const types::material_id body) const;
  };
} // namespace evar
