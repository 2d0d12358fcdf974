#pragma once

#include <modules/solver/stage.h>
#include <morphing/morphing_operator.h>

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
   */
  class PlacementStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm) override;

    void
    check_prerequisites(const std::vector<const Stage *> &stages_before) const override;

    void
    start() override;

    std::any
    save_state() const override;

    void
    restore_state(const std::any &state) override;

    void
    before_step(const double xi) override;

    void
    add_constraints(const double xi, std::map<types::global_dof_index, double> &targets) override;

    void
    end() override;

    /** C_T as the SG follows it: after the self-intersection guard of set-up (after start()). */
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

    /** The arc length of the proximal landing position on the vessel centreline (after start()), mm. */
    double
    landing_position() const
    {
      return landing;
    }

  private:
    std::vector<std::string>          body_names;
    std::vector<std::string>          contact_names;
    double                            crimped_diameter = 0.;
    double                            landing          = -1.;
    double                            minimum_clearance = 0.5;
    double                            diameter          = 0.;
    MorpherParameters                 morpher_parameters;
    ControlCurve                      c_t;
    std::unique_ptr<MorphingOperator> morphing;
    bool                              contact_on = false;
  };
} // namespace evar
