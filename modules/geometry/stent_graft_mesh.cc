#include <deal.II/base/exceptions.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/input_files.h>
#include <modules/geometry/stent_graft_mesh.h>

#include <cmath>
#include <sstream>

namespace evar
{
  namespace
  {} // namespace

  void
  StentGraftMesh::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Stent-graft");
    {
      prm.declare_entry(
        "Nominal diameter",
        "25",
        Patterns::Double(0.),
        "Nominal SG diameter D: graft luminal diameter = stent exterior diameter. "
        "Units: mm, > 0. METHOD 5: 25.");
      prm.declare_entry("Length",
                        "102.5",
                        Patterns::Double(0.),
                        "SG (graft) length. Units: mm, > 0. METHOD 5: 102.5.");
      prm.declare_entry(
        "Modelled graft thickness",
        "0.1",
        Patterns::Double(0.),
        "Thickness of the graft in the model. METHOD 3 models the fabric with "
        "thickness reduced tenfold and modulus raised tenfold; METHOD 5 lists "
        "0.1 mm, read here as the modelled thickness. Units: mm, > 0.");
      prm.declare_entry("Graft circumferential elements",
                        "84",
                        Patterns::Integer(8),
                        "Graft elements around. >= 8.");
      prm.declare_entry(
        "Graft axial element size",
        "0.5",
        Patterns::Double(0.),
        "Target graft element length along the axis (rounded to fit L). "
        "Units: mm, > 0. Published 0.5.");
      prm.declare_entry("Number of limbs",
                        "5",
                        Patterns::Integer(1),
                        "Stent limbs (rings). METHOD 5: 5.");
      prm.declare_entry(
        "Limb height",
        "16",
        Patterns::Double(0.),
        "Axial extent of a limb, outer wire edge to outer wire edge. Units: mm, "
        "> wire width. METHOD 5: 16.");
      prm.declare_entry("Periods per limb",
                        "10",
                        Patterns::Integer(1),
                        "Sine periods around one limb. METHOD 5: 10.");
      prm.declare_entry(
        "Wire width",
        "0.33",
        Patterns::Double(0.),
        "Wire extent in the graft surface, normal to the wire. Units: mm. "
        "METHOD 5: 0.33.");
      prm.declare_entry(
        "Wire thickness",
        "0.33",
        Patterns::Double(0.),
        "Wire extent in the radial direction. Units: mm. METHOD 5: 0.33.");
      prm.declare_entry(
        "Stent end offset",
        "0.5",
        Patterns::Double(0.),
        "Axial distance between a graft end and the outer wire edge of the "
        "nearest limb. Not published: chosen. Units: mm, >= 0.");
      prm.declare_entry("Wire segments per period",
                        "22",
                        Patterns::Integer(4),
                        "Hex layers along the wire per sine period. >= 4.");
      prm.declare_entry(
        "Wire cross-section elements",
        "2",
        Patterns::Integer(1),
        "Elements across the wire in each direction (n x n per cross-section).");
      prm.declare_entry(
        "Crest refinement",
        "1",
        Patterns::Double(0.),
        "Weight of the turning angle against arc length when distributing the "
        "wire segments (0: equal arc length; 1: half of the segments follow the "
        "turning angle, i.e. go to the crests). >= 0.");
      prm.declare_entry(
        "Control curve points",
        "0",
        Patterns::Integer(0),
        "Number n_C of points of the control curves C_I and C_T of the morphing "
        "stages (METHOD 2, 4). 0: the resolution rule, two curve points per axial "
        "graft element, n_C = 2 ceil(L / 'Graft axial element size') + 1 (each slab "
        "is mapped rigidly, so a body in a bend needs l/ds >= 2 at eps_r = 1.5; "
        "morphing/README.md). Otherwise >= 2.");
    }
    prm.leave_subsection();
  }

  void
  StentGraftMesh::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Stent-graft");
    {
      diameter         = prm.get_double("Nominal diameter");
      graft_length     = prm.get_double("Length");
      graft_thickness  = prm.get_double("Modelled graft thickness");
      graft_circ       = prm.get_integer("Graft circumferential elements");
      graft_axial_size = prm.get_double("Graft axial element size");
      n_limbs          = prm.get_integer("Number of limbs");
      limb_height      = prm.get_double("Limb height");
      periods          = prm.get_integer("Periods per limb");
      wire_width       = prm.get_double("Wire width");
      wire_thickness   = prm.get_double("Wire thickness");
      end_offset       = prm.get_double("Stent end offset");
      segments         = prm.get_integer("Wire segments per period");
      wire_elements    = prm.get_integer("Wire cross-section elements");
      crest_refinement = prm.get_double("Crest refinement");
      n_control        = prm.get_integer("Control curve points");
      if (n_control == 0)
        n_control = 2 * static_cast<unsigned int>(
                          std::ceil(graft_length / graft_axial_size - 1e-9)) +
                    1;
      AssertThrow(
        n_control >= 2,
        ExcMessage(
          "Stent-graft: parameter 'Control curve points' must be 0 (resolution rule) or >= 2."));
    }
    prm.leave_subsection();
    validate();
  }

  void
  StentGraftMesh::validate() const
  {
    const std::string p = "Stent-graft: parameter '";
    for (const auto &[name, value] :
         std::vector<std::pair<std::string, double>>{
           {"Nominal diameter", diameter},
           {"Length", graft_length},
           {"Modelled graft thickness", graft_thickness},
           {"Graft axial element size", graft_axial_size},
           {"Wire width", wire_width},
           {"Wire thickness", wire_thickness}})
      AssertThrow(value > 0.,
                  ExcMessage(p + name + "' must be positive, is " + fmt(value) +
                             "."));
    AssertThrow(wire_thickness < 0.25 * diameter,
                ExcMessage(
                  p + "Wire thickness' (" + fmt(wire_thickness) +
                  " mm) must be below a quarter of the 'Nominal diameter'."));
    AssertThrow(limb_height > wire_width,
                ExcMessage(p + "Limb height' (" + fmt(limb_height) +
                           " mm) must exceed the 'Wire width' (" +
                           fmt(wire_width) + " mm)."));
    AssertThrow(n_limbs <= BoundaryIds::max_limbs,
                ExcMessage(p + "Number of limbs' must be at most " +
                           std::to_string(BoundaryIds::max_limbs) + "."));
    AssertThrow(
      n_limbs * limb_height + 2. * end_offset < graft_length,
      ExcMessage(
        p + "Number of limbs' x 'Limb height' + 2 'Stent end offset' (" +
        fmt(n_limbs * limb_height + 2. * end_offset) +
        " mm) must be shorter than the graft 'Length' (" + fmt(graft_length) +
        " mm): limbs would overlap or stick out."));
    // Crest: curvature radius of z = A sin(P x / R) at the crest is R^2/(A
    // P^2); the wire's inner edge folds if it is below half the wire width (10
    // % margin).
    const double r   = 0.5 * diameter;
    const double a   = 0.5 * (limb_height - wire_width);
    const double rho = r * r / (a * periods * periods);
    AssertThrow(rho > 0.55 * wire_width,
                ExcMessage(p + "Periods per limb' (" + std::to_string(periods) +
                           ") with 'Limb height' " + fmt(limb_height) +
                           " mm gives a crest "
                           "curvature radius of " +
                           fmt(rho) + " mm, below 0.55 x 'Wire width' (" +
                           fmt(0.55 * wire_width) +
                           " mm): the swept wire would fold."));
  }

  std::vector<LimbExtent>
  StentGraftMesh::limb_extents() const
  {
    std::vector<LimbExtent> limbs(n_limbs);
    const double            spacing =
      n_limbs > 1 ?
                   (graft_length - 2. * end_offset - limb_height) / (n_limbs - 1) :
                   0.;
    for (unsigned int m = 0; m < n_limbs; ++m)
      {
        const double z_c = n_limbs > 1 ?
                             -(end_offset + 0.5 * limb_height) - m * spacing :
                             -0.5 * graft_length;
        limbs[m]         = {z_c - 0.5 * limb_height, z_c + 0.5 * limb_height};
      }
    return limbs;
  }

  StentGraftGeometry
  StentGraftMesh::build() const
  {
    StentGraftGeometry geo;
    geo.limbs            = limb_extents();
    geo.nominal_diameter = diameter;
    geo.graft_thickness  = graft_thickness;
    const double r       = 0.5 * diameter;

    // Graft.
    CoarseMesh         graft;
    const unsigned int n_g = graft_circ;
    const unsigned int n_z = static_cast<unsigned int>(
      std::ceil(graft_length / graft_axial_size - 1e-9));
    std::vector<unsigned int> g((n_z + 1) * 2 * n_g);
    const auto G = [&](unsigned int k, unsigned int layer, unsigned int j)
      -> unsigned int & { return g[(k * 2 + layer) * n_g + (j % n_g)]; };
    for (unsigned int k = 0; k <= n_z; ++k)
      for (unsigned int layer = 0; layer < 2; ++layer)
        for (unsigned int j = 0; j < n_g; ++j)
          {
            const double theta = 2. * M_PI * j / n_g;
            const double rr    = r + layer * graft_thickness;
            G(k, layer, j) =
              graft.add_vertex(Point<3>(rr * std::cos(theta),
                                        rr * std::sin(theta),
                                        -graft_length * k / n_z));
          }
    for (unsigned int k = 0; k < n_z; ++k)
      {
        const double       z_mid    = -graft_length * (k + 0.5) / n_z;
        types::boundary_id outer_id = BoundaryIds::graft_outer;
        for (unsigned int m = 0; m < geo.limbs.size(); ++m)
          if (z_mid >= geo.limbs[m].z_min && z_mid <= geo.limbs[m].z_max)
            outer_id = BoundaryIds::graft_outer_limb(m);
        for (unsigned int j = 0; j < n_g; ++j)
          {
            graft.add_hex({{G(k, 0, j),
                            G(k, 0, j + 1),
                            G(k, 1, j),
                            G(k, 1, j + 1),
                            G(k + 1, 0, j),
                            G(k + 1, 0, j + 1),
                            G(k + 1, 1, j),
                            G(k + 1, 1, j + 1)}},
                          BodyIds::graft);
            graft.add_boundary_face({{G(k, 0, j),
                                      G(k, 0, j + 1),
                                      G(k + 1, 0, j),
                                      G(k + 1, 0, j + 1)}},
                                    BoundaryIds::graft_luminal);
            graft.add_boundary_face({{G(k, 1, j),
                                      G(k, 1, j + 1),
                                      G(k + 1, 1, j),
                                      G(k + 1, 1, j + 1)}},
                                    outer_id);
          }
      }
    for (const unsigned int k : {0u, n_z})
      for (unsigned int j = 0; j < n_g; ++j)
        graft.add_boundary_face(
          {{G(k, 0, j), G(k, 0, j + 1), G(k, 1, j), G(k, 1, j + 1)}},
          BoundaryIds::graft_end);

    // Stent: segment distribution over one period, phi in [0, 2 pi / P).
    const double        a      = 0.5 * (limb_height - wire_width);
    const double        P      = periods;
    const unsigned int  n_fine = 4000;
    const double        period = 2. * M_PI / P;
    std::vector<double> phi_f(n_fine + 1), monitor(n_fine + 1, 0.);
    {
      std::vector<double> ds(n_fine), dalpha(n_fine);
      double              s_tot = 0., a_tot = 0.;
      const auto          angle = [&](const double phi) {
        return std::atan2(a * P * std::cos(P * phi), r);
      };
      for (unsigned int i = 0; i <= n_fine; ++i)
        phi_f[i] = period * i / n_fine;
      for (unsigned int i = 0; i < n_fine; ++i)
        {
          const double dphi = phi_f[i + 1] - phi_f[i];
          const double dz =
            a * (std::sin(P * phi_f[i + 1]) - std::sin(P * phi_f[i]));
          ds[i]     = std::hypot(r * dphi, dz);
          dalpha[i] = std::abs(angle(phi_f[i + 1]) - angle(phi_f[i]));
          s_tot += ds[i];
          a_tot += dalpha[i];
        }
      for (unsigned int i = 0; i < n_fine; ++i)
        monitor[i + 1] =
          monitor[i] + ds[i] / s_tot + crest_refinement * dalpha[i] / a_tot;
    }
    std::vector<double> phi_seg(segments);
    for (unsigned int q = 0, i = 0; q < segments; ++q)
      {
        const double target = monitor.back() * q / segments;
        while (monitor[i + 1] < target)
          ++i;
        const double f = (target - monitor[i]) / (monitor[i + 1] - monitor[i]);
        phi_seg[q]     = phi_f[i] + f * (phi_f[i + 1] - phi_f[i]);
      }

    CoarseMesh         stent;
    const unsigned int n_x        = wire_elements;
    const unsigned int n_sections = periods * segments;
    const double       dtheta     = 2. * M_PI / n_g;
    // Distance from the axis of the graft's luminal facet at angle phi.
    const auto facet_radius = [&](const double phi) {
      const double jf    = std::floor(phi / dtheta);
      const double t_mid = (jf + 0.5) * dtheta;
      return r * std::cos(0.5 * dtheta) / std::cos(phi - t_mid);
    };
    for (unsigned int m = 0; m < geo.limbs.size(); ++m)
      {
        const double z_c = 0.5 * (geo.limbs[m].z_min + geo.limbs[m].z_max);
        std::vector<unsigned int> s_nodes(n_sections * (n_x + 1) * (n_x + 1));
        const auto                S = [&](unsigned int q,
                           unsigned int lat,
                           unsigned int rad) -> unsigned int                &{
          return s_nodes[((q % n_sections) * (n_x + 1) + rad) * (n_x + 1) +
                         lat];
        };
        for (unsigned int q = 0; q < n_sections; ++q)
          {
            const double phi = (q / segments) * period + phi_seg[q % segments];
            const double z   = z_c + a * std::sin(P * phi);
            // Unit normal of the wire in the unrolled (x = r phi, z) plane.
            const double tx = r, tz = a * P * std::cos(P * phi),
                         tn = std::hypot(tx, tz);
            const double nx = -tz / tn, nz = tx / tn;
            for (unsigned int lat = 0; lat <= n_x; ++lat)
              {
                const double off = wire_width * (double(lat) / n_x - 0.5);
                double       ph  = phi + off * nx / r;
                ph               = std::fmod(ph + 4. * M_PI, 2. * M_PI);
                const double zz  = z + off * nz;
                const double rho = facet_radius(ph);
                for (unsigned int rad = 0; rad <= n_x; ++rad)
                  {
                    const double rr = rho - wire_thickness * rad / n_x;
                    S(q, lat, rad)  = stent.add_vertex(
                      Point<3>(rr * std::cos(ph), rr * std::sin(ph), zz));
                  }
              }
          }
        for (unsigned int q = 0; q < n_sections; ++q)
          for (unsigned int lat = 0; lat < n_x; ++lat)
            for (unsigned int rad = 0; rad < n_x; ++rad)
              {
                stent.add_hex({{S(q, lat, rad),
                                S(q, lat + 1, rad),
                                S(q, lat, rad + 1),
                                S(q, lat + 1, rad + 1),
                                S(q + 1, lat, rad),
                                S(q + 1, lat + 1, rad),
                                S(q + 1, lat, rad + 1),
                                S(q + 1, lat + 1, rad + 1)}},
                              BodyIds::stent);
                if (rad == 0)
                  stent.add_boundary_face({{S(q, lat, 0),
                                            S(q, lat + 1, 0),
                                            S(q + 1, lat, 0),
                                            S(q + 1, lat + 1, 0)}},
                                          BoundaryIds::stent_exterior);
                if (rad + 1 == n_x)
                  stent.add_boundary_face({{S(q, lat, n_x),
                                            S(q, lat + 1, n_x),
                                            S(q + 1, lat, n_x),
                                            S(q + 1, lat + 1, n_x)}},
                                          BoundaryIds::stent_interior);
                if (lat == 0)
                  stent.add_boundary_face({{S(q, 0, rad),
                                            S(q, 0, rad + 1),
                                            S(q + 1, 0, rad),
                                            S(q + 1, 0, rad + 1)}},
                                          BoundaryIds::stent_lateral);
                if (lat + 1 == n_x)
                  stent.add_boundary_face({{S(q, n_x, rad),
                                            S(q, n_x, rad + 1),
                                            S(q + 1, n_x, rad),
                                            S(q + 1, n_x, rad + 1)}},
                                          BoundaryIds::stent_lateral);
              }
      }
    for (const auto *body : {&stent, &graft})
      for (const auto &c : body->cells)
        {
          std::array<Point<3>, 8> v;
          for (unsigned int i = 0; i < 8; ++i)
            v[i] = body->vertices[c.vertices[i]];
          AssertThrow(
            scaled_jacobian(v) > 0.,
            ExcMessage(
              "Stent-graft: the parameters produce an inverted cell; check "
              "'Periods per limb', 'Limb height', 'Wire width' and 'Wire "
              "segments per period'."));
        }
    geo.mesh = stent;
    geo.mesh.append(graft);

    std::vector<Point<3>> c(n_control);
    for (unsigned int j = 0; j < n_control; ++j)
      c[j] = Point<3>(0., 0., -graft_length * j / (n_control - 1));
    geo.control_curve = Centreline(c, Tensor<1, 3>({0., 1., 0.}));
    return geo;
  }
} // namespace evar
