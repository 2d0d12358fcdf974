#include <deal.II/base/mpi.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

#include <modules/geometry/gmsh_import.h>
#include <modules/geometry/mesh_generator.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace evar
{
  namespace
  {
    /** Memory of this machine in bytes: MemTotal of /proc/meminfo, else
     * sysconf. */
    double
    machine_memory_bytes(std::string &source)
    {
      std::ifstream meminfo("/proc/meminfo");
      std::string   key;
      double        kb = 0.;
      while (meminfo >> key)
        if (key == "MemTotal:" && (meminfo >> kb))
          {
            source = "MemTotal in /proc/meminfo";
            return 1024. * kb;
          }
        else
          meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      source = "sysconf";
      return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
    }

    /**
     * The MPI ranks of MPI_COMM_WORLD on this machine (Open MPI's
     * OMPI_COMM_WORLD_LOCAL_SIZE, else all) and in all; no communication.
     */
    std::pair<unsigned int, unsigned int>
    ranks_here_and_all()
    {
      int initialized = 0, all = 1;
      MPI_Initialized(&initialized);
      if (initialized)
        MPI_Comm_size(MPI_COMM_WORLD, &all);
      int here = all;
      if (const char *local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE"))
        here = std::max(1, std::min(all, std::atoi(local)));
      return {static_cast<unsigned int>(here), static_cast<unsigned int>(all)};
    }

    std::string
    gigabytes(const double bytes)
    {
      std::ostringstream s;
      s << std::setprecision(3) << bytes / 1e9 << " GB";
      return s.str();
    }

    /** Number of axial elements of a length at a target element size. */
    double
    n_along(const double length, const double size)
    {
      return std::max(1., std::ceil(length / size));
    }
  } // namespace

  void
  MeshGenerator::check_memory(ParameterHandler  &prm,
                              const double       coarse_cells,
                              const std::string &origin) const
  {
    // Lower bounds, so that only a mesh that cannot fit is refused: per active
    // cell about 2 kB at degree 1 (matrix rows of the 3 dofs of a node with
    // 81 entries of 12 B, quadrature-point state, the cell), times the dofs'
    // growth p^3; per coarse cell 0.5 kB on every rank (p::d keeps the
    // coarse mesh everywhere).
    unsigned int degree =
      1; // a parameter of the Simulation, not of every user of MeshGenerator
    try
      {
        degree = prm.get_integer("Finite element degree");
      }
    catch (...)
      {}
    const double cells     = coarse_cells * std::pow(8., global_refinements);
    const auto [here, all] = ranks_here_and_all();
    const double bytes_per_rank =
      512. * coarse_cells + 2048. * std::pow(degree, 3) * cells / all;
    const double       bytes_here = here * bytes_per_rank;
    std::string        source;
    const double       available = machine_memory_bytes(source);
    std::ostringstream n;
    n << std::setprecision(3) << cells;
    AssertThrow(
      bytes_here <= available,
      ExcMessage(
        "Mesh: " + origin + " give about " + n.str() + " cells" +
        (global_refinements > 0 ? " after 'Global refinements' = " +
                                    std::to_string(global_refinements) :
                                  std::string()) +
        ", which need at least " + gigabytes(bytes_here) +
        " of memory on this machine (" + std::to_string(here) + " of " +
        std::to_string(all) +
        " MPI ranks here; estimate: 2 kB per cell and degree^3, 0.5 kB per coarse cell and "
        "rank), more than its " +
        gigabytes(available) + " (" + source +
        "). Refused before building the mesh: use fewer or larger elements."));
  }

  double
  MeshGenerator::model_coarse_cells(ParameterHandler &prm, std::string &origin)
  {
    double cells = 0.;
    prm.enter_subsection("Geometry");
    const std::string vessel = prm.get("Vessel source");
    const bool        sg     = prm.get_bool("Stent-graft");
    prm.leave_subsection();
    if (vessel == "synthetic")
      {
        prm.enter_subsection("Synthetic AAA");
        double length = 0.;
        for (const auto *e : {"Inlet length",
                              "Proximal landing zone length",
                              "Sac length",
                              "Distal landing zone length",
                              "Outlet length"})
          length += prm.get_double(e);
        cells +=
          n_along(length, prm.get_double("Axial element size")) *
          prm.get_integer("Circumferential elements") *
          (prm.get_integer("Wall layers") + prm.get_integer("ILT layers"));
        prm.leave_subsection();
        origin =
          "Synthetic AAA 'Axial element size', 'Circumferential elements', 'Wall layers', 'ILT layers'";
      }
    else if (vessel == "tube")
      {
        prm.enter_subsection("Tube vessel");
        cells += n_along(prm.get_double("Length"),
                         prm.get_double("Axial element size")) *
                 prm.get_integer("Circumferential elements") *
                 prm.get_integer("Wall layers");
        prm.leave_subsection();
        origin =
          "Tube vessel 'Length', 'Axial element size', 'Circumferential elements', 'Wall layers'";
      }
    if (sg)
      {
        prm.enter_subsection("Stent-graft");
        const double wire = prm.get_integer("Wire cross-section elements");
        cells += n_along(prm.get_double("Length"),
                         prm.get_double("Graft axial element size")) *
                   prm.get_integer("Graft circumferential elements") +
                 double(prm.get_integer("Number of limbs")) *
                   prm.get_integer("Periods per limb") *
                   prm.get_integer("Wire segments per period") * wire * wire;
        prm.leave_subsection();
        origin +=
          std::string(origin.empty() ? "" : " and ") +
          "Stent-graft 'Length', 'Graft axial element size', 'Graft circumferential elements', "
          "'Number of limbs', 'Periods per limb', 'Wire segments per period', 'Wire cross-section "
          "elements'";
      }
    return cells;
  }

  void
  MeshGenerator::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    prm.declare_entry(
      "Type",
      "quarter cylinder",
      Patterns::Selection(
        "quarter cylinder|block|cook membrane|gmsh|EVAR model"),
      "Which mesh to build: 'quarter cylinder' (ids 0 inner, 1 outer, 2 x=0, "
      "3 y=0, 4 z=0, 5 z=length), 'block' (ids 0..5 on x=0,x=lx,y=0,y=ly,z=0,z=lz), "
      "'cook membrane' (Cook's tapered panel, corners (0,0), (48,44), (48,60), "
      "(0,44) mm, thickness lz, 'Block cells' nx x ny x nz; ids 0 clamped edge "
      "x=0, 1 loaded edge x=48, 2/3 lower/upper edge, 4/5 z faces) "
      "'gmsh' (read 'File name') or 'EVAR model' (synthetic AAA and stent-graft, "
      "subsections Geometry, Synthetic AAA, Gmsh vessel, Stent-graft).");
    prm.declare_entry("Inner radius",
                      "1.0",
                      Patterns::Double(0.),
                      "Quarter cylinder inner radius. Units: mm. Range: > 0.");
    prm.declare_entry(
      "Outer radius",
      "2.0",
      Patterns::Double(0.),
      "Quarter cylinder outer radius. Units: mm. Range: > inner radius.");
    prm.declare_entry(
      "Length",
      "1.0",
      Patterns::Double(0.),
      "Quarter cylinder length along z. Units: mm. Range: > 0.");
    prm.declare_entry("Radial cells",
                      "4",
                      Patterns::Integer(1),
                      "Quarter cylinder cells through the wall. Range: >= 1.");
    prm.declare_entry(
      "Circumferential cells",
      "8",
      Patterns::Integer(1),
      "Quarter cylinder cells over the quarter circumference. Range: >= 1.");
    prm.declare_entry("Axial cells",
                      "1",
                      Patterns::Integer(1),
                      "Quarter cylinder cells along z. Range: >= 1.");
    prm.declare_entry("Block size",
                      "1, 1, 1",
                      Patterns::List(Patterns::Double(0.), 3, 3),
                      "Block edge lengths lx, ly, lz. Units: mm. Range: > 0.");
    prm.declare_entry("Block cells",
                      "2, 2, 2",
                      Patterns::List(Patterns::Integer(1), 3, 3),
                      "Block subdivisions nx, ny, nz. Range: >= 1.");
    prm.declare_entry(
      "File name",
      "",
      Patterns::Anything(),
      "Gmsh .msh file (Type = gmsh); relative to the current directory.");
    prm.declare_entry(
      "Material id",
      "0",
      Patterns::Integer(0, 254),
      "Body (material) id of every cell of a generated mesh. Range: 0..254.");
    prm.declare_entry("Global refinements",
                      "0",
                      Patterns::Integer(0, 8),
                      "Uniform refinements of the coarse mesh. Range: 0..8.");
    prm.leave_subsection();
    ModelGeometryBuilder::declare_parameters(prm);
  }

  void
  MeshGenerator::parse_parameters(ParameterHandler  &prm,
                                  const std::string &input_directory)
  {
    prm.enter_subsection("Mesh");
    type              = prm.get("Type");
    inner_radius      = prm.get_double("Inner radius");
    outer_radius      = prm.get_double("Outer radius");
    length            = prm.get_double("Length");
    n_radial          = prm.get_integer("Radial cells");
    n_circumferential = prm.get_integer("Circumferential cells");
    n_axial           = prm.get_integer("Axial cells");
    const auto size   = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Block size")));
    const auto cells = Utilities::string_to_int(
      Utilities::split_string_list(prm.get("Block cells")));
    lx = size[0], ly = size[1], lz = size[2];
    nx = cells[0], ny = cells[1], nz = cells[2];
    file_name          = prm.get("File name");
    material_id        = prm.get_integer("Material id");
    global_refinements = prm.get_integer("Global refinements");
    prm.leave_subsection();
    // Lengths beyond 100 m are a unit error (mm) and overflow the geometry;
    // zero ones give no cells.
    const auto check_length = [](const double value, const std::string &name) {
      AssertThrow(
        value > 0. && value <= 1e5,
        ExcMessage(
          "Mesh: '" + name + "' = " + std::to_string(value) +
          " mm must be positive and at most 1e5 mm (100 m; lengths are in mm)."));
    };
    if (type == "quarter cylinder")
      for (const auto &[value, name] :
           {std::make_pair(inner_radius, "Inner radius"),
            std::make_pair(outer_radius, "Outer radius"),
            std::make_pair(length, "Length")})
        check_length(value, name);
    if (type == "block" || type == "cook membrane")
      for (unsigned int d = 0; d < 3; ++d)
        if (type == "block" || d == 2)
          check_length(size[d], "Block size");
    if (type == "quarter cylinder")
      AssertThrow(
        inner_radius >= 1e-3 * outer_radius,
        ExcMessage(
          "Mesh: 'Inner radius' (" + std::to_string(inner_radius) +
          " mm) must be at least 1e-3 'Outer radius' (" +
          std::to_string(outer_radius) +
          " mm): a thinner hole degenerates the inner surface (id 0)."));
    if (type == "quarter cylinder")
      AssertThrow(outer_radius > inner_radius && inner_radius > 0.,
                  ExcMessage("Mesh: 'Outer radius' (" +
                             std::to_string(outer_radius) +
                             " mm) must exceed 'Inner radius' (" +
                             std::to_string(inner_radius) +
                             " mm), and both be positive."));
    if (type == "quarter cylinder")
      check_memory(
        prm,
        double(n_radial) * n_circumferential * n_axial,
        "the parameters 'Radial cells', 'Circumferential cells', 'Axial cells'");
    if (type == "block" || type == "cook membrane")
      check_memory(prm, double(nx) * ny * nz, "the parameter 'Block cells'");
    if (type == "EVAR model")
      {
        ModelGeometryBuilder builder;
        builder.parse_parameters(prm, input_directory);
        std::string  origin;
        const double cells = model_coarse_cells(prm, origin);
        if (cells > 0.)
          check_memory(prm, cells, "the parameters " + origin);
        geometry = std::make_shared<const ModelGeometry>(builder.build());
      }
    if (type == "gmsh")
      {
        AssertThrow(!file_name.empty(),
                    ExcMessage("Mesh: Type = gmsh needs 'File name'."));
        // The one Gmsh path (modules/geometry/gmsh_import.h); tags kept as ids.
        gmsh_mesh = std::make_shared<const CoarseMesh>(read_gmsh_mesh(
          file_name, nullptr, nullptr, "Mesh", "Mesh/File name"));
        check_memory(prm,
                     gmsh_mesh->cells.size(),
                     "the cells of '" + file_name + "'");
      }
  }

  void
  MeshGenerator::quarter_cylinder(Triangulation<3>        &tria,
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
            cell.vertices    = {index(i, j, k),
                                index(i + 1, j, k),
                                index(i, j + 1, k),
                                index(i + 1, j + 1, k),
                                index(i, j, k + 1),
                                index(i + 1, j, k + 1),
                                index(i, j + 1, k + 1),
                                index(i + 1, j + 1, k + 1)};
            cell.material_id = material_id;
            cells.push_back(cell);
          }
    tria.create_triangulation(vertices, cells, SubCellData());

    const double tol = 1e-8 * b;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          {
            const Point<3>     c = cell->face(f)->center();
            const double       r = std::hypot(c[0], c[1]);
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
      quarter_cylinder(tria,
                       inner_radius,
                       outer_radius,
                       length,
                       n_radial,
                       n_circumferential,
                       n_axial,
                       material_id);
    else if (type == "block")
      {
        GridGenerator::subdivided_hyper_rectangle(
          tria, {nx, ny, nz}, Point<3>(), Point<3>(lx, ly, lz), true);
        for (const auto &cell : tria.active_cell_iterators())
          cell->set_material_id(material_id);
      }
    else if (type == "EVAR model")
      geometry->create_triangulation(tria);
    else if (type == "cook membrane")
      {
        GridGenerator::subdivided_hyper_rectangle(
          tria, {nx, ny, nz}, Point<3>(), Point<3>(1., 1., lz), true);
        GridTools::transform(
          [](const Point<3> &p) {
            const double xi = p[0], eta = p[1];
            return Point<3>(48. * xi,
                            44. * eta * (1. - xi) + xi * (44. + 16. * eta),
                            p[2]);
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
