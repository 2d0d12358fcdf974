#include <deal.II/base/function.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/straight_tube_vessel.h>

#include <cmath>
#include <memory>

namespace evar
{
  void
  StraightTubeVessel::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Tube vessel");
    prm.declare_entry(
      "Lumen diameter",
      "22.5",
      Patterns::Double(0.),
      "Luminal diameter D_Ao (mm, > 0); the oversizing is measured against it.");
    prm.declare_entry("Wall thickness",
                      "1.5",
                      Patterns::Double(0.),
                      "Constant wall thickness (mm, > 0).");
    prm.declare_entry("Length",
                      "60",
                      Patterns::Double(0.),
                      "Length of the tube (mm, > 'Inlet length').");
    prm.declare_entry(
      "Inlet length",
      "10",
      Patterns::Double(0.),
      "Length of tube proximal of the origin, where the SG's proximal end is built (mm).");
    prm.declare_entry("Axial element size",
                      "2.5",
                      Patterns::Double(0.),
                      "Target hex length along the tube (mm).");
    prm.declare_entry("Circumferential elements",
                      "32",
                      Patterns::Integer(3),
                      "Hexes around (>= 3).");
    prm.declare_entry("Wall layers",
                      "2",
                      Patterns::Integer(1),
                      "Hexes through the wall (>= 1).");
    prm.declare_entry(
      "Hounsfield background",
      "40",
      Patterns::Double(),
      "Hounsfield value everywhere (HU): below the calcification threshold, no calcification.");
    prm.leave_subsection();
  }

  void
  StraightTubeVessel::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Tube vessel");
    diameter      = prm.get_double("Lumen diameter");
    thickness     = prm.get_double("Wall thickness");
    length        = prm.get_double("Length");
    inlet_length  = prm.get_double("Inlet length");
    axial_size    = prm.get_double("Axial element size");
    n_circ        = prm.get_integer("Circumferential elements");
    wall_layers   = prm.get_integer("Wall layers");
    hu_background = prm.get_double("Hounsfield background");
    prm.leave_subsection();
    for (const auto &[name, value] :
         std::vector<std::pair<std::string, double>>{
           {"Lumen diameter", diameter},
           {"Wall thickness", thickness},
           {"Length", length},
           {"Axial element size", axial_size}})
      AssertThrow(value > 0.,
                  ExcMessage("Tube vessel: parameter '" + name +
                             "' must be positive."));
    AssertThrow(
      inlet_length < length,
      ExcMessage("Tube vessel: 'Inlet length' must be shorter than 'Length'."));
    AssertThrow(axial_size <= 0.5 * length,
                ExcMessage(
                  "Tube vessel: 'Axial element size' (" +
                  std::to_string(axial_size) +
                  " mm) leaves fewer than two elements along the 'Length' (" +
                  std::to_string(length) + " mm)."));
  }

  VesselGeometry
  StraightTubeVessel::build() const
  {
    VesselGeometry     geo;
    CoarseMesh        &mesh = geo.mesh;
    const unsigned int n_s =
      static_cast<unsigned int>(std::ceil(length / axial_size - 1e-9));
    std::vector<Point<3>> axis(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      axis[k] = Point<3>(0., 0., inlet_length - length * k / n_s);
    geo.centreline = Centreline(axis, Tensor<1, 3>({0., 1., 0.}));

    std::vector<unsigned int> node((n_s + 1) * (wall_layers + 1) * n_circ);
    const auto index = [&](unsigned int k, unsigned int l, unsigned int j) {
      return (k * (wall_layers + 1) + l) * n_circ + (j % n_circ);
    };
    for (unsigned int k = 0; k <= n_s; ++k)
      for (unsigned int l = 0; l <= wall_layers; ++l)
        for (unsigned int j = 0; j < n_circ; ++j)
          {
            const double r       = 0.5 * diameter + thickness * l / wall_layers;
            const double theta   = 2. * M_PI * j / n_circ;
            node[index(k, l, j)] = mesh.add_vertex(
              Point<3>(r * std::cos(theta), r * std::sin(theta), axis[k][2]));
          }
    const auto A = [&](unsigned int k, unsigned int l, unsigned int j) {
      return node[index(k, l, j)];
    };
    for (unsigned int k = 0; k < n_s; ++k)
      for (unsigned int j = 0; j < n_circ; ++j)
        {
          for (unsigned int l = 0; l < wall_layers; ++l)
            mesh.add_hex({{A(k, l, j),
                           A(k, l, j + 1),
                           A(k, l + 1, j),
                           A(k, l + 1, j + 1),
                           A(k + 1, l, j),
                           A(k + 1, l, j + 1),
                           A(k + 1, l + 1, j),
                           A(k + 1, l + 1, j + 1)}},
                         BodyIds::wall);
          mesh.add_boundary_face(
            {{A(k, 0, j), A(k, 0, j + 1), A(k + 1, 0, j), A(k + 1, 0, j + 1)}},
            BoundaryIds::lumen);
          mesh.add_boundary_face({{A(k, wall_layers, j),
                                   A(k, wall_layers, j + 1),
                                   A(k + 1, wall_layers, j),
                                   A(k + 1, wall_layers, j + 1)}},
                                 BoundaryIds::abluminal);
        }
    for (unsigned int j = 0; j < n_circ; ++j)
      for (unsigned int l = 0; l < wall_layers; ++l)
        {
          mesh.add_boundary_face(
            {{A(0, l, j), A(0, l, j + 1), A(0, l + 1, j), A(0, l + 1, j + 1)}},
            BoundaryIds::inlet);
          mesh.add_boundary_face({{A(n_s, l, j),
                                   A(n_s, l, j + 1),
                                   A(n_s, l + 1, j),
                                   A(n_s, l + 1, j + 1)}},
                                 BoundaryIds::outlet);
        }
    geo.regions.neck_straight    = {0., length};
    geo.regions.proximal_landing = {inlet_length, length};
    geo.regions.distal_landing   = {inlet_length, length};
    geo.hounsfield =
      std::make_shared<Functions::ConstantFunction<3>>(hu_background);
    geo.reference_diameter = diameter;
    return geo;
  }
} // namespace evar
