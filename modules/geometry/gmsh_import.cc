#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <deal.II/grid/grid_in.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/coarse_mesh.h>
#include <modules/geometry/gmsh_import.h>
#include <modules/geometry/hounsfield_field.h>
#include <modules/geometry/input_files.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_set>

namespace evar
{
  namespace
  {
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
    unlabelled_faces(const CoarseMesh  &mesh,
                     const std::string &file,
                     const std::string &context)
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
      m << context << " '" << file << "': " << n_unlabelled << " of "
        << mesh.boundary_faces.size()
        << " boundary faces belong to no physical surface (id 0), the first with its centre at ("
        << first[0] << ", " << first[1] << ", " << first[2] << ") mm. ";
      const long in_file = nodes_in_msh_file(file);
      if (in_file > static_cast<long>(mesh.vertices.size()))
        m << in_file - static_cast<long>(mesh.vertices.size())
          << " of the file's " << in_file
          << " nodes belong to no cell: surface elements on nodes of their own, not on the "
             "hexahedra's faces (mesh the surfaces with the volume, or 'Coherence Mesh;' in Gmsh), so "
             "their physical surfaces label no face. ";
      m << "Every boundary face needs a physical surface (Gmsh: Physical Surface).";
      return m.str();
    }

    /** The whitespace-separated integers of @p line; false if one does not read as an integer. */
    bool
    integers(const std::string &line, std::vector<long> &out)
    {
      out.clear();
      std::istringstream in(line);
      std::string        token;
      while (in >> token)
        {
          char      *end = nullptr;
          const long v   = std::strtol(token.c_str(), &end, 10);
          if (end != token.c_str() + token.size())
            return false;
          out.push_back(v);
        }
      return true;
    }

    /**
     * Throws at the first element of the ASCII Gmsh file (format 2 or 4)
     * that references a node the $Nodes section does not define (deal.II's
     * reader checks this for cells, not for faces, and then crashes). Any
     * other irregularity is left to the reader, which reports it.
     */
    void
    check_node_references(const std::string &file,
                          const std::string &context,
                          const std::string &parameter)
    {
      std::ifstream            in(file);
      std::string              line;
      unsigned int             line_no = 0;
      double                   version = 0.;
      std::unordered_set<long> nodes;
      std::vector<long>        v;
      const auto               next = [&]() {
        ++line_no;
        return static_cast<bool>(std::getline(in, line));
      };
      while (next())
        {
          const std::string section = Utilities::trim(line);
          if (section == "$MeshFormat")
            {
              if (!next())
                return;
              std::istringstream(line) >> version;
            }
          else if (section == "$Nodes")
            {
              if (!next() || !integers(line, v) || v.empty())
                return;
              if (version < 4.)
                for (long i = 0; i < v[0]; ++i)
                  {
                    if (!next())
                      return;
                    std::istringstream fields(line);
                    long               tag = 0;
                    std::string        x[3];
                    if (!(fields >> tag >> x[0] >> x[1] >> x[2]))
                      return;
                    for (const auto &c : x)
                      {
                        char        *end   = nullptr;
                        const double value = std::strtod(c.c_str(), &end);
                        AssertThrow(end == c.c_str() + c.size() &&
                                      std::isfinite(value),
                                    ExcMessage(context + " '" + file +
                                               "' (parameter '" + parameter +
                                               "'), line " +
                                               std::to_string(line_no) +
                                               ": node " + std::to_string(tag) +
                                               " has the coordinate '" + c +
                                               "', not a finite number."));
                      }
                    nodes.insert(tag);
                  }
              else
                for (long b = 0, n_blocks = v[0]; b < n_blocks; ++b)
                  {
                    if (!next() || !integers(line, v) || v.size() != 4)
                      return;
                    const long n = v[3];
                    for (long i = 0; i < n; ++i)
                      {
                        if (!next() || !integers(line, v) || v.size() != 1)
                          return;
                        nodes.insert(v[0]);
                      }
                    for (long i = 0; i < n; ++i)
                      if (!next())
                        return;
                  }
            }
          else if (section == "$Elements")
            {
              if (!next() || !integers(line, v) || v.empty())
                return;
              const auto check = [&](const std::size_t first_node) {
                for (std::size_t j = first_node; j < v.size(); ++j)
                  AssertThrow(nodes.count(v[j]) > 0,
                              ExcMessage(
                                context + " '" + file + "' (parameter '" +
                                parameter + "'), line " +
                                std::to_string(line_no) + ": element " +
                                std::to_string(v[0]) + " references node " +
                                std::to_string(v[j]) +
                                ", which the $Nodes section does not define."));
              };
              if (version < 4.)
                for (long i = 0, n = v[0]; i < n; ++i)
                  {
                    if (!next() || !integers(line, v))
                      return;
                    const std::string where =
                      context + " '" + file + "' (parameter '" + parameter +
                      "'), line " + std::to_string(line_no);
                    AssertThrow(
                      v.size() >= 3 && v[2] >= 0 &&
                        v.size() >= 3 + static_cast<std::size_t>(v[2]),
                      ExcMessage(
                        where +
                        ": an element line is 'number type n_tags tags... "
                        "nodes...' with n_tags >= 0 tags present."));
                    // The physical tag of a hex is its material id (0..254), of
                    // a face its boundary id.
                    AssertThrow(
                      v[2] == 0 || (v[3] >= 0 && (v[1] != 5 || v[3] <= 254)),
                      ExcMessage(
                        where + ": element " + std::to_string(v[0]) +
                        " has physical tag " + std::to_string(v[3]) +
                        "; physical tags are >= 0, those of volumes at most 254."));
                    check(3 + v[2]);
                  }
              else
                for (long b = 0, n_blocks = v[0]; b < n_blocks; ++b)
                  {
                    if (!next() || !integers(line, v) || v.size() != 4)
                      return;
                    for (long i = 0, n = v[3]; i < n; ++i)
                      {
                        if (!next() || !integers(line, v) || v.empty())
                          return;
                        check(1);
                      }
                  }
              return;
            }
        }
    }
  } // namespace

  CoarseMesh
  read_gmsh_mesh(const std::string                                &mesh_file,
                 const std::map<unsigned int, types::material_id> *body_map,
                 const std::map<unsigned int, types::boundary_id> *boundary_map,
                 const std::string                                &context,
                 const std::string                                &parameter)
  {
    require_input_file(mesh_file, parameter, context);
    check_node_references(mesh_file, context, parameter);
    Triangulation<3> serial;
    try
      {
        GridIn<3> grid_in;
        grid_in.attach_triangulation(serial);
        std::ifstream in(mesh_file);
        grid_in.read_msh(in);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        // deal.II's long explanation of an I/O error says nothing about this
        // file.
        std::string reason = Utilities::trim(info.str());
        if (reason.rfind("An input/output error", 0) == 0)
          reason =
            "it ends early or a number does not read as one (an input/output error of the reader)";
        AssertThrow(
          false,
          ExcMessage(
            context + " '" + mesh_file + "' (parameter '" + parameter +
            "') is not a valid Gmsh mesh: " + reason +
            " Write it with Gmsh as ASCII format 2.2 or 4.1 (hexahedra)."));
      }
    CoarseMesh mesh;
    try
      {
        mesh = coarse_mesh_from_triangulation(serial);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        AssertThrow(false,
                    ExcMessage(context + " '" + mesh_file + "' (parameter '" +
                               parameter +
                               "'): " + Utilities::trim(info.str())));
      }
    // Cells inverted or flattened beyond what the reader's reordering fixes.
    for (unsigned int c = 0; c < mesh.cells.size(); ++c)
      {
        std::array<Point<3>, 8> v;
        for (unsigned int i = 0; i < 8; ++i)
          v[i] = mesh.vertices[mesh.cells[c].vertices[i]];
        const double q = scaled_jacobian(v);
        if (!(q > 0.))
          {
            std::ostringstream msg;
            msg
              << context << " '" << mesh_file << "': cell " << c << " (of "
              << mesh.cells.size()
              << ", in the order of the file) is inverted, tangled or of zero volume (scaled Jacobian "
              << q << " <= 0); its first vertex is at (" << v[0]
              << ") mm. Fix the mesh in Gmsh.";
            AssertThrow(false, ExcMessage(msg.str()));
          }
      }
    if (body_map != nullptr)
      for (auto &cell : mesh.cells)
        {
          const auto it = body_map->find(cell.material_id);
          AssertThrow(it != body_map->end(),
                      ExcMessage(context + " '" + mesh_file +
                                 "': physical volume " +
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
                      ExcMessage(context + " '" + mesh_file +
                                 "': physical surface " +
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
      prm.declare_entry(
        "Mesh file",
        "",
        Patterns::FileName(),
        "Gmsh .msh file (format 2 or 4) of the vessel, hexahedral, units mm.");
      prm.declare_entry(
        "Centreline file",
        "",
        Patterns::FileName(),
        "Vessel centreline CSV, lines x,y,z (mm), proximal first.");
      prm.declare_entry(
        "Hounsfield file",
        "",
        Patterns::FileName(),
        "Hounsfield field CSV, lines x,y,z,hu (mm, HU), nearest-sample "
        "interpolation. Empty: constant 'Background Hounsfield value'.");
      prm.declare_entry(
        "Background Hounsfield value",
        "40",
        Patterns::Double(),
        "Hounsfield value used when no field file is given. Units: HU.");
      CentrelineRegions::declare_landing_zones(prm);
      prm.declare_entry("Body map",
                        "1:wall, 2:ilt",
                        Patterns::Map(Patterns::Integer(0),
                                      Patterns::Selection("wall|ilt")),
                        "Gmsh physical volume tag : evar body name.");
      prm.declare_entry("Boundary map",
                        "11:lumen, 12:abluminal, 13:inlet, 14:outlet",
                        Patterns::Map(Patterns::Integer(0),
                                      Patterns::Selection(
                                        "lumen|abluminal|inlet|outlet")),
                        "Gmsh physical surface tag : evar boundary name.");
    }
    prm.leave_subsection();
  }

  void
  GmshImport::parse_parameters(ParameterHandler &prm, const std::string &base)
  {
    prm.enter_subsection("Gmsh vessel");
    {
      mesh_file       = resolve_input_file(prm.get("Mesh file"), base);
      centreline_file = resolve_input_file(prm.get("Centreline file"), base);
      hounsfield_file = resolve_input_file(prm.get("Hounsfield file"), base);
      background_hounsfield = prm.get_double("Background Hounsfield value");
      regions.parse_landing_zones(prm, "Gmsh vessel");
      body_map.clear();
      boundary_map.clear();
      for (const auto &[tag, name] :
           Patterns::Tools::Convert<std::map<unsigned int, std::string>>::
             to_value(prm.get("Body map")))
        body_map[tag] = body_id_from_name(name);
      for (const auto &[tag, name] :
           Patterns::Tools::Convert<std::map<unsigned int, std::string>>::
             to_value(prm.get("Boundary map")))
        boundary_map[tag] = boundary_id_from_name(name);
    }
    prm.leave_subsection();
  }

  VesselGeometry
  GmshImport::build() const
  {
    VesselGeometry geo;
    geo.mesh = read_gmsh_mesh(
      mesh_file, &body_map, &boundary_map, "Gmsh vessel", "Mesh file");
    require_input_file(centreline_file, "Centreline file", "Gmsh vessel");
    if (!hounsfield_file.empty())
      require_input_file(hounsfield_file, "Hounsfield file", "Gmsh vessel");
    geo.centreline = Centreline::read_csv(centreline_file);
    geo.regions    = regions;
    for (const auto *r : {&regions.proximal_landing, &regions.distal_landing})
      AssertThrow(!r->valid() || r->end <= geo.centreline.length() + 1e-9,
                  ExcMessage("Gmsh vessel: a landing zone ends at " +
                             std::to_string(r->end) +
                             " mm, beyond the centreline's length of " +
                             std::to_string(geo.centreline.length()) +
                             " mm ('" + centreline_file + "')."));
    if (hounsfield_file.empty())
      geo.hounsfield =
        std::make_shared<Functions::ConstantFunction<3>>(background_hounsfield);
    else
      geo.hounsfield = std::make_shared<CsvHounsfieldField>(hounsfield_file);
    return geo;
  }
} // namespace evar
