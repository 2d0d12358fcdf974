#include <deal.II/base/exceptions.h>

#include <modules/geometry/model_geometry.h>

#include <sstream>

namespace evar
{
  CoarseMesh
  ModelGeometry::coarse_mesh() const
  {
    CoarseMesh mesh;
    if (has_vessel)
      mesh.append(vessel.mesh);
    if (has_stent_graft)
      mesh.append(stent_graft.mesh);
    return mesh;
  }

  void
  ModelGeometry::create_triangulation(Triangulation<3> &tria) const
  {
    fill_triangulation(coarse_mesh(), tria);
  }

  Centreline
  ModelGeometry::target_control_curve() const
  {
    AssertThrow(
      has_vessel && has_stent_graft && vessel.regions.proximal_landing.valid(),
      ExcMessage(
        "C_T needs a vessel with a known proximal landing zone and an SG."));
    const Centreline &c_i = stent_graft.control_curve;
    return vessel.centreline.sub_curve(vessel.regions.proximal_landing.begin,
                                       c_i.length(),
                                       c_i.size());
  }

  MeshMeasurementInput
  ModelGeometry::measurement_input() const
  {
    MeshMeasurementInput in;
    if (has_vessel)
      {
        in.vessel_centreline = &vessel.centreline;
        in.regions           = vessel.regions;
        in.hounsfield        = vessel.hounsfield.get();
        in.calc_threshold    = calc_threshold;
        // Every vessel node lies within about this distance of its
        // cross-section centre.
        double      r = 0., ds = 0.;
        const auto &c = vessel.centreline.get_points();
        for (unsigned int j = 1; j < c.size(); ++j)
          ds = std::max(ds, c[j].distance(c[j - 1]));
        for (const auto &p : vessel.mesh.vertices)
          {
            double d = std::numeric_limits<double>::max();
            for (const auto &x : c)
              d = std::min(d, p.distance(x));
            r = std::max(r, d);
          }
        in.section_search_radius = 1.2 * r + ds;
      }
    if (has_stent_graft)
      in.sg_axis = &stent_graft.control_curve;
    return in;
  }

  void
  ModelGeometryBuilder::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    {
      prm.declare_entry(
        "Vessel source",
        "synthetic",
        Patterns::Selection("synthetic|tube|gmsh|surfaces|none"),
        "Where the vessel comes from: the synthetic AAA generator (subsection "
        "'Synthetic AAA'), a straight tube (subsection 'Tube vessel'), a Gmsh "
        "import, lumen and outer-wall surfaces with a centreline and a CT "
        "volume (subsection 'Surface vessel'), or no vessel.");
      prm.declare_entry("Stent-graft",
                        "true",
                        Patterns::Bool(),
                        "Whether to build the SG bodies.");
    }
    prm.leave_subsection();
    SyntheticAAA::declare_parameters(prm);
    StraightTubeVessel::declare_parameters(prm);
    GmshImport::declare_parameters(prm);
    SurfaceVessel::declare_parameters(prm);
    StentGraftMesh::declare_parameters(prm);
  }

  void
  ModelGeometryBuilder::parse_parameters(ParameterHandler  &prm,
                                         const std::string &base)
  {
    prm.enter_subsection("Geometry");
    vessel_source    = prm.get("Vessel source");
    with_stent_graft = prm.get_bool("Stent-graft");
    prm.leave_subsection();
    if (vessel_source == "synthetic")
      {
        synthetic.parse_parameters(prm);
        prm.enter_subsection("Synthetic AAA");
        calc_threshold = prm.get_double("Calcification threshold");
        prm.leave_subsection();
      }
    else if (vessel_source == "tube")
      tube.parse_parameters(prm);
    else if (vessel_source == "gmsh")
      gmsh.parse_parameters(prm, base);
    else if (vessel_source == "surfaces")
      {
        surfaces.parse_parameters(prm, base);
        calc_threshold = surfaces.calc_threshold;
      }
    if (with_stent_graft)
      stent_graft.parse_parameters(prm);
    if (vessel_source == "tube" && with_stent_graft)
      AssertThrow(
        stent_graft.length() <= tube.length_available_for_stent_graft(),
        ExcMessage(
          "Stent-graft: parameter 'Length' (" +
          std::to_string(stent_graft.length()) +
          " mm) is longer than the tube vessel from the origin to its outlet (" +
          std::to_string(tube.length_available_for_stent_graft()) +
          " mm = Tube vessel 'Length' - 'Inlet length')."));
    if (vessel_source == "synthetic" && with_stent_graft)
      {
        std::ostringstream msg;
        msg
          << "Stent-graft: parameter 'Length' (" << stent_graft.length()
          << " mm) is longer than the synthetic vessel from the proximal landing position ("
          << synthetic.length_available_for_stent_graft()
          << " mm = Synthetic AAA 'Proximal landing zone length' + 'Sac length' + 'Distal "
             "landing zone length' + 'Outlet length').";
        AssertThrow(stent_graft.length() <=
                      synthetic.length_available_for_stent_graft(),
                    ExcMessage(msg.str()));
        std::ostringstream msg2;
        const double       d_min   = synthetic.min_sac_lumen_diameter();
        const double       d_outer = stent_graft.outer_diameter();
        msg2
          << "Synthetic AAA: the sac lumen (where there is ILT) narrows to "
          << d_min
          << " mm ('Sac lumen diameter', 'ILT onset', 'ILT end thickness'), not wider than "
             "the SG's outer diameter (Stent-graft 'Nominal diameter' + 2 'Modelled graft "
             "thickness' = "
          << d_outer << " mm): the SG would touch the sac.";
        AssertThrow(d_min > d_outer, ExcMessage(msg2.str()));
      }
  }

  ModelGeometry
  ModelGeometryBuilder::build() const
  {
    ModelGeometry geo;
    geo.calc_threshold = calc_threshold;
    if (vessel_source == "synthetic")
      {
        geo.vessel     = synthetic.build();
        geo.has_vessel = true;
      }
    else if (vessel_source == "tube")
      {
        geo.vessel     = tube.build();
        geo.has_vessel = true;
      }
    else if (vessel_source == "gmsh")
      {
        geo.vessel     = gmsh.build();
        geo.has_vessel = true;
      }
    else if (vessel_source == "surfaces")
      {
        geo.vessel     = surfaces.build();
        geo.has_vessel = true;
      }
    if (with_stent_graft)
      {
        geo.stent_graft     = stent_graft.build();
        geo.has_stent_graft = true;
      }
    return geo;
  }
} // namespace evar
