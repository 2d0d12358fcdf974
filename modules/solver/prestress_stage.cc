// Stage "prestress": MULF prestressing (METHOD 4.1).
#include <deal.II/base/conditional_ostream.h>

#include <modules/core/parameter_tools.h>
#include <modules/solver/stage.h>

namespace evar
{
  /**
   * MULF, the modified updated Lagrangian formulation (Gee, Foerster, Wall
   * 2010; METHOD 4.1): after every converged load step
   * F_p <- (I + Grad u) F_p at every quadrature point of the prestressed
   * bodies and u = 0 there, so the geometry stays the imaged one while the
   * stress builds up. At the end the load is held and the fold repeated
   * until max |u| of a hold step is below the tolerance.
   */
  class PrestressStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Prestressed bodies",
        "",
        Patterns::List(Patterns::Anything()),
        "Names of the bodies whose deformation is folded into F_p (at least one).");
      prm.declare_entry(
        "Maximum hold steps",
        "20",
        Patterns::Integer(0),
        "Extra steps at the final load, each followed by a fold, until the step's "
        "displacement is below the tolerance. Range: >= 0.");
      prm.declare_entry(
        "Prestress displacement tolerance",
        "1e-10",
        Patterns::Double(0.),
        "Stop holding when max |u| of a hold step is below this. Units: mm. Range: >= 0.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names     = get_names(prm, "Prestressed bodies");
      max_hold_steps = prm.get_integer("Maximum hold steps");
      tolerance      = prm.get_double("Prestress displacement tolerance");
      AssertThrow(
        !body_names.empty(),
        ExcMessage("Stage " + settings().name +
                   " is a prestress stage but names no 'Prestressed bodies'."));
    }

    void
    start() override
    {
      bodies.clear();
      for (const auto &b : body_names)
        {
          const auto names = get_body_names();
          AssertThrow(std::find(names.begin(), names.end(), b) != names.end(),
                      ExcMessage("Stage " + settings().name +
                                 "/Prestressed bodies: '" + b +
                                 "' is not one of the 'Bodies'."));
          bodies.insert(get_body_id(b));
        }
    }

    void
    after_step(const double) override
    {
      fold_prestress(bodies);
    }

    void
    end() override
    {
      for (unsigned int h = 0; h < max_hold_steps; ++h)
        {
          const StepRecord r = solve_held_step(settings().name + " hold");
          get_pcout() << "  MULF hold " << h + 1
                      << ": max |u| = " << r.max_displacement << " mm"
                      << std::endl;
          if (r.max_displacement <= tolerance)
            return;
          AssertThrow(
            h + 1 < max_hold_steps,
            ExcMessage(
              "Stage '" + settings().name +
              "': MULF did not reach the prestress displacement tolerance in 'Maximum hold "
              "steps' (max |u| = " +
              std::to_string(r.max_displacement) + " mm)."));
        }
    }

  private:
    std::vector<std::string>     body_names;
    std::set<types::material_id> bodies;
    unsigned int                 max_hold_steps = 20;
    double                       tolerance      = 1e-10;
  };

  EVAR_REGISTER_STAGE(
    PrestressStage,
    "prestress",
    "MULF prestressing (METHOD 4.1): after each converged step the deformation of the "
    "'Prestressed bodies' is folded into F_p and u reset, then the final load is held "
    "until max |u| of a hold step is below the tolerance.")
} // namespace evar
