#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <morphing/tube_demonstrator.h>
#include <morphing/tube_mesh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace evar
{
  void
  TubeDemonstratorParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Output directory",
                      ".",
                      Patterns::DirectoryName(),
                      "Directory for tube.pvd, markers.pvd, their vtu files "
                      "and torsion.csv (created if missing).");
    prm.declare_entry("Output steps",
                      "20",
                      Patterns::Integer(1),
                      "Number of pseudo-time steps of the written series "
                      "(xi = k/steps). Dimensionless, >= 1.");
    prm.declare_entry("Marker length",
                      "0.1",
                      Patterns::Double(0.),
                      "Length of the normal markers n^j drawn from the "
                      "centreline. Units: mm.");
    prm.declare_entry("Marker stride",
                      "4",
                      Patterns::Integer(1),
                      "Draw the marker of every k-th curve point. >= 1.");
    prm.enter_subsection("Tube");
    {
      prm.declare_entry("Length",
                        "1",
                        Patterns::Double(0.),
                        "Tube length = length of C_I and C_T. Units: mm, > 0.");
      prm.declare_entry("Inner radius",
                        "0.045",
                        Patterns::Double(0.),
                        "Inner radius of the tube wall. Units: mm, > 0.");
      prm.declare_entry(
        "Outer radius",
        "0.05",
        Patterns::Double(0.),
        "Outer radius of the tube wall. Units: mm, > inner radius.");
      prm.declare_entry("Circumferential cells",
                        "24",
                        Patterns::Integer(3),
                        "Hex cells around the circumference, >= 3.");
      prm.declare_entry("Radial cells",
                        "1",
                        Patterns::Integer(1),
                        "Hex cells across the wall, >= 1.");
      prm.declare_entry("Axial cells",
                        "100",
                        Patterns::Integer(1),
                        "Hex cells along the tube, >= 1.");
    }
    prm.leave_subsection();
    prm.enter_subsection("Target curve");
    ArcLineCurve::declare_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Morphing");
    prm.declare_entry("Number of curve points",
                      "160",
                      Patterns::Integer(3),
                      "Number of points n_C of the initial and target control "
                      "curves (both resampled equally in arc length). "
                      "Dimensionless, >= 3. The slab map (E9) is rigid per "
                      "slab, so in a bend an element of axial size l stays "
                      "valid only if l/ds > 1/(eps_r - 1) roughly (ds = "
                      "curve length/(n_C - 1)): choose n_C so that ds is at "
                      "most (eps_r - 1) times the body's axial element size.");
    MorpherParameters::declare_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Schedule");
    MorphingSchedule::declare_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Torsion study");
    {
      prm.declare_entry(
        "Numbers of curve points",
        "40, 80, 160, 320, 640, 1280",
        Patterns::List(Patterns::Integer(3)),
        "The n_C of the convergence study of T (E14), each >= 3.");
      prm.declare_entry("Pseudo-times",
                        "0, 0.25, 0.5, 0.75, 1",
                        Patterns::List(Patterns::Double(0., 1.)),
                        "Pseudo-times xi in [0, 1] at which T is recorded; the "
                        "csv column t is the curve parameter s(xi) (E10).");
      prm.declare_entry(
        "Pseudo-time steps",
        "100",
        Patterns::Integer(1),
        "Pseudo-time steps xi = k/steps through which the first "
        "frame is transported (E8). >= 1.");
    }
    prm.leave_subsection();
  }



  void
  TubeDemonstratorParameters::parse_parameters(ParameterHandler &prm)
  {
    output_directory = prm.get("Output directory");
    output_steps     = prm.get_integer("Output steps");
    marker_length    = prm.get_double("Marker length");
    marker_stride    = prm.get_integer("Marker stride");
    prm.enter_subsection("Tube");
    length                  = prm.get_double("Length");
    inner_radius            = prm.get_double("Inner radius");
    outer_radius            = prm.get_double("Outer radius");
    n_circumferential_cells = prm.get_integer("Circumferential cells");
    n_radial_cells          = prm.get_integer("Radial cells");
    n_axial_cells           = prm.get_integer("Axial cells");
    prm.leave_subsection();
    AssertThrow(length > 0. && inner_radius > 0. && outer_radius > inner_radius,
                ExcMessage("Tube: need Length > 0 and 0 < Inner radius < Outer "
                           "radius (mm)."));
    prm.enter_subsection("Target curve");
    target =
      std::make_shared<ArcLineCurve>(ArcLineCurve::parse_parameters(prm));
    prm.leave_subsection();
    AssertThrow(std::abs(target->length() - length) <= 1e-9 * length,
                ExcMessage("Target curve: its length (" +
                           std::to_string(target->length()) +
                           " mm, sum of straight and arc lengths) must equal "
                           "the tube length (" +
                           std::to_string(length) + " mm)."));
    prm.enter_subsection("Morphing");
    n_curve_points = prm.get_integer("Number of curve points");
    morpher.parse_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Schedule");
    schedule.parse_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Torsion study");
    torsion_n_curve_points.clear();
    for (const int n : Utilities::string_to_int(
           Utilities::split_string_list(prm.get("Numbers of curve points"))))
      torsion_n_curve_points.push_back(n);
    torsion_pseudo_times = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Pseudo-times")));
    torsion_steps = prm.get_integer("Pseudo-time steps");
    prm.leave_subsection();
  }



  void
  TubeDemonstratorParameters::read(const std::string &filename)
  {
    ParameterHandler prm;
    declare_parameters(prm);
    prm.parse_input(filename);
    parse_parameters(prm);
  }



  TubeDemonstrator::TubeDemonstrator(const TubeDemonstratorParameters &p)
    : parameters_(p)
  {
    make_tube_mesh(tube_,
                   p.length,
                   p.inner_radius,
                   p.outer_radius,
                   p.n_circumferential_cells,
                   p.n_radial_cells,
                   p.n_axial_cells);
  }



  ControlCurve
  TubeDemonstrator::initial_curve(const unsigned int n) const
  {
    std::vector<Point<3>> x(n);
    for (unsigned int j = 0; j < n; ++j)
      x[j] = Point<3>(0., 0., parameters_.length * j / (n - 1.));
    return ControlCurve(x);
  }



  ControlCurve
  TubeDemonstrator::target_curve(const unsigned int n) const
  {
    return parameters_.target->sample(n);
  }



  Morpher
  TubeDemonstrator::make_morpher(const unsigned int n) const
  {
    const auto                  &v = tube_.get_vertices();
    std::vector<Morpher::NodeId> ids(v.size());
    for (unsigned int i = 0; i < v.size(); ++i)
      ids[i] = i;
    return Morpher(parameters_.morpher,
                   initial_curve(n),
                   target_curve(n),
                   parameters_.schedule,
                   ids,
                   v);
  }



  std::vector<TubeDemonstrator::TorsionRow>
  TubeDemonstrator::torsion_study() const
  {
    std::vector<double> xis;
    for (unsigned int k = 0; k <= parameters_.torsion_steps; ++k)
      xis.push_back(static_cast<double>(k) / parameters_.torsion_steps);
    for (const double xi : parameters_.torsion_pseudo_times)
      xis.push_back(xi);
    std::sort(xis.begin(), xis.end());
    xis.erase(std::unique(xis.begin(), xis.end()), xis.end());

    std::vector<TorsionRow> rows;
    for (const unsigned int n : parameters_.torsion_n_curve_points)
      {
        Morpher morpher = make_morpher(n);
        for (const double xi : xis)
          {
            morpher.advance_to(xi);
            if (std::find(parameters_.torsion_pseudo_times.begin(),
                          parameters_.torsion_pseudo_times.end(),
                          xi) == parameters_.torsion_pseudo_times.end())
              continue;
            rows.push_back(
              {n,
               xi,
               parameters_.schedule.curve_parameter(xi),
               discrete_torsion(morpher.curve(), morpher.frames()).accumulated,
               morpher.guard_result().n_sweeps});
          }
      }
    return rows;
  }



  namespace
  {
    void
    write_points(std::ostream &out, const std::vector<Point<3>> &x)
    {
      out << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
             "format=\"ascii\">\n";
      for (const auto &p : x)
        out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      out << "</DataArray></Points>\n";
    }

    void
    write_cells(std::ostream                        &out,
                const std::vector<std::vector<int>> &cells,
                const int                            vtk_type_fixed,
                const std::vector<int>              &types)
    {
      out << "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" "
             "format=\"ascii\">\n";
      for (const auto &c : cells)
        {
          for (const int v : c)
            out << v << ' ';
          out << '\n';
        }
      out << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" "
             "format=\"ascii\">\n";
      long offset = 0;
      for (const auto &c : cells)
        out << (offset += c.size()) << '\n';
      out << "</DataArray><DataArray type=\"UInt8\" Name=\"types\" "
             "format=\"ascii\">\n";
      for (unsigned int i = 0; i < cells.size(); ++i)
        out << (types.empty() ? vtk_type_fixed : types[i]) << '\n';
      out << "</DataArray></Cells>\n";
    }

    void
    write_pvd(const std::string                                 &filename,
              const std::vector<std::pair<double, std::string>> &entries)
    {
      std::ofstream out(filename);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
             "version=\"0.1\">\n<Collection>\n";
      for (const auto &e : entries)
        out << "<DataSet timestep=\"" << e.first
            << "\" group=\"\" part=\"0\" file=\"" << e.second << "\"/>\n";
      out << "</Collection>\n</VTKFile>\n";
    }
  } // namespace



  void
  TubeDemonstrator::run() const
  {
    const auto &p   = parameters_;
    const auto  dir = std::filesystem::path(p.output_directory);
    std::filesystem::create_directories(dir);
    const unsigned int n_C     = p.n_curve_points;
    Morpher            morpher = make_morpher(n_C);

    const unsigned int            n_v = tube_.n_vertices();
    std::vector<std::vector<int>> hexes;
    for (const auto &cell : tube_.active_cell_iterators())
      {
        // deal.II lexicographic -> VTK hexahedron ordering.
        static const unsigned int vtk[8] = {0, 1, 3, 2, 4, 5, 7, 6};
        std::vector<int>          c(8);
        for (unsigned int v = 0; v < 8; ++v)
          c[v] = cell->vertex_index(vtk[v]);
        hexes.push_back(c);
      }

    std::vector<std::pair<double, std::string>> tube_series, marker_series;
    double       min_jacobian = std::numeric_limits<double>::infinity();
    unsigned int max_sweeps   = 0;
    for (unsigned int k = 0; k <= p.output_steps; ++k)
      {
        const double xi = static_cast<double>(k) / p.output_steps;
        morpher.advance_to(xi);
        max_sweeps = std::max(max_sweeps, morpher.guard_result().n_sweeps);
        std::vector<Point<3>> x(n_v);
        for (const auto &[id, target] : morpher.target_positions())
          x[id] = target;
        min_jacobian = std::min(min_jacobian, min_corner_jacobian(tube_, x));

        const std::string tube_name =
          "tube_" + Utilities::int_to_string(k, 4) + ".vtu";
        {
          std::ofstream out(dir / tube_name);
          out << std::setprecision(12);
          out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
                 "version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
              << n_v << "\" NumberOfCells=\"" << hexes.size() << "\">\n";
          out << "<PointData Scalars=\"curve_point\">\n<DataArray "
                 "type=\"Int32\" Name=\"curve_point\" format=\"ascii\">\n";
          for (unsigned int i = 0; i < n_v; ++i)
            out << morpher.local_coordinates(i).curve_point << '\n';
          out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"theta\" "
                 "format=\"ascii\">\n";
          for (unsigned int i = 0; i < n_v; ++i)
            out << morpher.local_coordinates(i).theta << '\n';
          out << "</DataArray>\n</PointData>\n";
          write_points(out, x);
          write_cells(out, hexes, 12, {});
          out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
        }
        tube_series.emplace_back(xi, tube_name);

        const std::string marker_name =
          "markers_" + Utilities::int_to_string(k, 4) + ".vtu";
        {
          const auto                   &c = morpher.curve();
          const auto                   &f = morpher.frames();
          std::vector<Point<3>>         pts(c.points());
          std::vector<std::vector<int>> cells;
          std::vector<int>              types, kind;
          std::vector<int>              line(n_C);
          for (unsigned int j = 0; j < n_C; ++j)
            line[j] = j;
          cells.push_back(line);
          types.push_back(4); // VTK_POLY_LINE: the centreline
          kind.push_back(0);
          for (unsigned int j = 0; j < n_C; j += p.marker_stride)
            {
              pts.push_back(c.point(j) + p.marker_length * f[j].normal);
              cells.push_back(
                {static_cast<int>(j), static_cast<int>(pts.size() - 1)});
              types.push_back(3); // VTK_LINE: marker n^j
              kind.push_back(1);
            }
          std::ofstream out(dir / marker_name);
          out << std::setprecision(12);
          out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
                 "version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
              << pts.size() << "\" NumberOfCells=\"" << cells.size() << "\">\n";
          out << "<CellData Scalars=\"kind\">\n<DataArray type=\"Int32\" "
                 "Name=\"kind\" format=\"ascii\">\n";
          for (const int q : kind)
            out << q << '\n';
          out << "</DataArray>\n</CellData>\n";
          write_points(out, pts);
          write_cells(out, cells, 0, types);
          out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
        }
        marker_series.emplace_back(xi, marker_name);
      }
    write_pvd(dir / "tube.pvd", tube_series);
    write_pvd(dir / "markers.pvd", marker_series);
    std::cout << "Tube demonstrator: " << p.output_steps + 1
              << " pseudo-time steps written to " << dir / "tube.pvd"
              << " and markers.pvd; n_C = " << n_C
              << ", smallest corner Jacobian " << min_jacobian
              << " mm^3, most guard sweeps " << max_sweeps << std::endl;
    AssertThrow(min_jacobian > 0.,
                ExcMessage(
                  "Tube demonstrator: the morphed tube has an inverted "
                  "element (corner Jacobian <= 0)."));

    const auto    rows = torsion_study();
    std::ofstream csv(dir / "torsion.csv");
    csv << "n_C,t,T\n" << std::setprecision(12);
    for (const auto &r : rows)
      {
        csv << r.n_points << ',' << r.t << ',' << r.accumulated_torsion << '\n';
        std::cout << "  n_C = " << std::setw(5) << r.n_points
                  << "  t = " << std::setw(5) << r.t
                  << "  T = " << std::setw(14) << r.accumulated_torsion
                  << "  guard sweeps " << r.guard_sweeps << '\n';
      }
    std::cout << "Accumulated torsion (E14) written to " << dir / "torsion.csv"
              << std::endl;
  }
} // namespace evar
