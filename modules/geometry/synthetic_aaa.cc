#include <deal.II/base/exceptions.h>
#include <deal.II/base/quadrature_lib.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/input_files.h>
#include <modules/geometry/ring_mesh.h>
#include <modules/geometry/synthetic_aaa.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace evar
{
  namespace
  {
    /**
     * Relative ILT depth (E20) of the synthetic AAA, the inverse of its ILT
     * node placement. In the cross-section plane of ring k (through the
     * centreline point c_k, normal to t_k) the nodes of the ray of angle
     * theta lie at X = c_k + r_l e + tau (ecc n_k + (r_w - r_l) e), e =
     * cos(theta) n_k + sin(theta) b_k (lumen circle centred on the
     * centreline, wall inner circle offset by the eccentricity along n_k).
     * With y = X - c_k in that plane this is a quadratic in tau; its
     * non-negative root is the depth tau_k. A point between the planes of
     * rings k and k+1 gets tau_k and tau_{k+1} of its projections onto
     * them, blended linearly by its signed distances to the two planes (as
     * the mesh is ruled between the rings). Clamped to [0, 1]; 0 where a
     * ring has no ILT.
     */
    class SyntheticIltDepth : public Function<3>
    {
    public:
      SyntheticIltDepth(const Centreline                  &centreline,
                        std::vector<SyntheticAAA::Section> sections)
        : centreline(centreline)
        , sections(std::move(sections))
      {}

      double
      value(const Point<3> &X, const unsigned int = 0) const override
      {
        return std::clamp(blend_between_ring_planes(
                            centreline,
                            X,
                            [this](const Point<3> &Y, const unsigned int k) {
                              return depth_in_ring(Y, k);
                            }),
                          0.,
                          1.);
      }

    private:
      double
      depth_in_ring(const Point<3> &X, const unsigned int k) const
      {
        const SyntheticAAA::Section &q = sections[k];
        if (!q.has_ilt)
          return 0.;
        const Tensor<1, 3> y   = X - centreline.get_points()[k];
        const double       y_n = y * centreline.normal(k),
                     y_b       = y * centreline.binormal(k);
        const double e = q.eccentricity, r_l = q.lumen_radius,
                     dr = q.wall_inner_radius - r_l;
        const double a2 = e * e - dr * dr, a1 = -2. * (y_n * e + r_l * dr),
                     a0 = y_n * y_n + y_b * y_b - r_l * r_l;
        if (std::abs(a2) < 1e-12 * (dr * dr + 1.))
          return -a0 / a1;
        const double disc = std::sqrt(std::max(0., a1 * a1 - 4. * a2 * a0));
        return std::max((-a1 + disc) / (2. * a2), (-a1 - disc) / (2. * a2));
      }

      Centreline                         centreline;
      std::vector<SyntheticAAA::Section> sections;
    };
  } // namespace

  namespace
  {
    double
    ramp(const double x)
    {
      const double c = std::clamp(x, 0., 1.);
      return 0.5 * (1. - std::cos(M_PI * c));
    }

    /** Uniform number in [0,1) from the 53 high bits: identical on every
     * platform. */
    double
    uniform(std::mt19937_64 &gen)
    {
      return (gen() >> 11) * (1.0 / 9007199254740992.0);
    }


    /** Trilinear map and its Jacobian determinant on a lexicographic hex. */
    Point<3>
    trilinear(const std::array<Point<3>, 8> &v, const Point<3> &xi, double &det)
    {
      Point<3>                    x;
      std::array<Tensor<1, 3>, 3> d;
      for (unsigned int c = 0; c < 8; ++c)
        {
          double w[3], dw[3];
          for (unsigned int k = 0; k < 3; ++k)
            {
              const bool hi = c & (1u << k);
              w[k]          = hi ? xi[k] : 1. - xi[k];
              dw[k]         = hi ? 1. : -1.;
            }
          x += (w[0] * w[1] * w[2]) * v[c];
          d[0] += (dw[0] * w[1] * w[2]) * v[c];
          d[1] += (w[0] * dw[1] * w[2]) * v[c];
          d[2] += (w[0] * w[1] * dw[2]) * v[c];
        }
      det = d[0] * cross_product_3d(d[1], d[2]);
      return x;
    }
  } // namespace

  void
  SyntheticAAA::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Synthetic AAA");
    {
      prm.declare_entry(
        "Inlet length",
        "10",
        Patterns::Double(0.),
        "Straight vessel upstream of the proximal landing zone. Units: mm, > 0.");
      prm.declare_entry(
        "Proximal landing zone length",
        "20",
        Patterns::Double(0.),
        "Straight healthy neck (lumen diameter 'Lumen diameter') where the SG "
        "lands proximally; it starts at the origin. Units: mm, > 0. METHOD 5: 20.");
      prm.declare_entry(
        "Sac length",
        "62.5",
        Patterns::Double(0.),
        "Centreline length between the landing zones (neck bend, sac, iliac "
        "bend, widening). Default 102.5 - 20 - 20 so the 102.5 mm SG spans both "
        "landing zones. Units: mm, > 0.");
      prm.declare_entry(
        "Distal landing zone length",
        "20",
        Patterns::Double(0.),
        "Straight healthy distal (iliac) part where the SG lands distally. "
        "Units: mm, > 0. METHOD 5: 20.");
      prm.declare_entry(
        "Outlet length",
        "10",
        Patterns::Double(0.),
        "Straight vessel downstream of the distal landing zone. Units: mm, > 0.");
      prm.declare_entry(
        "Neck angle",
        "60",
        Patterns::Double(0., 180.),
        "Angle between the neck axis and the sac axis, realised by a circular "
        "bend at the start of the sac. Units: deg, [0, 180). METHOD 5: 60.");
      prm.declare_entry(
        "Neck bend length",
        "30",
        Patterns::Double(0.),
        "Centreline length of the neck bend (bend radius = length / angle); the "
        "bend radius must exceed 1.1 times the outer vessel radius in the bend. "
        "Units: mm, > 0.");
      prm.declare_entry(
        "Iliac angle",
        "15",
        Patterns::Double(0., 180.),
        "Angle between the sac axis and the distal (iliac) axis, a circular bend "
        "back at the end of the sac. Units: deg, [0, 180). METHOD 5: 15.");
      prm.declare_entry("Iliac bend length",
                        "10",
                        Patterns::Double(0.),
                        "Centreline length of the iliac bend. Units: mm, > 0.");
      prm.declare_entry(
        "Proximal transition length",
        "30",
        Patterns::Double(0.),
        "Length of the C1 cosine widening from the healthy diameter to the sac "
        "at the proximal sac end (the neck bend lies on it). Units: mm, > 0; "
        "proximal + distal <= 'Sac length'.");
      prm.declare_entry(
        "Distal transition length",
        "20",
        Patterns::Double(0.),
        "Length of the C1 cosine narrowing at the distal sac end. Units: mm, > 0.");
      prm.declare_entry(
        "Lumen diameter",
        "22.5",
        Patterns::Double(0.),
        "Luminal diameter in neck and iliac part (the wall's inner diameter "
        "there). Units: mm, > 0. METHOD 5: 22.5.");
      prm.declare_entry(
        "Maximum outer diameter",
        "48",
        Patterns::Double(0.),
        "Outer AAA diameter in the sac. Units: mm, > 'Lumen diameter' + 2 wall "
        "thickness. METHOD 5: 48.");
      prm.declare_entry(
        "Wall thickness",
        "1.5",
        Patterns::Double(0.),
        "Constant wall thickness, in the cross-section plane. Units: mm, > 0. "
        "METHOD 5: 1.5.");
      prm.declare_entry(
        "Maximum ILT thickness",
        "12",
        Patterns::Double(0.),
        "ILT thickness on its thick side in the sac. Units: mm; between the "
        "mean ILT thickness and what the sac allows (see 'Sac lumen "
        "diameter'). METHOD 5: 12.");
      prm.declare_entry(
        "Sac lumen diameter",
        "30",
        Patterns::Double(0.),
        "Luminal diameter in the sac, wider than the SG so the 10 % oversized SG "
        "(D = 25 mm for D_Ao = 22.5 mm) and the continuation up to 30 % "
        "(29.25 mm) do not touch the sac. Not published: chosen. Fixes the thin-side ILT thickness to "
        "(outer diameter - 2 wall - this) - maximum ILT thickness (3 mm by "
        "default). Units: mm.");
      prm.declare_entry(
        "ILT end thickness",
        "0.2",
        Patterns::Double(0.),
        "ILT thickness at its two end rings (> 0 so no ILT cell degenerates; "
        "the lumen has a step of this height there). Units: mm, > 0.");
      prm.declare_entry(
        "ILT onset",
        "0.5",
        Patterns::Double(0., 1.),
        "Fraction of the sac widening (blend beta) at which the ILT starts and "
        "ends; places the ILT end step where the lumen is wider than the SG. "
        "Range (0, 1).");
      prm.declare_entry(
        "Random seed",
        "1",
        Patterns::Integer(0),
        "Seed of the calcification spot placement (std::mt19937_64).");
      prm.declare_entry(
        "Number of calcification spots",
        "5",
        Patterns::Integer(0),
        "Number of spherical calcification spots in ILT and wall. METHOD 5: 5.");
      prm.declare_entry(
        "Calcified volume fraction",
        "0.05",
        Patterns::Double(0., 0.5),
        "Fraction of the ILT+wall volume where the Hounsfield value is at least "
        "'Calcification threshold'. Range (0, 0.5). METHOD 5: 0.05.");
      prm.declare_entry(
        "Background Hounsfield value",
        "40",
        Patterns::Double(),
        "Hounsfield value of uncalcified tissue (soft tissue / thrombus). "
        "Units: HU. Not published: chosen.");
      prm.declare_entry(
        "Peak Hounsfield value",
        "1000",
        Patterns::Double(),
        "Hounsfield value at the spot centres; choose above the calcification "
        "law's h1 so c_calc reaches c_hat (E21). Units: HU. Not published.");
      prm.declare_entry(
        "Calcification threshold",
        "130",
        Patterns::Double(),
        "Hounsfield value that bounds a calcified region (the Agatston "
        "threshold); the law's h0 should be at or above the background. "
        "Units: HU, between background and peak.");
      prm.declare_entry(
        "Axial element size",
        "1.0",
        Patterns::Double(0.),
        "Target element length along the centreline (rounded so an integer "
        "number of rings fits). Units: mm, > 0. Published 1.0.");
      prm.declare_entry(
        "Circumferential elements",
        "36",
        Patterns::Integer(8),
        "Elements around the vessel; a multiple of 4 (so the cross-section "
        "extremes are nodes). >= 8.");
      prm.declare_entry("Wall layers",
                        "2",
                        Patterns::Integer(1),
                        "Elements through the wall.");
      prm.declare_entry("ILT layers",
                        "3",
                        Patterns::Integer(1),
                        "Elements through the ILT.");
    }
    prm.leave_subsection();
  }

  void
  SyntheticAAA::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Synthetic AAA");
    {
      inlet_length        = prm.get_double("Inlet length");
      proximal_landing    = prm.get_double("Proximal landing zone length");
      sac_length          = prm.get_double("Sac length");
      distal_landing      = prm.get_double("Distal landing zone length");
      outlet_length       = prm.get_double("Outlet length");
      neck_angle          = prm.get_double("Neck angle");
      neck_bend_length    = prm.get_double("Neck bend length");
      iliac_angle         = prm.get_double("Iliac angle");
      iliac_bend_length   = prm.get_double("Iliac bend length");
      transition_proximal = prm.get_double("Proximal transition length");
      transition_distal   = prm.get_double("Distal transition length");
      lumen_diameter      = prm.get_double("Lumen diameter");
      outer_diameter      = prm.get_double("Maximum outer diameter");
      wall_thickness      = prm.get_double("Wall thickness");
      ilt_max             = prm.get_double("Maximum ILT thickness");
      sac_lumen_diam      = prm.get_double("Sac lumen diameter");
      ilt_end_thickness   = prm.get_double("ILT end thickness");
      ilt_onset           = prm.get_double("ILT onset");
      seed                = prm.get_integer("Random seed");
      n_spots             = prm.get_integer("Number of calcification spots");
      calc_fraction       = prm.get_double("Calcified volume fraction");
      hu_background       = prm.get_double("Background Hounsfield value");
      hu_peak             = prm.get_double("Peak Hounsfield value");
      hu_threshold        = prm.get_double("Calcification threshold");
      axial_size          = prm.get_double("Axial element size");
      n_circ              = prm.get_integer("Circumferential elements");
      wall_layers         = prm.get_integer("Wall layers");
      ilt_layers          = prm.get_integer("ILT layers");
    }
    prm.leave_subsection();
    validate();
  }

  void
  SyntheticAAA::validate() const
  {
    const std::string p = "Synthetic AAA: parameter '";
    for (const auto &[name, value] :
         std::vector<std::pair<std::string, double>>{
           {"Inlet length", inlet_length},
           {"Proximal landing zone length", proximal_landing},
           {"Sac length", sac_length},
           {"Distal landing zone length", distal_landing},
           {"Outlet length", outlet_length},
           {"Neck bend length", neck_bend_length},
           {"Iliac bend length", iliac_bend_length},
           {"Proximal transition length", transition_proximal},
           {"Distal transition length", transition_distal},
           {"Lumen diameter", lumen_diameter},
           {"Wall thickness", wall_thickness},
           {"ILT end thickness", ilt_end_thickness},
           {"Axial element size", axial_size}})
      AssertThrow(value > 0.,
                  ExcMessage(p + name + "' must be positive, is " + fmt(value) +
                             "."));
    AssertThrow(
      axial_size <= 0.5 * centreline_length(),
      ExcMessage(
        p + "Axial element size' (" + fmt(axial_size) +
        " mm) leaves fewer than two elements along the vessel (centreline length " +
        fmt(centreline_length()) + " mm)."));
    AssertThrow(
      transition_proximal + transition_distal <= sac_length + 1e-12,
      ExcMessage(
        p + "Proximal transition length' + 'Distal transition length' (" +
        fmt(transition_proximal + transition_distal) +
        " mm) must fit into the 'Sac length' (" + fmt(sac_length) + " mm)."));
    AssertThrow(neck_bend_length + iliac_bend_length <= sac_length + 1e-12,
                ExcMessage(p + "Neck bend length' + 'Iliac bend length' (" +
                           fmt(neck_bend_length + iliac_bend_length) +
                           " mm) must fit into the 'Sac length' (" +
                           fmt(sac_length) + " mm)."));
    AssertThrow(neck_angle >= 0. && neck_angle < 180.,
                ExcMessage(p + "Neck angle' must be in [0, 180) deg, is " +
                           fmt(neck_angle) + "."));
    AssertThrow(iliac_angle >= 0. && iliac_angle < 180.,
                ExcMessage(p + "Iliac angle' must be in [0, 180) deg, is " +
                           fmt(iliac_angle) + "."));
    const double r_i_sac = 0.5 * outer_diameter - wall_thickness;
    AssertThrow(r_i_sac > 0.5 * lumen_diameter,
                ExcMessage(
                  p + "Maximum outer diameter' (" + fmt(outer_diameter) +
                  " mm) must exceed 'Lumen diameter' + 2 'Wall thickness' (" +
                  fmt(lumen_diameter + 2 * wall_thickness) + " mm)."));
    AssertThrow(sac_lumen_diam > lumen_diameter,
                ExcMessage(p + "Sac lumen diameter' (" + fmt(sac_lumen_diam) +
                           " mm) must exceed the healthy 'Lumen diameter' (" +
                           fmt(lumen_diameter) +
                           " mm): the sac lumen is wider than the SG."));
    AssertThrow(0.5 * sac_lumen_diam < r_i_sac,
                ExcMessage(
                  p + "Sac lumen diameter' (" + fmt(sac_lumen_diam) +
                  " mm) must be smaller than the sac's wall inner diameter (" +
                  fmt(2 * r_i_sac) + " mm)."));
    const double mean_ilt    = r_i_sac - 0.5 * sac_lumen_diam;
    const double ilt_allowed = 2. * mean_ilt - ilt_end_thickness;
    AssertThrow(
      ilt_max <= ilt_allowed,
      ExcMessage(
        p + "Maximum ILT thickness' (" + fmt(ilt_max) +
        " mm) is thicker than the sac allows: with 'Maximum outer diameter', "
        "'Wall thickness' and 'Sac lumen diameter' the eccentric ILT can be at "
        "most " +
        fmt(ilt_allowed) +
        " mm thick (its thin side keeps 'ILT end "
        "thickness')."));
    AssertThrow(ilt_max >= mean_ilt,
                ExcMessage(p + "Maximum ILT thickness' (" + fmt(ilt_max) +
                           " mm) is below the mean ILT thickness " +
                           fmt(mean_ilt) +
                           " mm implied by 'Sac lumen diameter'."));
    AssertThrow(ilt_onset > 0. && ilt_onset < 1.,
                ExcMessage(p + "ILT onset' must be in (0, 1), is " +
                           fmt(ilt_onset) + "."));
    AssertThrow(calc_fraction > 0. && calc_fraction < 0.5,
                ExcMessage(
                  p + "Calcified volume fraction' must be in (0, 0.5), is " +
                  fmt(calc_fraction) + "."));
    AssertThrow(hu_background < hu_threshold && hu_threshold < hu_peak,
                ExcMessage(
                  p + "Calcification threshold' (" + fmt(hu_threshold) +
                  " HU) must lie between 'Background Hounsfield value' (" +
                  fmt(hu_background) + ") and 'Peak Hounsfield value' (" +
                  fmt(hu_peak) + ")."));
    AssertThrow(
      n_circ % 4 == 0 && n_circ >= 8,
      ExcMessage(
        p + "Circumferential elements' must be a multiple of 4 and >= 8, is " +
        std::to_string(n_circ) + "."));
    // Folding: on the inner side of a bend the cross-section planes meet at the
    // centre of curvature; the vessel must stay inside the bend radius with the
    // margin eps_r = 1.1 of (E11).
    const double s0         = inlet_length + proximal_landing;
    const auto   check_bend = [&](const std::string &angle_name,
                                const double       angle_deg,
                                const double       length,
                                const double       sigma_begin) {
      if (angle_deg == 0.)
        return;
      const double radius = length / (angle_deg * M_PI / 180.);
      double       r_max  = 0.;
      for (unsigned int i = 0; i <= 200; ++i)
        {
          const double s = s0 + sigma_begin + length * i / 200.;
          r_max =
            std::max(r_max, section(s).wall_inner_radius + wall_thickness);
        }
      AssertThrow(radius >= 1.1 * r_max,
                  ExcMessage(
                    p + angle_name + "' (" + fmt(angle_deg) +
                    " deg) folds the wall: over " + "its bend length of " +
                    fmt(length) + " mm the bend radius " + fmt(radius) +
                    " mm is below 1.1 times the outer vessel radius " +
                    fmt(r_max) +
                    " mm there. Reduce the angle or lengthen the bend."));
    };
    check_bend("Neck angle", neck_angle, neck_bend_length, 0.);
    check_bend("Iliac angle",
               iliac_angle,
               iliac_bend_length,
               sac_length - iliac_bend_length);
  }

  double
  SyntheticAAA::blend(const double s) const
  {
    const double sigma = s - (inlet_length + proximal_landing);
    if (sigma <= 0. || sigma >= sac_length)
      return 0.;
    return std::min(ramp(sigma / transition_proximal),
                    ramp((sac_length - sigma) / transition_distal));
  }

  SyntheticAAA::Section
  SyntheticAAA::section(const double s) const
  {
    const double r_n     = 0.5 * lumen_diameter;
    const double r_i_sac = 0.5 * outer_diameter - wall_thickness;
    const double beta    = blend(s);
    Section      sec;
    sec.wall_inner_radius = r_n + beta * (r_i_sac - r_n);
    sec.has_ilt           = beta > 0. && beta >= ilt_onset;
    if (!sec.has_ilt)
      {
        sec.lumen_radius = sec.wall_inner_radius;
        sec.eccentricity = 0.;
        return sec;
      }
    // Linear in beta (C1 in s since beta' = 0 on the plateau): the lumen then
    // narrows monotonically from the ILT end step to the sac value.
    const double gamma    = (beta - ilt_onset) / (1. - ilt_onset);
    const double t_lo_sac = 2. * (r_i_sac - 0.5 * sac_lumen_diam) - ilt_max;
    const double t_hi =
      ilt_end_thickness + gamma * (ilt_max - ilt_end_thickness);
    const double t_lo =
      ilt_end_thickness + gamma * (t_lo_sac - ilt_end_thickness);
    sec.lumen_radius = sec.wall_inner_radius - 0.5 * (t_hi + t_lo);
    sec.eccentricity = 0.5 * (t_hi - t_lo);
    return sec;
  }

  double
  SyntheticAAA::min_sac_lumen_diameter() const
  {
    const double s0 = inlet_length + proximal_landing;
    double       d  = std::numeric_limits<double>::max();
    for (unsigned int i = 0; i <= 1000; ++i)
      {
        const Section q = section(s0 + sac_length * i / 1000.);
        if (q.has_ilt)
          d = std::min(d, 2. * q.lumen_radius);
      }
    return d;
  }

  Point<3>
  SyntheticAAA::centreline_point(const double s) const
  {
    const auto tangent = [](const double phi) {
      return Tensor<1, 3>({std::sin(phi), 0., -std::cos(phi)});
    };
    const double a1 = neck_angle * M_PI / 180., a2 = iliac_angle * M_PI / 180.;
    const double s0 = inlet_length + proximal_landing;
    Point<3>     p(0., 0., inlet_length);
    // Straight inlet and neck.
    double l = std::min(s, s0);
    p += l * tangent(0.);
    if (s <= s0)
      return p;
    // Neck bend (towards +x).
    l = std::min(s - s0, neck_bend_length);
    if (a1 > 0.)
      {
        const double r = neck_bend_length / a1, phi = l / r;
        p += r * Tensor<1, 3>({1. - std::cos(phi), 0., -std::sin(phi)});
      }
    else
      p += l * tangent(0.);
    if (s <= s0 + neck_bend_length)
      return p;
    // Straight sac axis.
    const double l_sac_straight =
      sac_length - neck_bend_length - iliac_bend_length;
    l = std::min(s - s0 - neck_bend_length, l_sac_straight);
    p += l * tangent(a1);
    if (s <= s0 + neck_bend_length + l_sac_straight)
      return p;
    // Iliac bend back (towards -x).
    l = std::min(s - s0 - neck_bend_length - l_sac_straight, iliac_bend_length);
    if (a2 > 0.)
      {
        const double r = iliac_bend_length / a2;
        p += r * Tensor<1, 3>({std::cos(a1 - l / r) - std::cos(a1),
                               0.,
                               std::sin(a1 - l / r) - std::sin(a1)});
      }
    else
      p += l * tangent(a1);
    if (s <= s0 + sac_length)
      return p;
    // Straight distal landing zone and outlet.
    p += (s - s0 - sac_length) * tangent(a1 - a2);
    return p;
  }

  std::vector<double>
  SyntheticAAA::ring_arc_lengths() const
  {
    const double       length = centreline_length();
    const unsigned int n_s =
      static_cast<unsigned int>(std::ceil(length / axial_size - 1e-9));
    std::vector<double> s(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      s[k] = length * k / n_s;
    return s;
  }

  std::vector<VesselRing>
  SyntheticAAA::build_rings(Centreline &centreline) const
  {
    const std::vector<double> s   = ring_arc_lengths();
    const unsigned int        n_s = s.size() - 1;
    const unsigned int        n_t = n_circ;

    std::vector<Point<3>> points(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      points[k] = centreline_point(s[k]);
    centreline           = Centreline(points, Tensor<1, 3>({0., 1., 0.}));
    const Centreline &cl = centreline;

    std::vector<Section> sec(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      sec[k] = section(s[k]);

    // Wall luminal surface W(k,j) and radial directions first, then the wall
    // thickness offset from the discrete surface normal; ILT nodes between
    // the lumen circle and W.
    std::vector<std::vector<Point<3>>>     w_pos(n_s + 1,
                                             std::vector<Point<3>>(n_t));
    std::vector<std::vector<Tensor<1, 3>>> w_dir(
      n_s + 1, std::vector<Tensor<1, 3>>(n_t));
    for (unsigned int k = 0; k <= n_s; ++k)
      for (unsigned int j = 0; j < n_t; ++j)
        {
          const double theta = 2. * M_PI * j / n_t;
          w_dir[k][j] =
            std::cos(theta) * cl.normal(k) + std::sin(theta) * cl.binormal(k);
          w_pos[k][j] = points[k] + sec[k].eccentricity * cl.normal(k) +
                        sec[k].wall_inner_radius * w_dir[k][j];
        }
    std::vector<VesselRing> rings(n_s + 1);
    offset_wall_layers(
      w_pos,
      w_dir,
      wall_thickness,
      wall_layers,
      [&](const unsigned int k) {
        return "Synthetic AAA: the wall is inclined by more than 72 deg "
               "against the cross-section at s = " +
               fmt(s[k]) +
               " mm; lengthen 'Proximal transition length' / 'Distal "
               "transition length' or the bend lengths.";
      },
      rings);
    for (unsigned int k = 0; k <= n_s; ++k)
      {
        const Section &q = sec[k];
        rings[k].has_ilt = q.has_ilt;
        if (q.has_ilt)
          {
            rings[k].lumen.resize(n_t);
            for (unsigned int j = 0; j < n_t; ++j)
              rings[k].lumen[j] = points[k] + q.lumen_radius * w_dir[k][j];
          }
      }
    return rings;
  }

  VesselGeometry
  SyntheticAAA::build() const
  {
    VesselGeometry                geo;
    const std::vector<VesselRing> rings  = build_rings(geo.centreline);
    const std::vector<double>     s      = ring_arc_lengths();
    const unsigned int            n_s    = s.size() - 1;
    const double                  length = centreline_length();
    std::vector<Section>          sec(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      sec[k] = section(s[k]);
    AssertThrow(
      !sec[0].has_ilt && !sec[n_s].has_ilt,
      ExcMessage(
        "Synthetic AAA: the ILT reaches the inlet or outlet; check 'Sac length'."));
    geo.mesh = build_ring_mesh(
      rings,
      wall_layers,
      ilt_layers,
      geo.centreline,
      "Synthetic AAA (check 'Neck angle', 'Iliac angle' and their bend "
      "lengths)");
    CoarseMesh &mesh = geo.mesh;

    // Regions.
    const double s0              = inlet_length + proximal_landing;
    geo.regions.neck_straight    = {0., s0};
    geo.regions.sac_straight     = {s0 + neck_bend_length,
                                    s0 + sac_length - iliac_bend_length};
    geo.regions.iliac_straight   = {s0 + sac_length, length};
    geo.regions.proximal_landing = {inlet_length, s0};
    geo.regions.distal_landing   = {s0 + sac_length,
                                    s0 + sac_length + distal_landing};
    geo.reference_diameter       = lumen_diameter;
    geo.outer_diameters.resize(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      geo.outer_diameters[k] = 2. * (sec[k].wall_inner_radius + wall_thickness);
    geo.ilt_relative_depth =
      std::make_shared<SyntheticIltDepth>(geo.centreline, sec);

    // Calcification spots: centres in ILT+wall of the ILT region.
    double ilt_begin = length, ilt_end = 0.;
    for (unsigned int k = 0; k <= n_s; ++k)
      if (sec[k].has_ilt)
        {
          ilt_begin = std::min(ilt_begin, s[k]);
          ilt_end   = std::max(ilt_end, s[k]);
        }
    QGauss<1>                                gauss(4);
    std::vector<std::pair<Point<3>, double>> qp;
    double                                   tissue_volume = 0.;
    for (const auto &c : mesh.cells)
      {
        std::array<Point<3>, 8> v;
        for (unsigned int i = 0; i < 8; ++i)
          v[i] = mesh.vertices[c.vertices[i]];
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int bq = 0; bq < 4; ++bq)
            for (unsigned int cq = 0; cq < 4; ++cq)
              {
                double         det;
                const Point<3> x = trilinear(v,
                                             Point<3>(gauss.point(a)[0],
                                                      gauss.point(bq)[0],
                                                      gauss.point(cq)[0]),
                                             det);
                const double   w =
                  det * gauss.weight(a) * gauss.weight(bq) * gauss.weight(cq);
                qp.emplace_back(x, w);
                tissue_volume += w;
              }
      }
    std::vector<Point<3>> centres;
    if (n_spots > 0)
      {
        const double r_estimate =
          std::cbrt(3. * calc_fraction * tissue_volume / (4. * M_PI * n_spots));
        std::mt19937_64 gen(seed);
        for (unsigned int trial = 0; centres.size() < n_spots; ++trial)
          {
            AssertThrow(
              trial < 100000,
              ExcMessage(
                "Synthetic AAA: cannot place 'Number of calcification spots' "
                "spots two radii apart in the ILT region; reduce the number or "
                "'Calcified volume fraction'."));
            const double  ss = ilt_begin + uniform(gen) * (ilt_end - ilt_begin);
            const double  theta = 2. * M_PI * uniform(gen);
            const double  u     = uniform(gen);
            const Section q     = section(ss);
            const double  ds    = 1e-3;
            Tensor<1, 3>  t =
              centreline_point(ss + ds) - centreline_point(ss - ds);
            t /= t.norm();
            const Tensor<1, 3> n({0., 1., 0.});
            const Tensor<1, 3> b   = cross_product_3d(t, n);
            const Tensor<1, 3> dir = std::cos(theta) * n + std::sin(theta) * b;
            const Point<3>     c   = centreline_point(ss);
            const Point<3>     lum = c + q.lumen_radius * dir;
            const Point<3>     out = c + q.eccentricity * n +
                                 (q.wall_inner_radius + wall_thickness) * dir;
            const Point<3> x  = lum + u * (out - lum);
            bool           ok = true;
            for (const auto &y : centres)
              ok = ok && x.distance(y) >= 2. * r_estimate;
            if (ok)
              centres.push_back(x);
          }
        // Radius: the smallest r_c with vol{min_i |x - c_i| <= r_c} = fraction
        // * volume.
        std::vector<std::pair<double, double>> dw;
        dw.reserve(qp.size());
        for (const auto &[x, w] : qp)
          {
            double d = std::numeric_limits<double>::max();
            for (const auto &y : centres)
              d = std::min(d, x.distance(y));
            dw.emplace_back(d, w);
          }
        std::sort(dw.begin(), dw.end());
        double       acc    = 0.;
        double       r_calc = dw.back().first;
        const double target = calc_fraction * tissue_volume;
        for (unsigned int i = 0; i < dw.size(); ++i)
          {
            acc += dw[i].second;
            if (acc >= target)
              {
                r_calc = (i + 1 < dw.size()) ?
                           0.5 * (dw[i].first + dw[i + 1].first) :
                           dw[i].first;
                break;
              }
          }
        // h >= threshold  <=>  q(d / r) >= q_t  <=>  d <= r xi_t.
        const double q_t =
          (hu_threshold - hu_background) / (hu_peak - hu_background);
        const double xi_t = 2. / M_PI * std::acos(std::sqrt(q_t));
        geo.hounsfield    = std::make_shared<SpotHounsfieldField>(centres,
                                                               r_calc / xi_t,
                                                               hu_background,
                                                               hu_peak);
      }
    else
      geo.hounsfield =
        std::make_shared<Functions::ConstantFunction<3>>(hu_background);
    return geo;
  }
} // namespace evar
