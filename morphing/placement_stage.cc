#include <deal.II/base/mpi.h>

#include <modules/core/checkpoint.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>
#include <morphing/curve_frames.h>
#include <morphing/placement_stage.h>
#include <morphing/stent_graft_stage_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace evar
{
  void
  PlacementStage::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Stent-graft bodies",
                      "stent, graft",
                      Patterns::List(Patterns::Anything()),
                      "The bodies moved together by the map m (one Morpher).");
    prm.declare_entry(
      "Contact couplings",
      "",
      Patterns::List(Patterns::Anything()),
      "Couplings (graft outer against vessel lumen) switched on from the first step "
      "beyond xi = 1/2, the re-expansion; off before it in this stage.");
    prm.declare_entry(
      "Crimped diameter",
      "0",
      Patterns::Double(0.),
      "D0 (mm): the SG is crimped by (D - D0)/2 in radius before it moves onto C_T "
      "(METHOD 4.3). 0: the crimp that brings the SG's outer surface to 80 % of the "
      "narrowest lumen diameter over the landing span.");
    prm.declare_entry(
      "Proximal landing position",
      "-1",
      Patterns::Double(),
      "Arc length (mm) along the vessel centreline (from its first point) where the "
      "SG's proximal end lands; C_T is the centreline from there over the SG length. "
      "Negative: the start of the model's proximal landing zone.");
    prm.declare_entry(
      "Minimum clearance",
      "0.5",
      Patterns::Double(0.),
      "Smallest radial gap (mm) between the crimped SG and the lumen over the landing "
      "span; a smaller one stops the run before the first step. Range: >= 0.");
    prm.declare_entry(
      "Bend-free bodies",
      "",
      Patterns::List(Patterns::Anything(), 0),
      "Stent-graft bodies whose stress-free reference is carried along with the curve while "
      "it moves from C_I onto C_T (xi <= 1/2), each slab rigidly, onto C_T with its curvature "
      "scaled by the slab's current over reference radius: they hold (nearly) no stress from "
      "being bent onto C_T, only from crimp and re-expansion. Empty (METHOD): every body is "
      "bent from a straight reference, which the slab map does by stretching the outside of "
      "a bend by r / R_b. The EVAR cases name stent and graft (doc/method.md 4.3).");
    stent_graft::declare_morpher_parameters(prm);
  }

  void
  PlacementStage::parse_parameters(ParameterHandler &prm)
  {
    body_names        = get_names(prm, "Stent-graft bodies");
    contact_names     = get_names(prm, "Contact couplings");
    bend_free_names   = get_names(prm, "Bend-free bodies");
    crimped_diameter  = prm.get_double("Crimped diameter");
    landing           = prm.get_double("Proximal landing position");
    minimum_clearance = prm.get_double("Minimum clearance");
    stent_graft::parse_morpher_parameters(prm, morpher_parameters);
  }

  void
  PlacementStage::check_prerequisites(const std::vector<const Stage *> &) const
  {}

  namespace
  {
    /** NaN entries of @p v replaced by linear interpolation between their finite neighbours (constant at the ends; 1 if none). */
    void
    fill_by_interpolation(std::vector<double> &v)
    {
      std::vector<unsigned int> known;
      for (unsigned int j = 0; j < v.size(); ++j)
        if (std::isfinite(v[j]))
          known.push_back(j);
      if (known.empty())
        {
          std::fill(v.begin(), v.end(), 1.);
          return;
        }
      for (unsigned int j = 0; j < v.size(); ++j)
        if (!std::isfinite(v[j]))
          {
            const auto after = std::lower_bound(known.begin(), known.end(), j);
            if (after == known.begin())
              v[j] = v[known.front()];
            else if (after == known.end())
              v[j] = v[known.back()];
            else
              {
                const unsigned int a = *(after - 1), b = *after;
                v[j] = v[a] + (v[b] - v[a]) * double(j - a) / double(b - a);
              }
          }
    }
  } // namespace

  void
  PlacementStage::start()
  {
    const std::string name = "Stage " + settings().name;
    const auto       &geo =
      stent_graft::model_geometry(get_model_geometry(), settings().name);
    const auto couplings = get_coupling_names();
    for (const auto &c : contact_names)
      {
        AssertThrow(std::find(couplings.begin(), couplings.end(), c) !=
                      couplings.end(),
                    ExcMessage(name + "/Contact couplings: '" + c +
                               "' is not one of the 'Couplings'."));
        set_coupling_active(c, false);
      }
    contact_on = false;
    diameter   = geo.stent_graft.nominal_diameter;
    if (landing < 0.)
      landing = stent_graft::default_landing_position(geo);
    c_i               = stent_graft::initial_curve(geo);
    c_t               = stent_graft::target_curve(geo,
                                    landing,
                                    name + "/Proximal landing position");
    const auto bodies = stent_graft::body_ids(
      body_names,
      get_body_names(),
      [this](const std::string &n) { return get_body_id(n); },
      name + "/Stent-graft bodies");

    // Largest SG radius about C_I per curve point (at the stage start), and the
    // lumen about C_T.
    MorphingOperator probe(get_system(),
                           bodies,
                           MorphingOperator::Positions::current,
                           morpher_parameters,
                           c_i,
                           c_i,
                           MorphingSchedule());
    // Largest SG radius per slab, slabs between node layers of the SG
    // filled from their neighbours (guard_radius()).
    const std::vector<double> r_sg = probe.morpher().guard_radius();
    const std::vector<double> r_lumen =
      stent_graft::lumen_radius_along(get_system(),
                                      c_t,
                                      parse_surfaces("vessel lumen", name));
    const double r_sg_max    = *std::max_element(r_sg.begin(), r_sg.end());
    double       r_lumen_min = std::numeric_limits<double>::infinity();
    for (const double r : r_lumen)
      r_lumen_min = std::min(r_lumen_min, r);
    AssertThrow(
      std::isfinite(r_lumen_min),
      ExcMessage(
        name +
        ": no vessel lumen node lies along C_T: check 'Proximal landing position'."));
    if (crimped_diameter == 0.)
      crimped_diameter = diameter - 2. * (r_sg_max - 0.8 * r_lumen_min);
    AssertThrow(crimped_diameter > 0. && crimped_diameter < diameter,
                ExcMessage(
                  name + "/Crimped diameter: D0 = " +
                  std::to_string(crimped_diameter) +
                  " mm must lie between 0 and the nominal diameter D = " +
                  std::to_string(diameter) + " mm."));
    const double crimp = 0.5 * (diameter - crimped_diameter);
    double       worst = std::numeric_limits<double>::infinity();
    unsigned int where = 0;
    for (unsigned int j = 0; j < r_sg.size(); ++j)
      if (r_sg[j] > 0. && r_lumen[j] - (r_sg[j] - crimp) < worst)
        {
          worst = r_lumen[j] - (r_sg[j] - crimp);
          where = j;
        }
    std::ostringstream msg;
    msg << std::setprecision(6) << "D0 = " << crimped_diameter
        << " mm: smallest clearance between the crimped SG and "
        << "the lumen " << worst << " mm at arc length "
        << c_t.arc_length(where) << " mm of C_T (lumen radius "
        << r_lumen[where] << " mm, crimped SG radius " << r_sg[where] - crimp
        << " mm)";
    get_pcout() << "  placement: C_T from arc length " << landing << " mm, "
                << c_t.n_points() << " points; " << msg.str() << std::endl;
    AssertThrow(
      worst >= minimum_clearance,
      ExcMessage(
        name +
        "/Crimped diameter: the crimped SG does not clear the lumen over the landing span "
        "by 'Minimum clearance' (" +
        std::to_string(minimum_clearance) + " mm): " + msg.str() + "."));

    std::ostringstream constants;
    constants << std::setprecision(17) << "D=" << diameter
              << ", D0=" << crimped_diameter;
    // Slabs by reference positions (the nodes of a thickness edge stay in
    // one slab), the motion from the current ones (no jump at xi = 0).
    morphing = std::make_unique<MorphingOperator>(
      get_system(),
      bodies,
      MorphingOperator::Positions::current_in_reference_slabs,
      morpher_parameters,
      c_i,
      c_t,
      MorphingSchedule("min(2*xi, 1)",
                       "xi < 0.5 ? -xi*(D - D0) : (xi - 1)*(D - D0)",
                       "0",
                       constants.str()));

    bend_free.clear();
    if (!bend_free_names.empty())
      {
        const auto ids = stent_graft::body_ids(
          bend_free_names,
          get_body_names(),
          [this](const std::string &n) { return get_body_id(n); },
          name + "/Bend-free bodies");
        for (const auto b : ids)
          {
            AssertThrow(
              bodies.count(b),
              ExcMessage(name +
                         "/Bend-free bodies: every one must also be one of the "
                         "'Stent-graft bodies'."));
            // The reference lies at radius r_X about the curve where the
            // body is at r_x (a predeformed stent: r_X > r_x). Bent by the
            // slab map onto a curve of curvature kappa, a fibre at r, theta
            // is stretched by 1 - kappa r cos(theta - theta_kappa): the same
            // stretch for current and reference, i.e. no stress from the
            // bend, needs the reference bent to kappa r_x / r_X. So the
            // reference follows C_T with its curvature scaled by the body's
            // mean r_x / r_X in each slab (the guarded C_T of the map m, not
            // guarded again); one curve per body, as their ratios differ.
            BendFree &bf = bend_free[b];
            bf.curve     = curvature_scaled(morphing->morpher().target_curve(),
                                        radius_ratio(b));
            MorpherParameters reference_parameters  = morpher_parameters;
            reference_parameters.guard_target_curve = false;
            bf.morphing = std::make_shared<MorphingOperator>(
              get_system(),
              std::set<types::material_id>{b},
              MorphingOperator::Positions::reference,
              reference_parameters,
              c_i,
              bf.curve,
              MorphingSchedule("min(2*xi, 1)", "0", "0"));
          }
        std::string listed;
        for (const auto &b : bend_free_names)
          listed += (listed.empty() ? "" : ", ") + b;
        get_pcout() << "  placement: the stress-free reference of " << listed
                    << " follows the curve onto C_T" << std::endl;
      }
  }

  std::vector<double>
  PlacementStage::radius_ratio(const types::material_id body) const
  {
    const auto          t = curve_tangents(c_i.points());
    const unsigned int  n = c_i.n_points();
    std::vector<double> sums(2 * n, 0.);
    for (const auto &node : get_system().nodes)
      if (node.owned && node.body == body)
        {
          const Point<3> x = get_system().current_position(node),
                         X = get_system().reference_position(node);
          const unsigned int j =
            stent_graft::slab_of(c_i, t, X); // the map's slabs
          if (j == numbers::invalid_unsigned_int)
            continue;
          const auto radius = [&](const Point<3> &p) {
            const Tensor<1, 3> q = p - c_i.point(j);
            return (q - (q * t[j]) * t[j]).norm();
          };
          sums[j] += radius(x);
          sums[n + j] += radius(X);
        }
    std::vector<double> total(sums.size());
    Utilities::MPI::sum(sums, get_mpi_communicator(), total);
    std::vector<double> ratio(n, std::numeric_limits<double>::quiet_NaN());
    for (unsigned int j = 0; j < n; ++j)
      if (total[n + j] > 0.)
        ratio[j] = total[j] / total[n + j];
    fill_by_interpolation(ratio);
    return ratio;
  }

  std::any
  PlacementStage::save_state() const
  {
    State s{morphing->morpher().state(), {}, contact_on};
    for (const auto &bf : bend_free)
      s.reference[bf.first] = bf.second.morphing->morpher().state();
    return s;
  }

  void
  PlacementStage::restore_state(const std::any &state)
  {
    const auto &s = std::any_cast<const State &>(state);
    morphing->morpher().restore(s.current);
    for (auto &bf : bend_free)
      bf.second.morphing->morpher().restore(s.reference.at(bf.first));
    // A failed first step of the re-expansion: switch contact off again so
    // that the retry switches it on from the state it starts from.
    if (contact_on && !s.contact_on)
      for (const auto &c : contact_names)
        set_coupling_active(c, false);
    contact_on = s.contact_on;
  }

  void
  PlacementStage::save_checkpoint(CheckpointOut &out) const
  {
    write_morpher_state(out, morphing->morpher().state());
    for (const auto &bf : bend_free)
      write_morpher_state(out, bf.second.morphing->morpher().state());
    out.write(contact_on);
  }

  void
  PlacementStage::load_checkpoint(CheckpointIn &in)
  {
    // The couplings' active flags are the system's (restored with it).
    morphing->morpher().restore(read_morpher_state(in));
    for (auto &bf : bend_free)
      bf.second.morphing->morpher().restore(read_morpher_state(in));
    in.read(contact_on);
  }

  void
  PlacementStage::before_step(const double xi)
  {
    // The bend-free bodies' reference follows the curve (the Simulation
    // restores the reference shift with the rest of the state on a cutback;
    // beyond xi = 1/2 the map no longer moves it).
    for (auto &bf : bend_free)
      bf.second.morphing->apply_to_reference(
        xi, [this](const types::material_id body, const auto &map) {
          change_reference_configuration(body, map);
        });
    if (!contact_on && xi > 0.5 + 1e-12)
      {
        for (const auto &c : contact_names)
          set_coupling_active(c, true);
        contact_on = true;
      }
  }

  void
  PlacementStage::add_constraints(
    const double                               xi,
    std::map<types::global_dof_index, double> &targets)
  {
    morphing->add_dirichlet_targets(xi, targets);
  }

  void
  PlacementStage::end()
  {
    if (!contact_on)
      for (const auto &c : contact_names)
        set_coupling_active(c, true);
  }

  EVAR_REGISTER_STAGE(
    PlacementStage,
    "placement",
    "SG placement (METHOD 4.3): map m on the stent-graft, crimped to D0 while it moves from C_I "
    "onto C_T (xi < 1/2), re-expanded with contact (xi >= 1/2); every SG node prescribed.")
} // namespace evar
