#include <deal.II/base/mpi.h>

#include <modules/core/checkpoint.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>
#include <morphing/placement_stage.h>
#include <morphing/predeformation_stage.h>
#include <morphing/stent_graft_stage_tools.h>

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

namespace evar
{
  /**
   * Parameter continuation of the SG diameter (METHOD 4.6): map M on the
   * reference configurations of stent and graft, curve fixed at C_I (at C_X
   * for a body the placement carried bend-free, PlacementStage), stent
   * dr_S = xi (D_PC^S - D_Pre)/2 and graft dr_G = xi (D_PC^G - D)/2 with
   * the predeformation ratio D_Pre / D = D_PC^S / D_PC^G kept; equilibrium
   * after every step. D_PC^G = (1 + 'Final oversizing') D_Ao, so one run
   * passes every oversizing between the nominal D / D_Ao - 1 and the final
   * one; each step publishes its oversizing D_G / D_Ao - 1 (results.csv).
   * Before the first step the stage checks that the final graft would not
   * cut the lumen where it must not touch it (outside the two landing zones,
   * i.e. in the sac): the deployed graft's largest radius about C_T plus the
   * radius change must stay below the lumen radius there.
   */
  class ContinuationStage : public Stage
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Stent body",
                        "stent",
                        Patterns::Anything(),
                        "The stent body.");
      prm.declare_entry("Graft body",
                        "graft",
                        Patterns::Anything(),
                        "The graft body.");
      prm.declare_entry(
        "Final oversizing",
        "0.30",
        Patterns::Double(0.),
        "D_PC^G / D_Ao - 1 at xi = 1 (METHOD 4.6, 5: up to 30 %). Dimensionless; not smaller "
        "than the nominal oversizing D / D_Ao - 1 (equal: the stage changes nothing, as in a "
        "direct run with the SG built at the final diameter).");
      prm.declare_entry(
        "Vessel diameter",
        "0",
        Patterns::Double(0.),
        "D_Ao (mm), the healthy lumen diameter of the oversizing; 0: the model's (22.5 mm for the "
        "synthetic AAA, the lumen diameter of a tube vessel).");
      prm.declare_entry(
        "Landing zone lengths",
        "20, 20",
        Patterns::List(Patterns::Double(0.), 2, 2),
        "Proximal and distal lengths (mm) of the SG where it is meant to touch the vessel; the "
        "sac check applies between them.");
      prm.declare_entry(
        "Sac contact",
        "stop",
        Patterns::Selection("stop|report"),
        "What the stage does when the final graft would reach the lumen (the sac wall or the ILT) "
        "between the landing zones: 'stop' before the first step, naming 'Final oversizing', or "
        "'report' where and go on (frictional contact then holds the graft there as in a landing "
        "zone).");
      stent_graft::declare_morpher_parameters(prm);
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      stent_name       = prm.get("Stent body");
      graft_name       = prm.get("Graft body");
      final_oversizing = prm.get_double("Final oversizing");
      vessel_diameter  = prm.get_double("Vessel diameter");
      const auto l     = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("Landing zone lengths")));
      landing_zones       = {{l[0], l[1]}};
      stop_at_sac_contact = prm.get("Sac contact") == "stop";
      stent_graft::parse_morpher_parameters(prm, morpher_parameters);
    }

    void
    check_prerequisites(const std::vector<const Stage *> &before) const override
    {
      require_stage_before<PlacementStage>(
        before,
        *this,
        "placement stage before it in 'Stages' (and normally deployment): it "
        "changes the diameter of a deployed stent-graft.");
    }

    void
    start() override
    {
      const std::string name = "Stage " + settings().name;
      const auto       &geo =
        stent_graft::model_geometry(get_model_geometry(), settings().name);
      const auto before = get_stages_before();
      D                 = geo.stent_graft.nominal_diameter;
      D_pre             = D;
      if (const auto *p = find_last_stage<PredeformationStage>(before))
        D_pre = p->predeformed_diameter();
      D_ao =
        vessel_diameter > 0. ? vessel_diameter : geo.vessel.reference_diameter;
      AssertThrow(
        D_ao > 0.,
        ExcMessage(
          name +
          "/Vessel diameter: the model has no reference diameter; give D_Ao."));
      const double nominal = D / D_ao - 1.;
      // Equal: the stage changes nothing (a direct run at the final diameter
      // from the same prm file with only the SG diameter changed).
      AssertThrow(
        final_oversizing >= nominal - 1e-9,
        ExcMessage(
          name + "/Final oversizing (" + std::to_string(final_oversizing) +
          ") must not be smaller than the nominal oversizing D / D_Ao - 1 = " +
          std::to_string(nominal) + " of the stent-graft."));
      D_pc_g = (1. + final_oversizing) * D_ao;
      D_pc_s = D_pc_g * D_pre / D;

      // No curve of this stage moves: smoothing it (the guard)
      // would shift a reference that lies along the bent C_X sideways, so
      // the maps only check that no slab folds (MorpherParameters::
      // smooth_curve), and that up front for the final oversizing.
      MorpherParameters fixed_curve = morpher_parameters;
      fixed_curve.smooth_curve      = false;

      // The final graft must not cut the lumen between the landing zones (the
      // sac, the ILT).
      const auto         *placement  = find_last_stage<PlacementStage>(before);
      const ControlCurve &c_t        = placement->target_curve();
      const types::material_id graft = get_body_id(graft_name),
                               stent = get_body_id(stent_name);
      MorphingOperator probe(get_system(),
                             {graft},
                             MorphingOperator::Positions::current,
                             fixed_curve,
                             c_t,
                             c_t,
                             MorphingSchedule());
      const auto       r_graft = probe.morpher().guard_radius();
      const auto       r_lumen =
        stent_graft::lumen_radius_along(get_system(),
                                        c_t,
                                        parse_surfaces("vessel lumen", name));
      const double growth = 0.5 * (D_pc_g - D);
      // Slabs outside the landing zones where the final graft reaches the
      // lumen (spans of arc length of the SG).
      std::vector<std::pair<double, double>> spans;
      unsigned int worst = numbers::invalid_unsigned_int;
      for (unsigned int j = 0; j < c_t.n_points(); ++j)
        {
          const double s = c_t.arc_length(j);
          if (s <= landing_zones[0] || s >= c_t.length() - landing_zones[1] ||
              r_graft[j] <= 0. || r_graft[j] + growth < r_lumen[j])
            continue;
          if (spans.empty() || j == 0 ||
              spans.back().second < c_t.arc_length(j - 1))
            spans.emplace_back(s, s);
          spans.back().second = s;
          if (worst == numbers::invalid_unsigned_int ||
              r_graft[j] - r_lumen[j] > r_graft[worst] - r_lumen[worst])
            worst = j;
        }
      if (!spans.empty())
        {
          std::ostringstream where;
          where << std::setprecision(4);
          for (const auto &sp : spans)
            where << (&sp == &spans.front() ? "" : ", ") << sp.first << "-"
                  << sp.second;
          std::ostringstream msg;
          msg << std::setprecision(6) << name
              << "/Final oversizing = " << final_oversizing
              << ": the graft would cut the sac lumen or the ILT outside the "
                 "landing zones, at arc lengths "
              << where.str() << " mm of the SG (worst at "
              << c_t.arc_length(worst) << " mm: graft radius " << r_graft[worst]
              << " + " << growth << " mm against a lumen radius of "
              << r_lumen[worst] << " mm)";
          AssertThrow(!stop_at_sac_contact,
                      ExcMessage(msg.str() +
                                 "; choose a smaller final oversizing (or "
                                 "'Sac contact = report' to let contact hold "
                                 "it there)."));
          get_pcout() << "  continuation: " << msg.str()
                      << "; contact holds it there ('Sac contact = report')."
                      << std::endl;
        }

      // About the curve each reference lies along: C_I, or C_X for a
      // placement 'Bend-free body' (its reference was carried onto it).
      const ControlCurve &c_stent  = placement->reference_curve(stent);
      const ControlCurve &c_graft  = placement->reference_curve(graft);
      const auto          schedule = [](const double dr) {
        std::ostringstream e;
        e << std::setprecision(17) << "xi*" << dr;
        return MorphingSchedule("0", e.str(), "0");
      };
      stent_morphing = std::make_unique<MorphingOperator>(
        get_system(),
        std::set<types::material_id>{stent},
        MorphingOperator::Positions::reference,
        fixed_curve,
        c_stent,
        c_stent,
        schedule(0.5 * (D_pc_s - D_pre)));
      graft_morphing = std::make_unique<MorphingOperator>(
        get_system(),
        std::set<types::material_id>{graft},
        MorphingOperator::Positions::reference,
        fixed_curve,
        c_graft,
        c_graft,
        schedule(growth));
      for (auto *m : {stent_morphing.get(), graft_morphing.get()})
        {
          const Morpher::State at_start = m->morpher().state();
          try
            {
              m->morpher().advance_to(1.);
            }
          catch (const std::exception &e)
            {
              std::ostringstream msg;
              msg << std::setprecision(6) << name
                  << "/Final oversizing = " << final_oversizing
                  << ": the final diameter does not fit the bend the SG's "
                     "reference lies along; choose a smaller final "
                     "oversizing. "
                  << e.what();
              AssertThrow(false, ExcMessage(msg.str()));
            }
          m->morpher().restore(at_start);
        }
      get_pcout() << "  continuation: graft D = " << D << " -> " << D_pc_g
                  << " mm, stent D_Pre = " << D_pre << " -> " << D_pc_s
                  << " mm (oversizing " << nominal << " -> " << final_oversizing
                  << ")" << std::endl;
      set_result("oversizing", nominal);
    }

    std::any
    save_state() const override
    {
      return std::make_pair(stent_morphing->morpher().state(),
                            graft_morphing->morpher().state());
    }

    void
    restore_state(const std::any &state) override
    {
      const auto &s =
        std::any_cast<const std::pair<Morpher::State, Morpher::State> &>(state);
      stent_morphing->morpher().restore(s.first);
      graft_morphing->morpher().restore(s.second);
    }

    void
    save_checkpoint(CheckpointOut &out) const override
    {
      write_morpher_state(out, stent_morphing->morpher().state());
      write_morpher_state(out, graft_morphing->morpher().state());
    }

    void
    load_checkpoint(CheckpointIn &in) override
    {
      stent_morphing->morpher().restore(read_morpher_state(in));
      graft_morphing->morpher().restore(read_morpher_state(in));
    }

    void
    before_step(const double xi) override
    {
      const auto change = [this](const types::material_id body,
                                 const auto              &map) {
        change_reference_configuration(body, map);
      };
      stent_morphing->apply_to_reference(xi, change);
      graft_morphing->apply_to_reference(xi, change);
      set_result("oversizing", (D + xi * (D_pc_g - D)) / D_ao - 1.);
    }

  private:
    std::string           stent_name, graft_name;
    double                final_oversizing = 0.3, vessel_diameter = 0.;
    std::array<double, 2> landing_zones{{20., 20.}};
    bool                  stop_at_sac_contact = true;
    MorpherParameters     morpher_parameters;
    double D = 0., D_pre = 0., D_ao = 0., D_pc_g = 0., D_pc_s = 0.;
    std::unique_ptr<MorphingOperator> stent_morphing, graft_morphing;
  };

  EVAR_REGISTER_STAGE(
    ContinuationStage,
    "continuation",
    "Parameter continuation of the SG diameter (METHOD 4.6): map M on the references of stent "
    "and graft up to 'Final oversizing', D_Pre/D kept; each step's oversizing in results.csv.")
} // namespace evar
