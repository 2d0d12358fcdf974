#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

#include <modules/geometry/gmsh_import.h>
#include <modules/geometry/mesh_generator.h>

#include <cmath>

namespace evar
{
  void
  MeshGenerator::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    prm.declare_entry("Type", "quarter cylinder", Patterns::Selection("quarter cylinder|block|cook membrane|gmsh|EVAR model"),
                      "Which mesh to build: 'quarter cylinder' (ids 0 inner, 1 outer, 2 x=0, "
                      "3 y=0, 4 z=0, 5 z=length), 'block' (ids 0..5 on x=0,x=lx,y=0,y=ly,z=0,z=lz), "
                      "'cook membrane' (Cook's tapered panel, corners (0,0), (48,44), (48,60), "
                      "(0,44) mm, thickness lz, 'Block cells' nx x ny x nz; ids 0 clamped edge "
                      "x=0, 1 loaded edge x=48, 2/3 lower/upper edge, 4/5 z faces) "
                      "'gmsh' (read 'File name') or 'EVAR model' (synthetic AAA and stent-graft, "
                      "subsections Geometry, Synthetic AAA, Gmsh vessel, Stent-graft).");
    prm.declare_entry("Inner radius", "1.0", Patterns::Double(0.), "Quarter cylinder inner radius. Units: mm. Range: > 0.");
    prm.declare_entry("Outer radius", "2.0", Patterns::Double(0.), "Quarter cylinder outer radius. Units: mm. Range: > inner radius.");
    prm.declare_entry("Length", "1.0", Patterns::Double(0.), "Quarter cylinder length along z. Units: mm. Range: > 0.");
    prm.declare_entry("Radial cells", "4", Patterns::Integer(1), "Quarter cylinder cells through the wall. Range: >= 1.");
    prm.declare_entry("Circumferential cells", "8", Patterns::Integer(1), "Quarter cylinder cells over the quarter circumference. Range: >= 1.");
    prm.declare_entry("Axial cells", "1", Patterns::Integer(1), "Quarter cylinder cells along z. Range: >= 1.");
    prm.declare_entry("Block size", "1, 1, 1", Patterns::List(Patterns::Double(0.), 3, 3),
                      "Block edge lengths lx, ly, lz. Units: mm. Range: > 0.");
    prm.declare_entry("Block cells", "2, 2, 2", Patterns::List(Patterns::Integer(1), 3, 3),
                      "Block subdivisions nx, ny, nz. Range: >= 1.");
    prm.declare_entry("File name", "", Patterns::Anything(),
                      "Gmsh .msh file (Type = gmsh); relative to the current directory.");
    prm.declare_entry("Material id", "0", Patterns::Integer(0, 254),
                      "Body (material) id of every cell of a generated mesh. Range: 0..254.");
    prm.declare_entry("Global refinements", "0", Patterns::Integer(0, 8),
                      "Uniform refinements of the coarse mesh. Range: 0..8.");
    prm.leave_subsection();
    ModelGeometryBuilder::declare_parameters(prm);
  }

  void
  MeshGenerator::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    type              = prm.get("Type");
    inner_radius      = prm.get_double("Inner radius");
    outer_radius      = prm.get_double("Outer radius");
    length            = prm.get_double("Length");
    n_radial          = prm.get_integer("Radial cells");
    n_circumferential = prm.get_integer("Circumferential cells");
    n_axial           = prm.get_integer("Axial cells");
    const auto size   = Utilities::string_to_double(Utilities::split_string_list(prm.get("Block size")));
    const auto cells  = Utilities::string_to_int(Utilities::split_string_list(prm.get("Block cells")));
    lx = size[0], ly = size[1], lz = size[2];
    nx = cells[0], ny = cells[1], nz = cells[2];
    file_name          = prm.get("File name");
    material_id        = prm.get_integer("Material id");
    global_refinements = prm.get_integer("Global refinements");
    prm.leave_subsection();
    if (type == "quarter cylinder")
      AssertThrow(outer_radius > inner_radius && inner_radius > 0.,
                  ExcMessage("Mesh: 'Outer radius' (" + std::to_string(outer_radius) +
                             " mm) must exceed 'Inner radius' (" + std::to_string(inner_radius) +
                             " mm), and both be positive."));
    if (type == "EVAR model")
      {
        ModelGeometryBuilder builder;
        builder.parse_parameters(prm, "");
        geometry = std::make_shared<const ModelGeometry>(builder.build());
      }
    if (type == "gmsh")
      {
        AssertThrow(!file_name.empty(), ExcMessage("Mesh: Type = gmsh needs 'File name'."));
        // The one Gmsh path (modules/geometry/gmsh_import.h); tags kept as ids.
        gmsh_mesh = std::make_shared<const CoarseMesh>(
          read_gmsh_mesh(file_name, nullptr, nullptr, "Mesh", "Mesh/File name"));
      }
  }

  void
  MeshGenerator::quarter_cylinder(Triangulation<3> &       tria,
                                  const double             a,
                                  const double             b,
                                  const double             L,
                                  const unsigned int       nr,
                                  const unsigned int       nt,
                                  const unsigned int       nz,
                                  const types::material_id material_id)
  {
    std::vector<Point<3>> vertices;
    const auto index = [&](unsigned int i, unsigned int j, unsigned int k) {
      return (k * (nt + 1) + j) * (nr + 1) + i;
    };
    for (unsigned int k = 0; k <= nz; ++k)
      for (unsigned int j = 0; j <= nt; ++j)
        for (unsigned int i = 0; i <= nr; ++i)
          {
            const double r  = a + (b - a) * i / nr;
            const double th = 0.5 * M_PI * j / nt;
            // Exact zeros on the symmetry planes.
            const double c = (j == nt) ? 0. : std::cos(th);
            const double s = (j == 0) ? 0. : std::sin(th);
            vertices.emplace_back(r * c, r * s, L * k / nz);
          }
    std::vector<CellData<3>> cells;
    for (unsigned int k = 0; k < nz; ++k)
      for (unsigned int j = 0; j < nt; ++j)
        for (unsigned int i = 0; i < nr; ++i)
          {
            CellData<3> cell;
            cell.vertices    = {index(i, j, k),     index(i + 1, j, k),
                                index(i, j + 1, k), index(i + 1, j + 1, k),
                                index(i, j, k + 1), index(i + 1, j, k + 1),
                                index(i, j + 1, k + 1), index(i + 1, j + 1, k + 1)};
            cell.material_id = material_id;
            cells.push_back(cell);
          }
    tria.create_triangulation(vertices, cells, SubCellData());

    const double tol = 1e-8 * b;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const Point<3> c = cell->face(f)->center();
            const double   r = std::hypot(c[0], c[1]);
            types::boundary_id id;
            if (std::abs(c[2]) < tol)
              id = 4;
            else if (std::abs(c[2] - L) < tol)
              id = 5;
            else if (std::abs(c[0]) < tol)
              id = 2;
            else if (std::abs(c[1]) < tol)
              id = 3;
            else
              id = (r < 0.5 * (a + b)) ? 0 : 1;
            cell->face(f)->set_boundary_id(id);
          }
  }

  void
  MeshGenerator::create(Triangulation<3> &tria) const
  {
    if (type == "quarter cylinder")
      quarter_cylinder(tria, inner_radius, outer_radius, length, n_radial, n_circumferential,
                       n_axial, material_id);
    else if (type == "block")
      {
        GridGenerator::subdivided_hyper_rectangle(tria, {nx, ny, nz}, Point<3>(),
                                                  Point<3>(lx, ly, lz), true);
        for (const auto &cell : tria.active_cell_iterators())
          cell->set_material_id(material_id);
      }
    else if (type == "EVAR model")
      geometry->create_triangulation(tria);
    else if (type == "cook membrane")
      {
        GridGenerator::subdivided_hyper_rectangle(tria, {nx, ny, nz}, Point<3>(),
                                                  Point<3>(1., 1., lz), true);
        GridTools::transform(
          [](const Point<3> &p) {
            const double xi = p[0], eta = p[1];
            return Point<3>(48. * xi, 44. * eta * (1. - xi) + xi * (44. + 16. * eta), p[2]);
          },
          tria);
        for (const auto &cell : tria.active_cell_iterators())
          cell->set_material_id(material_id);
      }
    else
      fill_triangulation(*gmsh_mesh, tria);
    if (global_refinements > 0)
      tria.refine_global(global_refinements);
  }
} // namespace evar
