// Gmsh import: tests/data/tube.geo meshed by Debian's gmsh, physical groups
// mapped to evar ids by the parameter maps; centreline and Hounsfield CSV;
// the mesh type "gmsh" of MeshGenerator through the same reader.
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>
#include <modules/core/geometry_ids.h>
#include <modules/geometry/gmsh_import.h>
#include <modules/geometry/hounsfield_field.h>
#include <modules/geometry/mesh_generator.h>
#include <modules/geometry/mesh_statistics.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace evar;

namespace
{
  const std::string data = std::string(EVAR_SOURCE_DIR) + "/tests/data/";

  /** deal.II wraps exception text; collapse whitespace so phrases can be
   * searched. */
  std::string
  flat(const std::string &s)
  {
    std::string out;
    for (const char c : s)
      if (!std::isspace(static_cast<unsigned char>(c)))
        out += c;
      else if (!out.empty() && out.back() != ' ')
        out += ' ';
    return out;
  }

  std::string
  mesh_tube(const std::string &format = "msh2")
  {
    const std::string msh = "gmsh_import_tube_" + format + ".msh";
    const std::string cmd = "gmsh -3 -format " + format + " " + data +
                            "tube.geo -o " + msh +
                            " > gmsh_import_tube.log 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0)
      << "gmsh failed: see gmsh_import_tube.log";
    return msh;
  }

  GmshImport
  importer(const std::string &msh,
           const std::string &boundary_map =
             "11:lumen, 12:abluminal, 13:inlet, 14:outlet")
  {
    ParameterHandler prm;
    GmshImport::declare_parameters(prm);
    prm.enter_subsection("Gmsh vessel");
    prm.set("Mesh file", msh);
    prm.set("Centreline file", data + "tube_centreline.csv");
    prm.set("Hounsfield file", data + "tube_hounsfield.csv");
    prm.set("Body map", "1:wall, 2:ilt");
    prm.set("Boundary map", boundary_map);
    prm.set("Proximal landing zone", "2, 12");
    prm.leave_subsection();
    GmshImport g;
    g.parse_parameters(prm);
    return g;
  }
} // namespace

TEST(GmshImport, MapsAllIds)
{
  const VesselGeometry geo = importer(mesh_tube()).build();
  Triangulation<3>     tria;
  fill_triangulation(geo.mesh, tria);
  // Per annulus 4 quarters x 4 x 2 quads, 10 layers: 320 hexes.
  EXPECT_EQ(tria.n_active_cells(), 640u);
  std::map<types::material_id, unsigned int>                 cells;
  std::map<types::material_id, std::set<types::boundary_id>> ids;
  for (const auto &cell : tria.active_cell_iterators())
    {
      ++cells[cell->material_id()];
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          ids[cell->material_id()].insert(cell->face(f)->boundary_id());
    }
  EXPECT_EQ(cells[BodyIds::wall], 320u);
  EXPECT_EQ(cells[BodyIds::ilt], 320u);
  using namespace BoundaryIds;
  EXPECT_EQ(ids[BodyIds::wall],
            (std::set<types::boundary_id>{abluminal, inlet, outlet}));
  EXPECT_EQ(ids[BodyIds::ilt],
            (std::set<types::boundary_id>{lumen, inlet, outlet}));

  // Centreline and Hounsfield samples.
  EXPECT_EQ(geo.centreline.size(), 4u);
  EXPECT_DOUBLE_EQ(geo.centreline.length(), 30.);
  // Nearest sample: (0,11,5) holds 900 HU, the others 40 HU.
  EXPECT_DOUBLE_EQ(geo.hounsfield->value(Point<3>(0., 10.5, 6.)), 900.);
  EXPECT_DOUBLE_EQ(geo.hounsfield->value(Point<3>(-10.5, 0., 24.)), 40.);

  // Measurements work on an imported vessel: wall 1.5 mm thick (nodes on
  // circles; the facets of 16 segments sag 0.02 mm at r = 11): 0.05 mm.
  MeshMeasurementInput in;
  in.vessel_centreline     = &geo.centreline;
  in.section_search_radius = 20.;
  in.regions               = geo.regions;
  const auto stats         = measure_mesh(tria, in);
  // Lumen nodes on the 20 mm circle of the .geo: round-off only.
  EXPECT_NEAR(stats.get("lumen_diameter_neck_mm"), 20., 1e-9);
  EXPECT_NEAR(stats.get("wall_thickness_mm"), 1.5, 0.05);
  EXPECT_NEAR(stats.get("outer_diameter_max_mm"), 25., 1e-9);
  EXPECT_EQ(stats.get("dofs_wall"), 3. * 16 * 3 * 11);
}

TEST(GmshImport, ReadsFormat4Too)
{
  // The same tube written as MSH 4.1 gives the same ids and cell counts.
  const VesselGeometry geo = importer(mesh_tube("msh4")).build();
  std::map<types::material_id, unsigned int> cells;
  std::set<types::boundary_id>               ids;
  for (const auto &c : geo.mesh.cells)
    ++cells[c.material_id];
  for (const auto &f : geo.mesh.boundary_faces)
    ids.insert(f.boundary_id);
  EXPECT_EQ(cells[BodyIds::wall], 320u);
  EXPECT_EQ(cells[BodyIds::ilt], 320u);
  using namespace BoundaryIds;
  EXPECT_EQ(ids,
            (std::set<types::boundary_id>{lumen, abluminal, inlet, outlet}));
}

TEST(GmshImport, UnmappedTagIsNamed)
{
  try
    {
      importer(mesh_tube(), "11:lumen, 12:abluminal, 13:inlet").build();
      FAIL() << "unmapped physical surface accepted";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(flat(e.what()).find("physical surface 14"), std::string::npos)
        << e.what();
    }
}

TEST(GmshImport, MissingFilesAreNamed)
{
  try
    {
      importer("no_such_mesh.msh").build();
      FAIL() << "missing mesh accepted";
    }
  catch (const std::exception &e)
    {
      const std::string m = flat(e.what());
      EXPECT_NE(m.find("no_such_mesh.msh"), std::string::npos) << m;
      EXPECT_NE(m.find("'Mesh file'"), std::string::npos) << m;
    }
  try
    {
      CsvHounsfieldField f("no_such_field.csv");
      FAIL() << "missing field accepted";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(flat(e.what()).find("no_such_field.csv"), std::string::npos);
    }
}

TEST(GmshImport, MeshTypeGmshReadsTheSameFileKeepingTheTags)
{
  // Mesh/Type = gmsh goes through read_gmsh_mesh() as the vessel import
  // does: same cells, the physical tags kept as body and boundary ids.
  const std::string msh = mesh_tube();
  ParameterHandler  prm;
  MeshGenerator::declare_parameters(prm);
  prm.enter_subsection("Mesh");
  prm.set("Type", "gmsh");
  prm.set("File name", msh);
  prm.leave_subsection();
  MeshGenerator generator;
  generator.parse_parameters(prm);
  Triangulation<3> tria;
  generator.create(tria);
  std::map<types::material_id, unsigned int> cells;
  std::set<types::boundary_id>               ids;
  for (const auto &cell : tria.active_cell_iterators())
    {
      ++cells[cell->material_id()];
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          ids.insert(cell->face(f)->boundary_id());
    }
  EXPECT_EQ(cells[1], 320u);
  EXPECT_EQ(cells[2], 320u);
  EXPECT_EQ(ids, (std::set<types::boundary_id>{11, 12, 13, 14}));
  // A missing file names the file and the parameter.
  prm.enter_subsection("Mesh");
  prm.set("File name", "no_such_mesh.msh");
  prm.leave_subsection();
  try
    {
      generator.parse_parameters(prm);
      FAIL() << "missing mesh accepted";
    }
  catch (const std::exception &e)
    {
      const std::string m = flat(e.what());
      EXPECT_NE(m.find("no_such_mesh.msh"), std::string::npos) << m;
      EXPECT_NE(m.find("'Mesh/File name'"), std::string::npos) << m;
    }
}

namespace
{
  /**
   * The format-2 tube mesh rewritten: the quads of physical surface
   * @p surface either dropped (@p orphan false: their faces have no physical
   * surface) or moved onto nodes of their own, copies of theirs (@p orphan
   * true: a surface meshed apart from the volume, whose quads are on nodes
   * no hexahedron uses). Returns the new file's name and sets @p n_quads.
   */
  std::string
  rewritten_tube(const int surface, const bool orphan, unsigned int &n_quads)
  {
    std::ifstream            in(mesh_tube());
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);)
      lines.push_back(l);
    const auto find = [&](const std::string &key) {
      return static_cast<std::size_t>(
        std::find(lines.begin(), lines.end(), key) - lines.begin());
    };
    const std::size_t nodes = find("$Nodes"), end_nodes = find("$EndNodes");
    const std::size_t elements     = find("$Elements"),
                      end_elements = find("$EndElements");
    EXPECT_LT(end_elements, lines.size());
    long                        max_node = 0;
    std::map<long, std::string> coordinates;
    for (std::size_t i = nodes + 2; i < end_nodes; ++i)
      {
        std::istringstream s(lines[i]);
        long               tag;
        s >> tag;
        max_node         = std::max(max_node, tag);
        coordinates[tag] = lines[i].substr(lines[i].find(' '));
      }
    std::vector<std::string> new_nodes, kept;
    n_quads = 0;
    for (std::size_t i = elements + 2; i < end_elements; ++i)
      {
        std::istringstream s(lines[i]);
        long               number, type, n_tags;
        s >> number >> type >> n_tags;
        std::vector<long> tags(n_tags);
        for (auto &t : tags)
          s >> t;
        if (type != 3 || tags[0] != surface)
          {
            kept.push_back(lines[i]);
            continue;
          }
        ++n_quads;
        if (!orphan)
          continue;
        std::ostringstream e;
        e << number << ' ' << type << ' ' << n_tags;
        for (const auto t : tags)
          e << ' ' << t;
        for (long v; s >> v;)
          {
            new_nodes.push_back(std::to_string(++max_node) + coordinates.at(v));
            e << ' ' << max_node;
          }
        kept.push_back(e.str());
      }
    std::vector<std::string> out(lines.begin(), lines.begin() + nodes + 1);
    out.push_back(std::to_string(end_nodes - nodes - 2 + new_nodes.size()));
    out.insert(out.end(), lines.begin() + nodes + 2, lines.begin() + end_nodes);
    out.insert(out.end(), new_nodes.begin(), new_nodes.end());
    out.insert(out.end(),
               lines.begin() + end_nodes,
               lines.begin() + elements + 1);
    out.push_back(std::to_string(kept.size()));
    out.insert(out.end(), kept.begin(), kept.end());
    out.insert(out.end(), lines.begin() + end_elements, lines.end());
    const std::string name = std::string("gmsh_import_tube_") +
                             (orphan ? "orphan" : "unlabelled") + ".msh";
    std::ofstream o(name);
    for (const auto &l : out)
      o << l << '\n';
    return name;
  }

  /** The message with which Mesh/Type = gmsh refuses @p msh (empty if accepted). */
  std::string
  mesh_type_gmsh_refuses(const std::string &msh)
  {
    ParameterHandler prm;
    MeshGenerator::declare_parameters(prm);
    prm.enter_subsection("Mesh");
    prm.set("Type", "gmsh");
    prm.set("File name", msh);
    prm.leave_subsection();
    try
      {
        MeshGenerator generator;
        generator.parse_parameters(prm);
      }
    catch (const std::exception &e)
      {
        return flat(e.what());
      }
    return "";
  }
} // namespace

TEST(GmshImport, BoundaryFacesWithoutPhysicalSurfaceAreRefused)
{
  // Issue 15: faces without a physical surface got id 0 and silently no
  // load or coupling. The abluminal quads (surface 12: 4 x 4 x 10 = 160)
  // dropped: Mesh/Type = gmsh and the vessel import refuse, with the count.
  unsigned int      n_quads = 0;
  const std::string msh     = rewritten_tube(12, false, n_quads);
  EXPECT_EQ(n_quads, 160u);
  const std::string m = mesh_type_gmsh_refuses(msh);
  EXPECT_NE(m.find("160 of"), std::string::npos) << m;
  EXPECT_NE(m.find("belong to no physical surface (id 0)"), std::string::npos)
    << m;
  EXPECT_NE(m.find(msh), std::string::npos) << m;
  EXPECT_EQ(m.find("belong to no cell"), std::string::npos)
    << m; // not the cause here
  try
    {
      importer(msh).build();
      FAIL() << "unlabelled faces accepted by the vessel import";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(flat(e.what()).find("160 of"), std::string::npos)
        << flat(e.what());
    }
}

TEST(GmshImport, SurfaceOnNodesNoCellUsesIsRefused)
{
  // The lumen quads (surface 11: 160) on nodes of their own: deal.II drops
  // those nodes and quads, so the lumen faces would have had id 0. The
  // message names both counts and the cause.
  unsigned int      n_quads = 0;
  const std::string msh     = rewritten_tube(11, true, n_quads);
  EXPECT_EQ(n_quads, 160u);
  const std::string m = mesh_type_gmsh_refuses(msh);
  EXPECT_NE(m.find("160 of"), std::string::npos) << m;
  EXPECT_NE(m.find("belong to no physical surface (id 0)"), std::string::npos)
    << m;
  EXPECT_NE(m.find("640 of the file's"), std::string::npos)
    << m; // 160 quads x 4 new nodes
  EXPECT_NE(m.find("belong to no cell"), std::string::npos) << m;
  // The unmodified file is accepted.
  EXPECT_EQ(mesh_type_gmsh_refuses(mesh_tube()), "");
}
