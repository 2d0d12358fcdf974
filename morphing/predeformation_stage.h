#pragma once

#include <modules/solver/stage.h>
#include <morphing/morphing_operator.h>

#include <memory>

namespace evar
{
  /**
   * Stent predeformation (METHOD 4.2): map M on the reference configuration
   * of 'Bodies' (the stent) only, a radius change dr(xi) = xi (D_Pre - D)/2
   * about the fixed curve C_I (the SG centreline of the model, or 'Axis'),
   * D_Pre = (1 + 'Predeformation') D. The current configuration stays and
   * then follows equilibrium at every step, so stent and graft (tied) take
   * the residual stress state of the predeformed SG. Keep the SG free of
   * the vessel here (no contact) and hold it only against rigid-body motion,
   * e.g. with a very soft spring on the graft outer surface (METHOD 6) set in
   * the stage's 'Load values'. Before each step, 'Predictor bodies' (stent
   * and graft) are moved radially by the step's radius change, so Newton
   * starts near the new equilibrium.
   */
  class PredeformationStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm) override;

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
    /** before_step() moves the predictor bodies radially by the step's
     * radius change. */
    bool
    has_own_predictor() const override
    {
      return true;
    }

    /** D (mm) and D_Pre (mm) of the stage (after start()). */
    double
    nominal_diameter() const
    {
      return diameter;
    }

    double
    predeformed_diameter() const
    {
      return (1. + predeformation) * diameter;
    }

    double
    predeformation_ratio() const
    {
      return predeformation;
    }

  private:
    std::vector<std::string>          body_names;
    std::vector<std::string>          predictor_names;
    std::set<types::material_id>      predictor_bodies;
    ControlCurve                      curve;
    std::vector<Tensor<1, 3>>         tangents;
    double                            xi_done        = 0.;
    double                            predeformation = 0.15;
    double                            diameter       = 0.;
    std::string                       axis;
    MorpherParameters                 morpher_parameters;
    std::unique_ptr<MorphingOperator> morphing;
  };
} // namespace evar
