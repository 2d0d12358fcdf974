// The material field providers of materials/ as plugins a body selects with
// "Field providers" (parameters in subsection "Field provider <name>").
#include <deal.II/base/utilities.h>

#include <materials/material_field_providers.h>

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
        prm.declare_entry("Centreline file", "", Patterns::Anything(),
                          "CSV of centreline points x,y,z[,diameter] in mm (relative to the "
                          "current directory).");
        CentrelineFieldProvider::declare_parameters(prm);
      }

      void
      parse_parameters(ParameterHandler &prm) override
      {
        const std::string file = prm.get("Centreline file");
        AssertThrow(!file.empty(), ExcMessage("Field provider centreline: 'Centreline file' is empty."));
        provider = std::make_unique<CentrelineFieldProvider>(VesselCentreline::read_csv(file),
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
        prm.declare_entry("Fields", "", Patterns::Anything(),
                          "Comma-separated 'field: file' pairs; field is one of Hounsfield, "
                          "ILT relative depth, vessel diameter, blend weight; file a CSV of "
                          "x,y,z,value (mm; HU, [0,1], mm, [0,1]).");
        prm.declare_entry("Maximum distance", "1e300", Patterns::Double(0.),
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
            AssertThrow(kv.size() == 2,
                        ExcMessage("Field provider csv/Fields: expected 'field: file', got '" + pair + "'."));
            composite.add(
              std::make_shared<CsvFieldProvider>(kv[1], CsvFieldProvider::parse_target(kv[0]), max_d));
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
  } // namespace

  EVAR_REGISTER_FIELD_PROVIDER(CentrelineFields,
                               "centreline",
                               "Fibres, vessel diameter and blend weight from a vessel centreline (E17, E19).")
  EVAR_REGISTER_FIELD_PROVIDER(CsvFields, "csv", "Scalar fields from CSV point clouds x,y,z,value (nearest point).")
} // namespace evar
