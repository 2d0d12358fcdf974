#include <deal.II/base/exceptions.h>

#include <modules/core/geometry_ids.h>
#include <modules/core/ring_fit.h>
#include <modules/geometry/image_hounsfield_field.h>
#include <modules/geometry/input_files.h>
#include <modules/geometry/ring_mesh.h>
#include <modules/geometry/surface_vessel.h>
#include <modules/geometry/triangle_surface.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace evar
{
  namespace
  {
    const std::string context = "Surface vessel";

    /**
     * The distance r along the ray c + r e, inward from the surface crossing
     * at r_o, at which the unsigned distance from @p rays' surface first
     * reaches t: the ray's crossing with the surface offset inward by t.
     * Newton on d(r) - t (d'(r) = -nu . e, nu the unit vector to the closest
     * point; exact in one step against a planar facet), safeguarded by
     * bisection in the bracket [r_in, r_out] (d(r_in) >= t > d(r_out)); starts
     * at r_o - t, where d <= t. Throws @p message(why) if no point of the ray
     * inside r_o is t from the surface.
     */
    double
    wall_offset_on_ray(
      const SurfaceRayCaster                                &rays,
      const Point<3>                                        &c,
      const Tensor<1, 3>                                    &e,
      const double                                           r_o,
      const double                                           t,
      const std::function<std::string(const std::string &)> &message)
    {
      const double tol      = 1e-9 * (1. + t);
      const auto   distance = [&](const double r, Tensor<1, 3> &nu) {
        const Point<3>     x  = c + r * e;
        const Tensor<1, 3> to = rays.closest_point(x) - x;
        const double       d  = to.norm();
        nu                    = d > 0. ? to / d : e;
        return d;
      };
      double       r_out = r_o, r_in = -1.; // r_in < 0: no bracket yet
      double       r = std::max(r_o - t, 0.);
      Tensor<1, 3> nu;
      for (unsigned int it = 0; it < 200; ++it)
        {
          const double d = distance(r, nu);
          if (std::abs(d - t) <= tol)
            return r;
          if (d < t)
            r_out = r;
          else
            r_in = r;
          const double g = nu * e;
          double       next =
            g > 0.05 ? r - (t - d) / g : r - (t - d); // Newton; else Lipschitz
          const double lo = r_in < 0. ? 0. : r_in;
          if (!(next > lo && next < r_out))
            next = 0.5 * (lo + r_out);
          if (r_in < 0. && r_out <= tol)
            break;
          if (r_in >= 0. && r_out - r_in <= tol)
            return 0.5 * (r_in + r_out);
          r = next;
        }
      AssertThrow(r_in >= 0.,
                  ExcMessage(message(
                    "no point of the ray inside the outer-wall surface is "
                    "'Wall thickness' away from it (the vessel is too narrow "
                    "for the wall)")));
      return 0.5 * (r_in + r_out);
    }

    /** Lower and upper corner of the bounding box of @p points. */
    std::pair<Point<3>, Point<3>>
    bounding_box(const std::vector<Point<3>> &points)
    {
      Point<3> lo = points.front(), hi = points.front();
      for (const Point<3> &p : points)
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], p[d]);
            hi[d] = std::max(hi[d], p[d]);
          }
      return {lo, hi};
    }

    /** Largest edge of the bounding box of @p points. */
    double
    extent(const std::vector<Point<3>> &points)
    {
      const auto [lo, hi] = bounding_box(points);
      return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    }

    /**
     * The unit a length @p value (in mm if the file were right) was most
     * likely written in, given that it should lie in [@p lo, @p hi] mm: the
     * factor f of m, cm or um whose f value falls in that range, closest to
     * its geometric middle; "" if none does.
     */
    std::string
    likely_unit(const double value,
                const double lo,
                const double hi,
                double      &factor)
    {
      std::string best;
      double      best_off = std::numeric_limits<double>::max();
      for (const auto &[unit, f] : {std::make_pair("metres", 1e3),
                                    std::make_pair("centimetres", 10.),
                                    std::make_pair("micrometres", 1e-3)})
        if (f * value >= lo && f * value <= hi &&
            std::abs(std::log(f * value / std::sqrt(lo * hi))) < best_off)
          {
            best_off = std::abs(std::log(f * value / std::sqrt(lo * hi)));
            best     = unit;
            factor   = f;
          }
      return best;
    }

    /**
     * A vessel surface in mm has a mean diameter, surface area over pi times
     * its length (taken as the largest edge of its bounding box, within a
     * factor of about 2 for the curved vessels here), of some mm to some cm:
     * refused outside 1..300 mm (the aorta and the arteries meshed here are
     * 2..100 mm wide), naming the unit the file was most likely written in.
     */
    double
    check_surface_units(const TriangleSurface &s,
                        const std::string     &file,
                        const std::string     &parameter)
    {
      double area = 0.;
      for (const auto &t : s.triangles)
        area += 0.5 * cross_product_3d(s.vertices[t[1]] - s.vertices[t[0]],
                                       s.vertices[t[2]] - s.vertices[t[0]])
                        .norm();
      const double length   = extent(s.vertices);
      const double diameter = length > 0. ? area / (M_PI * length) : 0.;
      if (diameter >= 1. && diameter <= 300.)
        return diameter;
      double            f    = 1.;
      const std::string unit = likely_unit(diameter, 2., 100., f);
      AssertThrow(
        false,
        ExcMessage(
          context + ": mismatched units? The surface '" + file +
          "' (parameter '" + parameter +
          "') has a mean diameter (area / (pi "
          "x length)) of " +
          fmt(diameter) + " and a length of " + fmt(length) +
          " file units, far outside the 2..100 mm of an aorta or artery; "
          "lengths must be in mm. " +
          (unit.empty() ?
             std::string("Check the scale of the segmentation.") :
             "The file looks like it is in " + unit + " (scaled by " + fmt(f) +
               " it would be " + fmt(f * diameter) +
               " mm wide): export it in mm or scale it by " + fmt(f) + ".")));
      return diameter;
    }

    /**
     * The centreline in the units of the surfaces (taken to be mm: they
     * passed check_surface_units()). It runs inside the lumen from one end
     * of the vessel to the other, so in the same units it is longer than the
     * lumen's mean diameter @p lumen_diameter, no longer than the outer
     * surface's bounding box (largest edge; 2x allowed) and, if shorter than
     * a third of it, still inside that box (enlarged by a tenth). Else the
     * units differ (the likely one from the ratio of the extents); a
     * centreline of similar extent outside the box is in another frame.
     */
    void
    check_centreline_units(const Centreline      &centreline,
                           const std::string     &file,
                           const TriangleSurface &outer,
                           const std::string     &outer_file,
                           const double           lumen_diameter)
    {
      const std::vector<Point<3>> &points = centreline.get_points();
      const auto                   box    = bounding_box(outer.vertices);
      const double e_s = extent(outer.vertices), e_c = extent(points);
      const double pad   = 0.1 * e_s;
      unsigned int n_out = 0;
      for (const Point<3> &p : points)
        for (unsigned int d = 0; d < 3; ++d)
          if (p[d] < box.first[d] - pad || p[d] > box.second[d] + pad)
            {
              ++n_out;
              break;
            }
      const bool   outside  = 2 * n_out > points.size();
      const double ratio    = e_c / e_s;
      const bool   mismatch = centreline.length() < lumen_diameter ||
                            ratio > 2. || (ratio < 1. / 3. && outside);
      const std::string where = context + ": the centreline '" + file +
                                "' (parameter 'Centreline file') ";
      AssertThrow(mismatch || !outside,
                  ExcMessage(where +
                             "lies outside the bounding box of the "
                             "outer-wall surface '" +
                             outer_file + "' (" + std::to_string(n_out) +
                             " of " + std::to_string(points.size()) +
                             " points), with a similar extent (" + fmt(e_c) +
                             " against " + fmt(e_s) +
                             " mm): it is in another frame than the "
                             "surfaces (e.g. LPS against RAS, or another "
                             "origin). Export both from the same scene."));
      if (!mismatch)
        return;
      // The smaller of the two is in the larger unit.
      const bool        centreline_small = ratio < 1.;
      double            f                = 1.;
      const std::string unit =
        likely_unit(centreline_small ? ratio : 1. / ratio, 1. / 3., 3., f);
      AssertThrow(
        false,
        ExcMessage(
          where + "and the outer-wall surface '" + outer_file +
          "' have mismatched units: the centreline is " +
          fmt(centreline.length()) + " long and spans " + fmt(e_c) +
          " file units (largest edge of its bounding box), the surface spans " +
          fmt(e_s) + " and its lumen is " + fmt(lumen_diameter) +
          " wide (area / (pi x length)); " + std::to_string(n_out) + " of " +
          std::to_string(points.size()) +
          " centreline points lie outside the surface's bounding box. " +
          (unit.empty() ?
             std::string("Check the scales of the centreline and the "
                         "surfaces; all lengths are in mm.") :
             (centreline_small ? "The centreline looks like it is in " + unit +
                                   " (scale it by " + fmt(f) + " to mm)." :
                                 "The surfaces look like they are in " + unit +
                                   " (scale them by " + fmt(f) + " to mm)."))));
    }

    /**
     * A surface must be closed, or open only at the two vessel ends: no
     * non-manifold edge, and every boundary loop near the first or last
     * centreline point (one loop per end at most).
     */
    void
    check_closed(const TriangleSurface &s,
                 const std::string     &file,
                 const std::string     &parameter,
                 const Centreline      &centreline,
                 const double           max_radius)
    {
      const SurfaceTopology topo  = surface_topology(s);
      const std::string     where = context + ": the surface '" + file +
                                "' (parameter '" + parameter + "')";
      AssertThrow(topo.n_non_manifold_edges == 0,
                  ExcMessage(where + " is not a closed surface: " +
                             std::to_string(topo.n_non_manifold_edges) +
                             " edges belong to more than two triangles."));
      const Point<3> &first = centreline.get_points().front(),
                     &last  = centreline.get_points().back();
      unsigned int n_first = 0, n_last = 0;
      for (const Point<3> &c : topo.boundary_loop_centroids)
        {
          const bool at_first = c.distance(first) < max_radius,
                     at_last  = c.distance(last) < max_radius;
          n_first += at_first ? 1 : 0;
          n_last += at_last ? 1 : 0;
          AssertThrow(
            at_first || at_last,
            ExcMessage(
              where +
              " is not closed: it has a hole (a chain of edges that "
              "belong to one triangle only) around " +
              fmt(c) +
              ", away from the two vessel ends (the first and last "
              "centreline points). Close the surface (e.g. fill holes in "
              "the segmentation tool) and export it again."));
        }
      AssertThrow(
        n_first <= 1 && n_last <= 1,
        ExcMessage(where +
                   " is not closed: it has more than one open rim at a "
                   "vessel end (" +
                   std::to_string(topo.boundary_loop_centroids.size()) +
                   " boundary loops, " + std::to_string(topo.n_boundary_edges) +
                   " boundary edges)."));
    }
  } // namespace

  void
  SurfaceVessel::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Surface vessel");
    {
      prm.declare_entry(
        "Lumen surface file",
        "",
        Patterns::FileName(),
        "STL (ASCII or binary) of the luminal surface (blood/ILT or blood/wall "
        "interface), mm; closed, or open only at the two vessel ends.");
      prm.declare_entry(
        "Outer surface file",
        "",
        Patterns::FileName(),
        "STL (ASCII or binary) of the outer (abluminal) wall surface, mm; "
        "closed, or open only at the two vessel ends.");
      prm.declare_entry(
        "Centreline file",
        "",
        Patterns::FileName(),
        "Vessel centreline CSV, lines x,y,z (mm; a fourth column is ignored), "
        "proximal first; it must run inside the lumen, and its end points are "
        "the inlet and outlet cut planes.");
      prm.declare_entry(
        "Hounsfield volume file",
        "",
        Patterns::FileName(),
        "CT-like volume as legacy VTK STRUCTURED_POINTS (ASCII or BINARY), "
        "values in HU, positions in mm in the frame of the surfaces; sampled by "
        "trilinear interpolation; it must cover the whole vessel and be axis "
        "aligned (the legacy format has no direction matrix: resample an "
        "oblique CT first, doc/patient.md). Empty: constant 'Background "
        "Hounsfield value'.");
      prm.declare_entry(
        "Background Hounsfield value",
        "40",
        Patterns::Double(),
        "Hounsfield value used when no volume file is given. Units: HU.");
      prm.declare_entry(
        "Calcification threshold",
        "130",
        Patterns::Double(),
        "Hounsfield value that bounds calcified tissue in the mesh "
        "measurements (the Agatston threshold). Units: HU.");
      prm.declare_entry(
        "Wall thickness",
        "1.5",
        Patterns::Double(0.),
        "Constant wall thickness, inward from the outer surface along its "
        "normal. Units: mm, > 0. METHOD 5: 1.5 (CT does not resolve the wall).");
      prm.declare_entry("Wall layers",
                        "2",
                        Patterns::Integer(1),
                        "Elements through the wall.");
      prm.declare_entry("ILT layers",
                        "3",
                        Patterns::Integer(1),
                        "Elements through the ILT.");
      prm.declare_entry(
        "Axial element size",
        "1.0",
        Patterns::Double(0.),
        "Target ring spacing along the centreline (rounded so an integer number "
        "of rings fits). Units: mm, > 0.");
      prm.declare_entry(
        "Circumferential elements",
        "36",
        Patterns::Integer(8),
        "Rays (elements) around the vessel; a multiple of 4. >= 8.");
      prm.declare_entry(
        "ILT minimum thickness",
        "0.5",
        Patterns::Double(0.),
        "A ring has ILT where the lumen lies inside the wall's inner surface "
        "by more than this on at least one ray; thinner ILT is meshed as wall "
        "(below CT resolution, about 0.7 mm voxels). Units: mm, > 'ILT end "
        "thickness'.");
      prm.declare_entry(
        "ILT end thickness",
        "0.2",
        Patterns::Double(0.),
        "Smallest ILT thickness meshed on a ring with ILT (the lumen is moved "
        "inward where the ILT is thinner, so no ILT cell degenerates; as the "
        "synthetic AAA's parameter of the same name). Units: mm, > 0.");
      prm.declare_entry(
        "Maximum radius",
        "40",
        Patterns::Double(0.),
        "Only surface crossings within this distance of the centreline point "
        "count: more than the largest outer radius, less than the distance to "
        "other parts of the vessel in the cross-section plane. Units: mm.");
      prm.declare_entry(
        "End inset",
        "0.1",
        Patterns::Double(0.),
        "The first and last rings lie this far inside the centreline's end "
        "points, so that their rays do not graze the rims where the surfaces "
        "are cut open. Units: mm, < 'Axial element size' / 2.");
      prm.declare_entry(
        "Minimum scaled Jacobian",
        "0.2",
        Patterns::Double(-1., 1.),
        "The mesh is refused if a cell's scaled Jacobian (CoarseMesh "
        "scaled_jacobian()) is below this. Range (0, 1).");
      prm.declare_entry(
        "First normal hint",
        "0, 1, 0",
        Patterns::List(Patterns::Double(), 3, 3),
        "The first ring's normal n (angle 0 of the rays) is the unit vector "
        "closest to this, orthogonal to the first tangent (E7).");
      prm.declare_entry(
        "Reference lumen diameter",
        "0",
        Patterns::Double(0.),
        "D_Ao, the healthy lumen diameter the oversizing is measured against. "
        "Units: mm. 0: the mean lumen diameter over the proximal landing zone "
        "(unknown without one).");
      CentrelineRegions::declare_landing_zones(prm);
    }
    prm.leave_subsection();
  }

  void
  SurfaceVessel::parse_parameters(ParameterHandler  &prm,
                                  const std::string &base)
  {
    prm.enter_subsection("Surface vessel");
    {
      lumen_file      = resolve_input_file(prm.get("Lumen surface file"), base);
      outer_file      = resolve_input_file(prm.get("Outer surface file"), base);
      centreline_file = resolve_input_file(prm.get("Centreline file"), base);
      volume_file = resolve_input_file(prm.get("Hounsfield volume file"), base);
      background_hounsfield = prm.get_double("Background Hounsfield value");
      calc_threshold        = prm.get_double("Calcification threshold");
      wall_thickness        = prm.get_double("Wall thickness");
      wall_layers           = prm.get_integer("Wall layers");
      ilt_layers            = prm.get_integer("ILT layers");
      axial_size            = prm.get_double("Axial element size");
      n_circ                = prm.get_integer("Circumferential elements");
      ilt_min_thickness     = prm.get_double("ILT minimum thickness");
      ilt_end_thickness     = prm.get_double("ILT end thickness");
      max_radius            = prm.get_double("Maximum radius");
      end_inset             = prm.get_double("End inset");
      min_scaled_jacobian   = prm.get_double("Minimum scaled Jacobian");
      reference_diameter    = prm.get_double("Reference lumen diameter");
      const auto hint       = Utilities::string_to_double(
        Utilities::split_string_list(prm.get("First normal hint")));
      first_normal_hint = Tensor<1, 3>({hint[0], hint[1], hint[2]});
      regions.parse_landing_zones(prm, context);
    }
    prm.leave_subsection();
    const std::string p = context + ": parameter '";
    for (const auto &[name, file] :
         {std::make_pair("Lumen surface file", lumen_file),
          std::make_pair("Outer surface file", outer_file),
          std::make_pair("Centreline file", centreline_file)})
      AssertThrow(!file.empty(), ExcMessage(p + name + "' must name a file."));
    AssertThrow(wall_thickness > 0. && axial_size > 0. && max_radius > 0.,
                ExcMessage(
                  p +
                  "Wall thickness', 'Axial element size' and 'Maximum radius' "
                  "must be > 0."));
    AssertThrow(n_circ % 4 == 0,
                ExcMessage(
                  p + "Circumferential elements' must be a multiple of 4."));
    AssertThrow(
      ilt_end_thickness > 0. && ilt_min_thickness > ilt_end_thickness,
      ExcMessage(
        p + "ILT minimum thickness' must exceed 'ILT end thickness' (> 0)."));
    AssertThrow(end_inset < 0.5 * axial_size,
                ExcMessage(
                  p +
                  "End inset' must be below half the 'Axial element size'."));
    AssertThrow(min_scaled_jacobian > 0.,
                ExcMessage(p + "Minimum scaled Jacobian' must be > 0."));
    AssertThrow(first_normal_hint.norm() > 0.,
                ExcMessage(p +
                           "First normal hint' must not be the zero vector."));
  }

  VesselGeometry
  SurfaceVessel::build() const
  {
    VesselGeometry geo;
    require_input_file(centreline_file, "Centreline file", context);
    const Centreline      input = Centreline::read_csv(centreline_file);
    const TriangleSurface lumen = read_stl(lumen_file, "Lumen surface file");
    const TriangleSurface outer = read_stl(outer_file, "Outer surface file");
    // Units first: in metres or centimetres every later check would fail
    // with a message that does not say why.
    const double lumen_diameter =
      check_surface_units(lumen, lumen_file, "Lumen surface file");
    check_surface_units(outer, outer_file, "Outer surface file");
    check_centreline_units(
      input, centreline_file, outer, outer_file, lumen_diameter);
    AssertThrow(input.length() > 2. * end_inset + axial_size,
                ExcMessage(context + ": the centreline '" + centreline_file +
                           "' (" + fmt(input.length()) +
                           " mm) is shorter than 'Axial element size' + 2 "
                           "'End inset'."));
    // Rings from end_inset to L - end_inset along the input centreline.
    const double       length = input.length() - 2. * end_inset;
    const unsigned int n_s =
      static_cast<unsigned int>(std::ceil(length / axial_size - 1e-9));
    const unsigned int n_t = n_circ;
    {
      std::vector<Point<3>> points(n_s + 1);
      for (unsigned int k = 0; k <= n_s; ++k)
        points[k] = input.point_at(end_inset + length * k / n_s);
      geo.centreline = Centreline(points, first_normal_hint);
    }
    const Centreline &cl = geo.centreline;

    check_closed(lumen, lumen_file, "Lumen surface file", cl, max_radius);
    check_closed(outer, outer_file, "Outer surface file", cl, max_radius);
    const SurfaceRayCaster lumen_rays(lumen), outer_rays(outer);

    // Crossings of every ray with one surface; exactly one each.
    const auto crossing = [&](const SurfaceRayCaster &rays,
                              const std::string      &file,
                              const std::string      &what,
                              const unsigned int      k,
                              const unsigned int      j,
                              const Tensor<1, 3>     &dir) {
      const Point<3>           &c    = cl.get_points()[k];
      const std::vector<double> hits = rays.intersections(c, dir, max_radius);
      const std::string at = " at s = " + fmt(cl.arc_length(k) + end_inset) +
                             " mm (centreline point " + fmt(c) + " of '" +
                             centreline_file + "'), ray at " +
                             fmt(360. * j / n_t) + " deg";
      AssertThrow(
        hits.size() % 2 == 1,
        ExcMessage(
          context + ": the centreline lies outside the " + what + " surface '" +
          file + "'" + at + ": the ray " +
          (hits.empty() ? std::string("misses the surface") :
                          "crosses the surface " + std::to_string(hits.size()) +
                            " times (an even number)") +
          " within 'Maximum radius' = " + fmt(max_radius) +
          " mm. Check that the centreline runs inside the lumen, in the frame "
          "of the surfaces, and that 'Maximum radius' exceeds the vessel "
          "radius."));
      AssertThrow(
        hits.size() == 1,
        ExcMessage(
          context + ": the ray meets the " + what + " surface '" + file + "' " +
          std::to_string(hits.size()) + " times" + at +
          " (within 'Maximum radius' = " + fmt(max_radius) +
          " mm): the cross-section is not star-shaped about the centreline "
          "(a fold, a branch, or another part of the vessel within "
          "'Maximum radius'). Smooth the surface, move the centreline or "
          "reduce 'Maximum radius'."));
      return hits[0];
    };

    std::vector<std::vector<Tensor<1, 3>>> dir(n_s + 1,
                                               std::vector<Tensor<1, 3>>(n_t));
    std::vector<std::vector<double>> r_lumen(n_s + 1, std::vector<double>(n_t));
    std::vector<std::vector<double>> r_outer(n_s + 1, std::vector<double>(n_t));
    for (unsigned int k = 0; k <= n_s; ++k)
      for (unsigned int j = 0; j < n_t; ++j)
        {
          const double theta = 2. * M_PI * j / n_t;
          dir[k][j] =
            std::cos(theta) * cl.normal(k) + std::sin(theta) * cl.binormal(k);
          r_lumen[k][j] =
            crossing(lumen_rays, lumen_file, "lumen", k, j, dir[k][j]);
          const double r_o =
            crossing(outer_rays, outer_file, "outer-wall", k, j, dir[k][j]);
          AssertThrow(r_lumen[k][j] < r_o,
                      ExcMessage(context + ": at s = " +
                                 fmt(cl.arc_length(k) + end_inset) +
                                 " mm, ray at " + fmt(360. * j / n_t) +
                                 " deg, the lumen surface '" + lumen_file +
                                 "' lies outside the outer-wall surface '" +
                                 outer_file + "' (lumen at " +
                                 fmt(r_lumen[k][j]) + " mm, outer wall at " +
                                 fmt(r_o) + " mm from the centreline)."));
          r_outer[k][j] = r_o;
        }

    // Wall from the outer surface inward: its luminal surface W is the outer
    // surface offset inward by t (closest-point distance), on the rays; the
    // layers along W's normal, as the synthetic AAA's. ILT between lumen and
    // W.
    std::vector<std::vector<Point<3>>> w_pos(n_s + 1,
                                             std::vector<Point<3>>(n_t));
    std::vector<double> sep_max(n_s + 1, -std::numeric_limits<double>::max());
    const auto          at = [&](const unsigned int k, const unsigned int j) {
      return " at s = " + fmt(cl.arc_length(k) + end_inset) + " mm, ray at " +
             fmt(360. * j / n_t) + " deg";
    };
    for (unsigned int k = 0; k <= n_s; ++k)
      for (unsigned int j = 0; j < n_t; ++j)
        {
          const Point<3> &c = cl.get_points()[k];
          const double    r_w =
            wall_offset_on_ray(outer_rays,
                               c,
                               dir[k][j],
                               r_outer[k][j],
                               wall_thickness,
                               [&](const std::string &why) {
                                 return context + ": " + why + at(k, j) +
                                        " (outer-wall surface '" + outer_file +
                                        "').";
                               });
          AssertThrow(r_w > ilt_end_thickness,
                      ExcMessage(context + ": 'Wall thickness' (" +
                                 fmt(wall_thickness) + " mm) leaves no lumen" +
                                 at(k, j) + "."));
          w_pos[k][j] = c + r_w * dir[k][j];
          sep_max[k]  = std::max(sep_max[k], r_w - r_lumen[k][j]);
        }
    std::vector<VesselRing> rings(n_s + 1);
    offset_wall_layers(
      w_pos,
      dir,
      wall_thickness,
      wall_layers,
      [&](const unsigned int k) {
        return context + ": the outer-wall surface '" + outer_file +
               "' is inclined by more than 72 deg against the cross-section "
               "at s = " +
               fmt(cl.arc_length(k) + end_inset) +
               " mm; smooth the surface or the centreline there.";
      },
      rings);
    for (unsigned int k = 0; k <= n_s; ++k)
      rings[k].has_ilt = sep_max[k] > ilt_min_thickness;
    for (unsigned int k = 0; k <= n_s; ++k)
      if (rings[k].has_ilt && !(k > 0 && sep_max[k - 1] > ilt_min_thickness) &&
          !(k < n_s && sep_max[k + 1] > ilt_min_thickness))
        rings[k].has_ilt = false;
    for (unsigned int k = 0; k <= n_s; ++k)
      if (rings[k].has_ilt)
        {
          rings[k].lumen.resize(n_t);
          for (unsigned int j = 0; j < n_t; ++j)
            {
              const double r_w =
                (rings[k].wall[0][j] - cl.get_points()[k]) * dir[k][j];
              rings[k].lumen[j] =
                cl.get_points()[k] +
                std::min(r_lumen[k][j], r_w - ilt_end_thickness) * dir[k][j];
            }
        }
    geo.mesh =
      build_ring_mesh(rings, wall_layers, ilt_layers, cl, context, end_inset);

    // Mesh quality.
    {
      double       q_min = std::numeric_limits<double>::max();
      unsigned int c_min = 0;
      for (unsigned int c = 0; c < geo.mesh.cells.size(); ++c)
        {
          std::array<Point<3>, 8> v;
          for (unsigned int i = 0; i < 8; ++i)
            v[i] = geo.mesh.vertices[geo.mesh.cells[c].vertices[i]];
          const double q = scaled_jacobian(v);
          if (q < q_min)
            {
              q_min = q;
              c_min = c;
            }
        }
      if (q_min < min_scaled_jacobian)
        {
          Point<3> centre;
          for (const unsigned int v : geo.mesh.cells[c_min].vertices)
            centre += geo.mesh.vertices[v] / 8.;
          const double s = cl.polyline().project(centre).arc_length + end_inset;
          AssertThrow(
            false,
            ExcMessage(
              context + ": the smallest scaled Jacobian of the mesh is " +
              fmt(q_min) + " (" + body_name(geo.mesh.cells[c_min].material_id) +
              " cell near s = " + fmt(s) +
              " mm), below 'Minimum scaled "
              "Jacobian' = " +
              fmt(min_scaled_jacobian) +
              ". Smooth the surfaces there or change 'Axial element size' / "
              "'Circumferential elements'."));
        }
    }

    // Hounsfield field.
    if (volume_file.empty())
      geo.hounsfield =
        std::make_shared<Functions::ConstantFunction<3>>(background_hounsfield);
    else
      {
        auto field =
          std::make_shared<ImageHounsfieldField>(volume_file,
                                                 "Hounsfield volume file");
        const ScalarImage &img      = field->image();
        const double       e_volume = std::max({img.upper()[0] - img.origin[0],
                                                img.upper()[1] - img.origin[1],
                                                img.upper()[2] - img.origin[2]});
        const double       e_vessel = extent(geo.mesh.vertices);
        double             f        = 1.;
        const std::string  unit =
          likely_unit(e_volume / e_vessel, 1. / 3., 3., f);
        const std::string units_hint =
          (e_volume < e_vessel / 3. || e_volume > 3. * e_vessel) &&
              !unit.empty() ?
            " Mismatched units? The volume spans " + fmt(e_volume) +
              " file units, the vessel " + fmt(e_vessel) +
              " mm: the volume's origin and spacing look like they are in " +
              unit + " (scale them by " + fmt(f) + " to mm)." :
            std::string();
        for (const Point<3> &v : geo.mesh.vertices)
          if (!field->covers(v))
            {
              const double s = cl.polyline().project(v).arc_length + end_inset;
              AssertThrow(
                false,
                ExcMessage(
                  context + ": the volume '" + volume_file +
                  "' (parameter 'Hounsfield volume file', box " +
                  fmt(field->image().origin) + " to " +
                  fmt(field->image().upper()) +
                  " mm) does not cover the vessel: the mesh vertex " + fmt(v) +
                  " near s = " + fmt(s) +
                  " mm lies outside. Export a volume that contains the "
                  "whole vessel, in the frame of the surfaces." +
                  units_hint));
            }
        geo.hounsfield = field;
      }

    // Regions, diameters, ILT depth.
    // Landing zones are given along the input centreline; the mesh's centreline
    // starts end_inset later.
    for (const auto *r : {&regions.proximal_landing, &regions.distal_landing})
      AssertThrow(!r->valid() || (r->begin >= end_inset &&
                                  r->end <= input.length() - end_inset + 1e-9),
                  ExcMessage(context + ": a landing zone (" + fmt(r->begin) +
                             " to " + fmt(r->end) +
                             " mm) leaves the meshed part of the centreline, " +
                             fmt(end_inset) + " to " +
                             fmt(input.length() - end_inset) + " mm ('" +
                             centreline_file + "', 'End inset')."));
    geo.regions = regions;
    for (auto *r : {&geo.regions.proximal_landing, &geo.regions.distal_landing})
      if (r->valid())
        *r = {r->begin - end_inset, r->end - end_inset};
    std::vector<std::vector<Point<3>>> outer_rings(n_s + 1),
      lumen_rings(n_s + 1);
    std::vector<Tensor<1, 3>> normals(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      {
        outer_rings[k] = rings[k].wall[wall_layers];
        lumen_rings[k] = rings[k].has_ilt ? rings[k].lumen : rings[k].wall[0];
        normals[k]     = cl.tangent(k);
      }
    const std::vector<RingFit> outer_fit =
      fit_rings(outer_rings, normals, MPI_COMM_SELF);
    geo.outer_diameters.resize(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      geo.outer_diameters[k] = 2. * outer_fit[k].radius;
    geo.reference_diameter = reference_diameter;
    if (reference_diameter == 0. && geo.regions.proximal_landing.valid())
      {
        const std::vector<RingFit> lumen_fit =
          fit_rings(lumen_rings, normals, MPI_COMM_SELF);
        double       sum = 0.;
        unsigned int n   = 0;
        for (unsigned int k = 0; k <= n_s; ++k)
          if (geo.regions.proximal_landing.contains(cl.arc_length(k)))
            {
              sum += 2. * lumen_fit[k].radius;
              ++n;
            }
        geo.reference_diameter = n > 0 ? sum / n : 0.;
      }
    geo.ilt_relative_depth = std::make_shared<RingIltDepth>(cl, rings);
    return geo;
  }
} // namespace evar
