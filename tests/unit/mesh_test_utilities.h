#pragma once
// Helpers shared by the mesh tests: build a model from a parameter file with
// optional overrides and measure it on a serial triangulation.
#include <deal.II/base/parameter_handler.h>

#include <deal.II/grid/tria.h>

#include <modules/geometry/model_geometry.h>

#include <map>
#include <string>

namespace evar::mesh_testing
{
  inline std::string
  preset(const std::string &name)
  {
    return std::string(EVAR_SOURCE_DIR) + "/prm/" + name + ".prm";
  }

  /** Parameters of @p prm_file with "Subsection/Entry" -> value overrides applied. */
  inline ModelGeometryBuilder
  make_builder(const std::string                        &prm_file,
               const std::map<std::string, std::string> &overrides = {})
  {
    ParameterHandler prm;
    prm.declare_entry("Output directory", ".", Patterns::Anything());
    ModelGeometryBuilder::declare_parameters(prm);
    prm.parse_input(prm_file);
    for (const auto &[key, value] : overrides)
      {
        const auto slash = key.find('/');
        prm.enter_subsection(key.substr(0, slash));
        prm.set(key.substr(slash + 1), value);
        prm.leave_subsection();
      }
    ModelGeometryBuilder builder;
    builder.parse_parameters(prm, std::string(EVAR_SOURCE_DIR) + "/prm");
    return builder;
  }

  struct MeasuredModel
  {
    ModelGeometry  geometry;
    MeshStatistics stats;
  };

  inline MeasuredModel
  build_and_measure(const std::string                        &prm_file,
                    const std::map<std::string, std::string> &overrides = {})
  {
    MeasuredModel m;
    m.geometry = make_builder(prm_file, overrides).build();
    Triangulation<3> tria;
    m.geometry.create_triangulation(tria);
    m.stats = measure_mesh(tria, m.geometry.measurement_input());
    return m;
  }
} // namespace evar::mesh_testing
