#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_in.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/gmsh_import.h>
#include <modules/geometry/hounsfield_field.h>

#include <fstream>
#include <sstream>

namespace evar
{
  namespace
  {
    std::string
    resolve(const std::string &file, const std::string &base)
    {
      if (file.empty() || file[0] == '/' || base.empty())
        return file;
      return base + "/" + file;
    }

    void
    require_file(const std::string &file, const std::string &parameter,
                 const std::string &context = "Gmsh vessel")
    {
      std::ifstream in(file);
      AssertThrow(!file.empty() && in,
                  ExcMessage(context + ": the file '" + file + "' named by parameter '" + parameter +
                             "' does not exist or cannot be read. Check the path."));
    }

    /**
     * Number of nodes in an ASCII .msh file (format 2: the line after
     * $Nodes; format 4: the second number of that line), or -1 if it cannot
     * be read (a binary file).
     */
    long
    nodes_in_msh_file(const std::string &file)
    {
      std::ifstream in(file);
      std::string   line;
      int           file_type = 1;
      double        version   = 0.;
      while (std::getline(in, line))
        {
          if (line.rfind("$MeshFormat", 0) == 0)
            in >> version >> file_type;
          else if (line.rfind("$Nodes", 0) == 0)
            {
              if (file_type != 0)
                return -1;
              long first = -1, second = -1;
              in >> first;
              if (version < 4.)
                return in ? first : -1;
              in >> second;
              return in ? second : -1;
            }
        }
      return -1;
    }

    /**
     * The boundary faces of @p mesh with id 0, i.e. in no physical surface of
     * the .msh file (Gmsh tags start at 1): a message naming how many, where
     * the first is, and, if the file has nodes that no cell uses, that cause
     * (deal.II drops such nodes and the surface elements on them, so a
     * physical surface meshed apart from the volume labels nothing). Empty
     * if there are none.
     */
    std::string
    unlabelled_faces(const CoarseMesh &mesh, const std::string &file, const std::string &context)
    {
      unsigned int n_unlabelled = 0;
      Point<3>     first;
      for (const auto &face : mesh.boundary_faces)
        if (face.boundary_id == 0)
          {
            if (n_unlabelled++ == 0)
              for (const auto v : face.vertices)
                first += 0.25 * mesh.vertices[v];
          }
      if (n_unlabelled == 0)
        return "";
      std::ostringstream m;
      m << context << " '" << file << "': " << n_unlabelled << " of " << mesh.boundary_faces.size()
        << " boundary faces belong to no physical surface (id 0), the first with its centre at (" << first[0]
        << ", " << first[1] << ", " << first[2] << ") mm. ";
      const long in_file = nodes_in_msh_file(file);
      if (in_file > static_cast<long>(mesh.vertices.size()))
        m << in_file - static_cast<long>(mesh.vertices.size()) << " of the file's " << in_file
          << " nodes belong to no cell: surface elements on nodes of their own, not on the "
             "hexahedra's faces (mesh the surfaces with the volume, or 'Coherence Mesh;' in Gmsh), so "
             "their physical surfaces label no face. ";
      m << "Every boundary face needs a physical surface (Gmsh: Physical Surface).";
      return m.str();
    }
  } // namespace

  CoarseMesh
  read_gmsh_mesh(const std::string &                               mesh_file,
                 const std::map<unsigned int, types::material_id> *body_map,
                 const std::map<unsigned int, types::boundary_id> *boundary_map,
                 const std::string &                               context,
                 const std::string &                               parameter)
  {
    require_file(mesh_file, parameter, context);
    Triangulation<3> serial;
    {
      GridIn<3> grid_in;
      grid_in.attach_triangulation(serial);
      std::ifstream in(mesh_file);
      grid_in.read_msh(in);
    }
    CoarseMesh mesh = coarse_mesh_from_triangulation(serial);
    if (body_map != nullptr)
      for (auto &cell : mesh.cells)
        {
          const auto it = body_map->find(cell.material_id);
          AssertThrow(it != body_map->end(),
                      ExcMessage(context + " '" + mesh_file + "': physical volume " +
                                 std::to_string(cell.material_id) +
                                 " is not in the parameter 'Body map'."));
          cell.material_id = it->second;
        }
    // Every mesh path: a face without a physical surface would get id 0 and
    // silently no load, support or coupling.
    const std::string unlabelled = unlabelled_faces(mesh, mesh_file, context);
    AssertThrow(unlabelled.empty(), ExcMessage(unlabelled));
    if (boundary_map != nullptr)
      for (auto &face : mesh.boundary_faces)
        {
          const auto it = boundary_map->find(face.boundary_id);
          AssertThrow(it != boundary_map->end(),
                      ExcMessage(context + " '" + mesh_file + "': physical surface " +
                                 std::to_string(face.boundary_id) +
                                 " is not in the parameter 'Boundary map'."));
          face.boundary_id = it->second;
        }
    return mesh;
  }

  void
  GmshImport::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Gmsh vessel");
    {
      prm.declare_entry("Mesh file", "", Patterns::FileName(),
                        "Gmsh .msh file (format 2 or 4) of the vessel, hexahedral, units mm.");
      prm.declare_entry("Centreline file", "", Patterns::FileName(),
                        "Vessel centreline CSV, lines x,y,z (mm), proximal first.");
      prm.declare_entry("Hounsfield file", "", Patterns::FileName(),
                        "Hounsfield field CSV, lines x,y,z,hu (mm, HU), nearest-sample "
                        "interpolation. Empty: constant 'Background Hounsfield value'.");
      prm.declare_entry("Background Hounsfield value", "40", Patterns::Double(),
                        "Hounsfield value used when no field file is given. Units: HU.");
      prm.declare_entry("Proximal landing zone", "",
                        Patterns::List(Patterns::Double(0.), 0, 2),
                        "Arc-length range 'begin, end' (mm, along the centreline from its "
                        "first point) of the proximal landing zone; its begin is the proximal "
                        "landing position of the SG (start of C_T). Empty: unknown.");
      prm.declare_entry("Distal landing zone", "", Patterns::List(Patterns::Double(0.), 0, 2),
                        "Arc-length range 'begin, end' (mm) of the distal landing zone. Empty: "
                        "unknown.");
      prm.declare_entry("Body map", "1:wall, 2:ilt",
                        Patterns::Map(Patterns::Integer(0), Patterns::Selection("wall|ilt")),
                        "Gmsh physical volume tag : evar body name.");
      prm.declare_entry("Boundary map", "11:lumen, 12:abluminal, 13:inlet, 14:outlet",
                        Patterns::Map(Patterns::Integer(0),
                                      Patterns::Selection("lumen|abluminal|inlet|outlet")),
                        "Gmsh physical surface tag : evar boundary name.");
    }
    prm.leave_subsection();
  }

  void
  GmshImport::parse_parameters(ParameterHandler &prm, const std::string &base)
  {
    prm.enter_subsection("Gmsh vessel");
    {
      mesh_file             = resolve(prm.get("Mesh file"), base);
      centreline_file       = resolve(prm.get("Centreline file"), base);
      hounsfield_file       = resolve(prm.get("Hounsfield file"), base);
      background_hounsfield = prm.get_double("Background Hounsfield value");
      for (const auto &[name, range] :
           {std::make_pair(std::string("Proximal landing zone"), &regions.proximal_landing),
            std::make_pair(std::string("Distal landing zone"), &regions.distal_landing)})
        {
          const auto v = Utilities::string_to_double(Utilities::split_string_list(prm.get(name)));
          AssertThrow(v.empty() || (v.size() == 2 && v[0] <= v[1]),
                      ExcMessage("Gmsh vessel: parameter '" + name +
                                 "' must be empty or 'begin, end' with begin <= end."));
          if (v.size() == 2)
            *range = {v[0], v[1]};
        }
      body_map.clear();
      boundary_map.clear();
      for (const auto &[tag, name] :
           Patterns::Tools::Convert<std::map<unsigned int, std::string>>::to_value(prm.get("Body map")))
        body_map[tag] = body_id_from_name(name);
      for (const auto &[tag, name] : Patterns::Tools::Convert<std::map<unsigned int, std::string>>::to_value(
             prm.get("Boundary map")))
        boundary_map[tag] = boundary_id_from_name(name);
    }
    prm.leave_subsection();
  }

  VesselGeometry
  GmshImport::build() const
  {
    VesselGeometry geo;
    geo.mesh = read_gmsh_mesh(mesh_file, &body_map, &boundary_map, "Gmsh vessel", "Mesh file");
    require_file(centreline_file, "Centreline file");
    if (!hounsfield_file.empty())
      require_file(hounsfield_file, "Hounsfield file");
    geo.centreline = Centreline::read_csv(centreline_file);
    geo.regions    = regions;
    for (const auto *r : {&regions.proximal_landing, &regions.distal_landing})
      AssertThrow(!r->valid() || r->end <= geo.centreline.length() + 1e-9,
                  ExcMessage("Gmsh vessel: a landing zone ends at " + std::to_string(r->end) +
                             " mm, beyond the centreline's length of " +
                             std::to_string(geo.centreline.length()) + " mm ('" +
                             centreline_file + "')."));
    if (hounsfield_file.empty())
      geo.hounsfield = std::make_shared<Functions::ConstantFunction<3>>(background_hounsfield);
    else
      geo.hounsfield = std::make_shared<CsvHounsfieldField>(hounsfield_file);
    return geo;
  }
} // namespace evar
