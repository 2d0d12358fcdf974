// The material field providers of materials/ as plugins a body selects with
// "Field providers" (parameters in subsection "Field provider <name>").
#include <deal.II/base/utilities.h>

#include <materials/material_field_providers.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/simulator_access.h>

#include <limits>
#include <memory>

namespace evar
{
  namespace
  {
    /** Fibres, diameter and blend weight from a centreline CSV (E17, E19). */
    class CentrelineFields : public MaterialFieldProvider<3>
    {
    public:
      static void
      declare_parameters(ParameterHandler &prm)
      {
        prm.declare_entry(
          "Centreline file",
          "",
          Patterns::Anything(),
          "CSV of centreline points x,y,z[,diameter] in mm (relative to the "
          "current directory).");
        CentrelineFieldProvider::declare_parameters(prm);
      }

      void
      parse_parameters(ParameterHandler &prm) override
      {
        const std::string file = prm.get("Centreline file");
        AssertThrow(
          !file.empty(),
          ExcMessage("Field provider centreline: 'Centreline file' is empty."));
        provider = std::make_unique<CentrelineFieldProvider>(
          VesselCentreline::read_csv(file),
          CentrelineFieldProvider::parse_settings(prm));
      }

      void
      fill(const Point<3> &X, MaterialPointFields<3> &fields) const override
      {
        provider->fill(X, fields);
      }

    private:
      std::unique_ptr<CentrelineFieldProvider> provider;
    };

    /** Scalar fields from CSV point clouds (nearest point). */
    class CsvFields : public MaterialFieldProvider<3>
    {
    public:
      static void
      declare_parameters(ParameterHandler &prm)
      {
        prm.declare_entry(
          "Fields",
          "",
          Patterns::Anything(),
          "Comma-separated 'field: file' pairs; field is one of Hounsfield, "
          "ILT relative depth, vessel diameter, blend weight; file a CSV of "
          "x,y,z,value (mm; HU, [0,1], mm, [0,1]).");
        prm.declare_entry(
          "Maximum distance",
          "1e300",
          Patterns::Double(0.),
          "A quadrature point farther than this from every CSV point is an "
          "error (the file does not cover the body). Units: mm. Range: > 0.");
      }

      void
      parse_parameters(ParameterHandler &prm) override
      {
        const double max_d = prm.get_double("Maximum distance");
        for (const auto &pair : Utilities::split_string_list(prm.get("Fields")))
          {
            const auto kv = Utilities::split_string_list(pair, ':');
            AssertThrow(
              kv.size() == 2,
              ExcMessage(
                "Field provider csv/Fields: expected 'field: file', got '" +
                pair + "'."));
            composite.add(std::make_shared<CsvFieldProvider>(
              kv[1], CsvFieldProvider::parse_target(kv[0]), max_d));
          }
      }

      void
      fill(const Point<3> &X, MaterialPointFields<3> &fields) const override
      {
        composite.fill(X, fields);
      }

    private:
      CompositeFieldProvider<3> composite;
    };

    /**
     * The fields the EVAR model itself knows (Mesh/Type = EVAR model; METHOD
     * section 3), for the vessel bodies:
     * - fibre directions from the model's centreline (E17);
     * - vessel diameter d = the model's outer (abluminal) diameter at the
     *   nearest centreline point, interpolated along the segment, and the
     *   blend weight lambda(d) with d_AA = 'Healthy diameter' or, if 0, the
     *   mean outer diameter over the model's proximal landing zone (E19);
     * - relative ILT depth (E20) from the model's ILT geometry;
     * - Hounsfield value (E21) from the model's Hounsfield field (synthetic
     *   spots, or the CT field of an imported vessel).
     * A field the model does not know (e.g. the ILT depth of an imported
     * vessel) is an error naming it, not a silent zero.
     */
    class EvarModelFields : public MaterialFieldProvider<3>,
                            public SimulatorAccess
    {
    public:
      static void
      declare_parameters(ParameterHandler &prm)
      {
        prm.declare_entry(
          "Fibre angle",
          "49.98",
          Patterns::Double(0., 90.),
          "Angle gamma between each of the two collagen fibre families and the "
          "circumferential direction (E17). Units: degrees. Range: [0, 90]. See "
          "'Field provider centreline' for the default's source.");
        prm.declare_entry(
          "Healthy diameter",
          "0",
          Patterns::Double(0.),
          "d_AA of (E19), measured as d is (outer vessel diameter). 0: the mean "
          "outer diameter of the model over its proximal landing zone (the most "
          "proximal healthy region). Units: mm. Range: >= 0.");
      }

      void
      parse_parameters(ParameterHandler &prm) override
      {
        const auto model = get_model_geometry();
        AssertThrow(
          model && model->has_vessel,
          ExcMessage(
            "Field provider 'EVAR model' needs 'Mesh/Type = EVAR model' with a vessel."));
        const VesselGeometry &v = model->vessel;
        AssertThrow(
          v.outer_diameters.size() == v.centreline.size(),
          ExcMessage(
            "Field provider 'EVAR model': the vessel model has no outer diameters along "
            "its centreline (E19); use the 'centreline' provider with a CSV instead."));
        AssertThrow(
          v.ilt_relative_depth,
          ExcMessage(
            "Field provider 'EVAR model': the vessel model has no ILT depth (E20)."));
        AssertThrow(
          v.hounsfield,
          ExcMessage(
            "Field provider 'EVAR model': the vessel model has no Hounsfield field "
            "(E21)."));
        double d_aa = prm.get_double("Healthy diameter");
        if (d_aa == 0.)
          {
            AssertThrow(
              v.regions.proximal_landing.valid(),
              ExcMessage(
                "Field provider 'EVAR model': 'Healthy diameter = 0' needs the model's "
                "proximal landing zone; set 'Healthy diameter'."));
            double       sum = 0.;
            unsigned int n   = 0;
            for (unsigned int j = 0; j < v.centreline.size(); ++j)
              if (v.regions.proximal_landing.contains(
                    v.centreline.arc_length(j)))
                {
                  sum += v.outer_diameters[j];
                  ++n;
                }
            AssertThrow(
              n > 0,
              ExcMessage(
                "Field provider 'EVAR model': no centreline point in the proximal "
                "landing zone."));
            d_aa = sum / n;
          }
        CentrelineFieldProvider::Settings settings;
        settings.fibre_angle =
          prm.get_double("Fibre angle") * numbers::PI / 180.;
        settings.healthy_diameter = d_aa;
        settings.diameter_source =
          CentrelineFieldProvider::DiameterSource::centreline;
        centreline = std::make_unique<CentrelineFieldProvider>(
          VesselCentreline(v.centreline.get_points(), v.outer_diameters),
          settings);
        ilt_depth  = v.ilt_relative_depth;
        hounsfield = v.hounsfield;
      }

      void
      fill(const Point<3> &X, MaterialPointFields<3> &fields) const override
      {
        centreline->fill(X, fields);
        fields.ilt_relative_depth = ilt_depth->value(X);
        fields.hounsfield         = hounsfield->value(X);
      }

    private:
      std::unique_ptr<CentrelineFieldProvider> centreline;
      std::shared_ptr<const Function<3>>       ilt_depth, hounsfield;
    };
  } // namespace

  EVAR_REGISTER_FIELD_PROVIDER(
    EvarModelFields,
    "EVAR model",
    "Fibres, outer vessel diameter and blend weight, ILT depth and Hounsfield "
    "value from the EVAR model's own geometry (E17, E19-E21).")
  EVAR_REGISTER_FIELD_PROVIDER(
    CentrelineFields,
    "centreline",
    "Fibres, vessel diameter and blend weight from a vessel centreline (E17, E19).")
  EVAR_REGISTER_FIELD_PROVIDER(
    CsvFields,
    "csv",
    "Scalar fields from CSV point clouds x,y,z,value (nearest point).")
} // namespace evar
