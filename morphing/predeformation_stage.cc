#include <deal.II/base/utilities.h>

#include <modules/core/checkpoint.h>
#include <modules/core/parameter_tools.h>
#include <morphing/curve_frames.h>
#include <morphing/predeformation_stage.h>
#include <morphing/stent_graft_stage_tools.h>

#include <iomanip>
#include <sstream>

namespace evar
{
  void
  PredeformationStage::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Bodies",
      "stent",
      Patterns::List(Patterns::Anything()),
      "Bodies whose stress-free reference configuration grows radially (METHOD 4.2: the "
      "stent only; the graft reference stays).");
    prm.declare_entry(
      "Predeformation",
      "0.15",
      Patterns::Double(-0.5, 1.),
      "D_Pre / D - 1, the degree of predeformation (METHOD 5: 15 %, D_Pre = 28.75 mm "
      "for D = 25 mm). Dimensionless. Range: -0.5..1.");
    prm.declare_entry(
      "Predictor bodies",
      "",
      Patterns::List(Patterns::Anything(), 0),
      "Bodies whose current configuration is moved radially about C_I by the step's "
      "radius change before Newton starts (a predictor: the graft tied to the stent "
      "follows it, and Newton starts near equilibrium instead of from an expanded stent "
      "reference inside an unexpanded graft; the EVAR cases name stent and graft). Empty: no "
      "predictor, Newton starts from the unchanged current configuration.");
    prm.declare_entry(
      "Nominal diameter",
      "0",
      Patterns::Double(0.),
      "D in mm; 0: the stent-graft's 'Nominal diameter' of the EVAR model.");
    prm.declare_entry(
      "Axis",
      "",
      Patterns::Anything(),
      "The fixed curve C_I as a straight axis 'x0, y0, z0; x1, y1, z1' (mm) for meshes "
      "without an EVAR model; empty: the SG centreline C_I of the model.");
    stent_graft::declare_morpher_parameters(prm);
  }

  void
  PredeformationStage::parse_parameters(ParameterHandler &prm)
  {
    body_names      = get_names(prm, "Bodies");
    predictor_names = get_names(prm, "Predictor bodies");
    predeformation  = prm.get_double("Predeformation");
    diameter        = prm.get_double("Nominal diameter");
    axis            = Utilities::trim(prm.get("Axis"));
    stent_graft::parse_morpher_parameters(prm, morpher_parameters);
  }

  namespace
  {
    /** A straight axis "x0, y0, z0; x1, y1, z1" with @p n points. */
    ControlCurve
    straight_axis(const std::string &text,
                  const std::string &parameter,
                  const unsigned int n)
    {
      const auto ends = Utilities::split_string_list(text, ';');
      AssertThrow(ends.size() == 2,
                  ExcMessage(parameter +
                             ": expected 'x0, y0, z0; x1, y1, z1', got '" +
                             text + "'."));
      std::array<Point<3>, 2> p;
      for (unsigned int e = 0; e < 2; ++e)
        {
          const auto c = Utilities::split_string_list(ends[e]);
          AssertThrow(c.size() == 3,
                      ExcMessage(parameter +
                                 ": expected three coordinates in '" + ends[e] +
                                 "'."));
          for (unsigned int d = 0; d < 3; ++d)
            p[e][d] = Utilities::string_to_double(c[d]);
        }
      AssertThrow(p[0].distance(p[1]) > 0.,
                  ExcMessage(parameter + ": the two points coincide."));
      std::vector<Point<3>> x(n);
      for (unsigned int j = 0; j < n; ++j)
        x[j] = p[0] + (double(j) / (n - 1)) * (p[1] - p[0]);
      return ControlCurve(x);
    }
  } // namespace

  void
  PredeformationStage::start()
  {
    const std::string name = "Stage " + settings().name;
    ControlCurve      c_i;
    if (axis.empty())
      {
        const auto &geo =
          stent_graft::model_geometry(get_model_geometry(), settings().name);
        c_i = stent_graft::initial_curve(geo);
        if (diameter == 0.)
          diameter = geo.stent_graft.nominal_diameter;
      }
    else
      c_i = straight_axis(axis, name + "/Axis", 11);
    AssertThrow(
      diameter > 0.,
      ExcMessage(
        name + "/Nominal diameter: give D (mm) when there is no EVAR model."));
    std::ostringstream dr;
    dr << std::setprecision(17) << "xi*" << 0.5 * predeformation * diameter;
    const auto bodies = stent_graft::body_ids(
      body_names,
      get_body_names(),
      [this](const std::string &n) { return get_body_id(n); },
      name + "/Bodies");
    morphing =
      std::make_unique<MorphingOperator>(get_system(),
                                         bodies,
                                         MorphingOperator::Positions::reference,
                                         morpher_parameters,
                                         c_i,
                                         c_i,
                                         MorphingSchedule("0", dr.str(), "0"));
    predictor_bodies.clear();
    if (!predictor_names.empty())
      predictor_bodies = stent_graft::body_ids(
        predictor_names,
        get_body_names(),
        [this](const std::string &n) { return get_body_id(n); },
        name + "/Predictor bodies");
    curve    = c_i;
    tangents = curve_tangents(c_i.points());
    xi_done  = 0.;
    get_pcout() << "  predeformation: D = " << diameter
                << " mm -> D_Pre = " << predeformed_diameter()
                << " mm (reference radius +" << 0.5 * predeformation * diameter
                << " mm)" << std::endl;
  }

  std::any
  PredeformationStage::save_state() const
  {
    return std::make_pair(morphing->morpher().state(), xi_done);
  }

  void
  PredeformationStage::restore_state(const std::any &state)
  {
    const auto &saved =
      std::any_cast<const std::pair<Morpher::State, double> &>(state);
    morphing->morpher().restore(saved.first);
    xi_done = saved.second;
  }

  void
  PredeformationStage::save_checkpoint(CheckpointOut &out) const
  {
    write_morpher_state(out, morphing->morpher().state());
    out.write(xi_done);
  }

  void
  PredeformationStage::load_checkpoint(CheckpointIn &in)
  {
    morphing->morpher().restore(read_morpher_state(in));
    in.read(xi_done);
  }

  void
  PredeformationStage::before_step(const double xi)
  {
    morphing->apply_to_reference(xi,
                                 [this](const types::material_id body,
                                        const auto              &map) {
                                   change_reference_configuration(body, map);
                                 });
    // Predictor: the radius change of this step, about C_I, on the current
    // positions of the predictor bodies (the slab of the node gives the
    // curve point and its tangent; nodes beyond the curve's ends keep theirs).
    const double d_radius = (xi - xi_done) * 0.5 * predeformation * diameter;
    for (const auto body : predictor_bodies)
      displace_current_configuration(
        body, [&](const Node<3> &, const Point<3> &x) {
          const unsigned int j = stent_graft::slab_of(curve, tangents, x);
          if (j == numbers::invalid_unsigned_int)
            return Tensor<1, 3>();
          Tensor<1, 3> r = x - curve.points()[j];
          r -= (r * tangents[j]) * tangents[j];
          const double n = r.norm();
          return n > 0. ? Tensor<1, 3>((d_radius / n) * r) : Tensor<1, 3>();
        });
    xi_done = xi;
  }

  EVAR_REGISTER_STAGE(
    PredeformationStage,
    "predeformation",
    "Stent predeformation (METHOD 4.2): map M, the stress-free reference of 'Bodies' grows "
    "radially about C_I by xi (D_Pre - D)/2, the current configuration follows equilibrium.")
} // namespace evar
