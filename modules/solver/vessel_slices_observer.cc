// Step observer "vessel slices": outlines of the vessel in planes normal to
// its centreline, with the stress and strain along them, as .vtu and CSV.
#include <deal.II/base/mpi.h>

#include <deal.II/fe/fe_values.h>

#include <modules/core/atomic_file.h>
#include <modules/core/checkpoint.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/output_writer.h>
#include <modules/core/parameter_tools.h>
#include <modules/core/solid_system.h>
#include <modules/core/surface_measures.h>
#include <modules/core/tensor_utilities.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/snapshot_observer.h>
#include <modules/solver/stage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>

namespace evar
{
  /**
   * Slices of the vessel normal to its centreline (METHOD section 6): the
   * planes through the centreline point x_C^j normal to its tangent t^j
   * (E6) at
   *   proximal_landing  the centreline point nearest the middle of the
   *                     proximal landing zone,
   *   neck              the most curved point (largest turning angle per
   *                     arc length of the discrete tangents) between the end
   *                     of the proximal landing zone and the start of the
   *                     straight sac axis (the neck bend),
   *   sac               the point of largest outer vessel diameter between
   *                     the neck and the distal landing zone (the widest sac
   *                     section),
   *   distal_landing    the point nearest the middle of the distal landing
   * zone, or at the arc lengths of 'Slices'. A slice whose range the model does
   * not know (the neck and sac of a straight tube) is left out.
   *
   * A plane through a ring of nodes (the slices of generated vessels at
   * centreline points do) cuts at those nodes and takes the values of the
   * cells on its proximal side. The plane cuts the luminal (vessel lumen,
   * covered or not) and the abluminal boundary faces of the vessel bodies in
   * the mesh (imaged) configuration, within 0.75 outer diameters of x_C^j; the
   * cut points lie on face edges at fixed fractions, so an outline follows the
   * same material points at every step and is written at their current
   * positions. Along it: the cell-average von Mises Cauchy stress (MPa) and
   * largest principal Green-Lagrange strain of the total F = F_u F_p (from
   * the MULF stress-free state, as the field output) of the cell each
   * segment's face belongs to, a point taking the mean of its two segments.
   *
   * Files per slice and output (the initial state, the end of every stage,
   * every 'Every steps' converged steps if > 0): <prefix>_<slice>_<NNNN>.vtu
   * (one closed polyline per outline, point data von_mises,
   * max_principal_green_lagrange, radius) and <prefix>_<slice>_<NNNN>.csv,
   * columns surface (lumen | abluminal), loop, point, x, y, z (current, mm),
   * X, Y, Z (mesh, mm), angle (rad, in the plane from the centreline normal
   * n^j towards the binormal b^j), radius (mm, current distance from x_C^j
   * in the plane), von_mises (MPa), max_principal_green_lagrange; and the
   * index <prefix>.csv: index, stage, step, t, slice, s, x_C, y_C, z_C,
   * t_x, t_y, t_z, file. Every number with 12 significant digits.
   * Parallel: each rank cuts the faces of its locally owned cells; the cut
   * segments (a few hundred per slice) are gathered to rank 0, which chains
   * and writes them. The mesh is never gathered.
   */
  class VesselSlicesObserver : public SnapshotObserver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Vessel bodies",
                        "wall, ilt",
                        Patterns::List(Patterns::Anything()),
                        "Bodies of the vessel (those of them that exist).");
      prm.declare_entry(
        "Slices",
        "",
        Patterns::Anything(),
        "Slices as 'name: s; ...' (s: arc length on the vessel centreline, mm; the nearest "
        "centreline point is used); empty: proximal_landing, neck (most curved), sac (widest), "
        "distal_landing from the model geometry.");
      declare_every_steps(prm);
      prm.declare_entry(
        "File prefix",
        "slice",
        Patterns::Anything(),
        "Files <prefix>_<slice>_<NNNN>.vtu and .csv (columns surface, loop, point, x, y, z, X, Y, "
        "Z, angle, radius, von_mises, max_principal_green_lagrange) and the index <prefix>.csv "
        "(index, stage, step, t, slice, s, x_C, y_C, z_C, t_x, t_y, t_z, file).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names  = get_names(prm, "Vessel bodies");
      slices_text = Utilities::trim(prm.get("Slices"));
      parse_every_steps(prm);
      prefix = Utilities::trim(prm.get("File prefix"));
    }

    void
    initialize() override
    {
      const auto geo = get_model_geometry();
      AssertThrow(
        geo && geo->has_vessel,
        ExcMessage(
          "Step observer vessel slices needs the EVAR model with a vessel (its centreline)."));
      const auto &c       = geo->vessel.centreline;
      const auto &g       = geo->vessel.regions;
      const auto  nearest = [&](const double s) {
        unsigned int best = 0;
        for (unsigned int j = 1; j < c.size(); ++j)
          if (std::abs(c.arc_length(j) - s) < std::abs(c.arc_length(best) - s))
            best = j;
        return best;
      };
      std::vector<std::pair<std::string, unsigned int>> chosen;
      if (slices_text.empty())
        {
          if (g.proximal_landing.valid())
            chosen.emplace_back("proximal_landing",
                                nearest(0.5 * (g.proximal_landing.begin +
                                               g.proximal_landing.end)));
          const double neck_begin =
            g.proximal_landing.valid() ? g.proximal_landing.end : 1.;
          const double neck_end =
            g.sac_straight.valid() ? g.sac_straight.begin : 0.;
          if (neck_begin < neck_end)
            {
              unsigned int best = numbers::invalid_unsigned_int;
              double       kmax = -1.;
              for (unsigned int j = 1; j + 1 < c.size(); ++j)
                if (c.arc_length(j) >= neck_begin &&
                    c.arc_length(j) <= neck_end)
                  {
                    const double cosine =
                      std::clamp(c.tangent(j - 1) * c.tangent(j + 1), -1., 1.);
                    const double k = std::acos(cosine) / (c.arc_length(j + 1) -
                                                          c.arc_length(j - 1));
                    if (k > kmax)
                      {
                        kmax = k;
                        best = j;
                      }
                  }
              if (best != numbers::invalid_unsigned_int)
                chosen.emplace_back("neck", best);
            }
          const double sac_begin =
            neck_end > neck_begin ? neck_end : neck_begin;
          const double sac_end =
            g.distal_landing.valid() ? g.distal_landing.begin : 0.;
          const auto &d = geo->vessel.outer_diameters;
          if (sac_begin < sac_end && d.size() == c.size())
            {
              unsigned int best = numbers::invalid_unsigned_int;
              for (unsigned int j = 0; j < c.size(); ++j)
                if (c.arc_length(j) >= sac_begin &&
                    c.arc_length(j) <= sac_end &&
                    (best == numbers::invalid_unsigned_int || d[j] > d[best]))
                  best = j;
              if (best != numbers::invalid_unsigned_int)
                chosen.emplace_back("sac", best);
            }
          if (g.distal_landing.valid())
            chosen.emplace_back("distal_landing",
                                nearest(0.5 * (g.distal_landing.begin +
                                               g.distal_landing.end)));
        }
      else
        for (const auto &item : Utilities::split_string_list(slices_text, ';'))
          {
            const auto parts = Utilities::split_string_list(item, ':');
            AssertThrow(parts.size() == 2,
                        ExcMessage("Step observer vessel slices/Slices: '" +
                                   item + "' is not 'name: s'."));
            chosen.emplace_back(parts[0],
                                nearest(Utilities::string_to_double(parts[1])));
          }

      std::set<types::material_id> bodies;
      const auto                  &names = get_body_names();
      for (const auto &b : body_names)
        if (std::find(names.begin(), names.end(), b) != names.end())
          bodies.insert(get_body_id(b));
      const auto &system = get_system();
      slices.clear();
      for (const auto &ch : chosen)
        {
          Slice sl;
          sl.name      = ch.first;
          sl.j         = ch.second;
          sl.s         = c.arc_length(sl.j);
          sl.origin    = c.get_points()[sl.j];
          sl.normal    = c.tangent(sl.j);
          sl.e1        = c.normal(sl.j);
          sl.e2        = c.binormal(sl.j);
          double reach = 4. * geo->vessel.reference_diameter;
          if (geo->vessel.outer_diameters.size() == c.size())
            reach = geo->vessel.outer_diameters[sl.j];
          reach *= 0.75;
          for (const auto &cell : system.dof_handler.active_cell_iterators())
            if (cell->is_locally_owned() && bodies.count(cell->material_id()))
              for (const auto f : cell->face_indices())
                {
                  if (!cell->face(f)->at_boundary())
                    continue;
                  const auto id   = cell->face(f)->boundary_id();
                  const int  kind = (id == BoundaryIds::lumen ||
                                    id == BoundaryIds::lumen_covered) ?
                                      0 :
                                      (id == BoundaryIds::abluminal ? 1 : -1);
                  if (kind < 0)
                    continue;
                  const auto face = cell->face(f);
                  double     d[4];
                  bool       near = false;
                  for (unsigned int v = 0; v < 4; ++v)
                    {
                      d[v] = (face->vertex(v) - sl.origin) * sl.normal;
                      // A vertex on the plane (generated rings lie in the
                      // centreline's normal planes) counts as distal.
                      if (std::abs(d[v]) < 1e-10 * reach)
                        d[v] = 0.;
                      near |= (face->vertex(v) - sl.origin).norm() <= reach;
                    }
                  if (!near)
                    continue;
                  // Edges of the face in its vertex order (lexicographic): a
                  // closed loop 0-1-3-2.
                  static const unsigned int loop[4] = {0, 1, 3, 2};
                  Segment                   seg;
                  seg.cell           = cell;
                  seg.face           = f;
                  seg.kind           = kind;
                  unsigned int n_cut = 0;
                  for (unsigned int e = 0; e < 4 && n_cut < 2; ++e)
                    {
                      const unsigned int a = loop[e], b = loop[(e + 1) % 4];
                      if ((d[a] >= 0.) == (d[b] >= 0.))
                        continue;
                      Cut &cut   = seg.ends[n_cut++];
                      cut.a      = a;
                      cut.b      = b;
                      cut.lambda = d[a] / (d[a] - d[b]);
                      // Global keys (the vertex's first dof): vertex
                      // indices are the rank's own in a fully distributed
                      // mesh.
                      const auto ia = face->vertex_dof_index(a, 0),
                                 ib = face->vertex_dof_index(b, 0);
                      cut.key       = {{std::min(ia, ib), std::max(ia, ib)}};
                    }
                  if (n_cut == 2)
                    sl.segments.push_back(seg);
                }
          slices.push_back(std::move(sl));
        }
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) == 0)
        AtomicFile(get_output_directory() + "/" + prefix + ".csv")
          << "index,stage,step,t,slice,s,x_C,y_C,z_C,t_x,t_y,t_z,file\n";
      start_snapshots();
    }

  private:
    struct Cut
    {
      unsigned int a = 0, b = 0; // face vertices of the cut edge
      double       lambda = 0.;  // x = (1 - lambda) x_a + lambda x_b
      std::array<types::global_dof_index, 2>
        key{}; // the edge's vertices (their first dofs), sorted
    };
    struct Segment
    {
      DoFHandler<3>::active_cell_iterator cell;
      unsigned int                        face = 0;
      int                                 kind = 0; // 0 lumen, 1 abluminal
      std::array<Cut, 2>                  ends;
    };
    struct Slice
    {
      std::string          name;
      unsigned int         j = 0;
      double               s = 0.;
      Point<3>             origin;
      Tensor<1, 3>         normal, e1, e2;
      std::vector<Segment> segments; // of locally owned cells
    };
    // Per segment end on the wire: key (2), x (3), X (3); per segment kind, von
    // Mises, E.
    static constexpr unsigned int n_pack = 2 * 8 + 3;

    void
    write_snapshot(const unsigned int index,
                   const std::string &stage,
                   const unsigned int step) override
    {
      const MPI_Comm comm   = get_mpi_communicator();
      const auto    &system = get_system();
      CellResults    cell_results(system);
      for (const auto &sl : slices)
        {
          std::vector<double> local;
          for (const auto &seg : sl.segments)
            {
              SymmetricTensor<2, 3> sigma, E;
              double                J = 0.;
              cell_results.average(seg.cell, sigma, E, J);
              const auto x = current_face_vertices(system, seg.cell, seg.face);
              const auto face = seg.cell->face(seg.face);
              for (const auto &cut : seg.ends)
                {
                  local.push_back(cut.key[0]);
                  local.push_back(cut.key[1]);
                  const Point<3> xc =
                    x[cut.a] + cut.lambda * (x[cut.b] - x[cut.a]);
                  const Point<3> Xc =
                    face->vertex(cut.a) +
                    cut.lambda * (face->vertex(cut.b) - face->vertex(cut.a));
                  for (unsigned int d = 0; d < 3; ++d)
                    local.push_back(xc[d]);
                  for (unsigned int d = 0; d < 3; ++d)
                    local.push_back(Xc[d]);
                }
              local.push_back(seg.kind);
              local.push_back(von_mises(sigma));
              local.push_back(eigenvalues(E)[0]);
            }
          const auto gathered = Utilities::MPI::gather(comm, local, 0);
          if (Utilities::MPI::this_mpi_process(comm) == 0)
            write_slice(sl, gathered, index, stage, step);
        }
    }

    /** Chain the segments into loops and write the .vtu and .csv of one slice
     * (rank 0). */
    void
    write_slice(const Slice                            &sl,
                const std::vector<std::vector<double>> &gathered,
                const unsigned int                      index,
                const std::string                      &stage,
                const unsigned int                      step) const
    {
      struct End
      {
        std::array<types::global_dof_index, 2> key;
        Point<3>                               x, X;
      };
      struct Seg
      {
        std::array<End, 2> ends;
        int                kind;
        double             vm, e;
      };
      std::vector<Seg> segs;
      for (const auto &buffer : gathered)
        for (unsigned int i = 0; i + n_pack <= buffer.size(); i += n_pack)
          {
            Seg s;
            for (unsigned int k = 0; k < 2; ++k)
              {
                const double *p = &buffer[i + 8 * k];
                s.ends[k].key   = {{static_cast<types::global_dof_index>(p[0]),
                                    static_cast<types::global_dof_index>(p[1])}};
                s.ends[k].x     = Point<3>(p[2], p[3], p[4]);
                s.ends[k].X     = Point<3>(p[5], p[6], p[7]);
              }
            s.kind = static_cast<int>(buffer[i + 16]);
            s.vm   = buffer[i + 17];
            s.e    = buffer[i + 18];
            segs.push_back(s);
          }
      // Loops: walk from segment to segment through shared cut edges.
      std::map<std::pair<int, std::array<types::global_dof_index, 2>>,
               std::vector<unsigned int>>
        at;
      for (unsigned int i = 0; i < segs.size(); ++i)
        for (const auto &e : segs[i].ends)
          at[{segs[i].kind, e.key}].push_back(i);
      struct OutPoint
      {
        int      kind, loop;
        Point<3> x, X;
        double   vm, e;
      };
      std::vector<OutPoint>                  points;
      std::vector<std::vector<unsigned int>> loops;
      std::vector<bool>                      used(segs.size(), false);
      int                                    n_loops = 0;
      for (int kind = 0; kind < 2; ++kind)
        for (unsigned int first = 0; first < segs.size(); ++first)
          {
            if (used[first] || segs[first].kind != kind)
              continue;
            std::vector<unsigned int> loop;
            unsigned int              current = first;
            unsigned int end   = 0; // the end of 'current' we leave through
            const auto   start = segs[first].ends[0].key;
            used[first]        = true;
            while (true)
              {
                const End &leave = segs[current].ends[1 - end];
                // The point at the entry end: mean of the segments that share
                // it.
                const auto &sharing = at[{kind, segs[current].ends[end].key}];
                double      vm = 0., e = 0.;
                for (const unsigned int k : sharing)
                  {
                    vm += segs[k].vm / sharing.size();
                    e += segs[k].e / sharing.size();
                  }
                loop.push_back(points.size());
                points.push_back({kind,
                                  n_loops,
                                  segs[current].ends[end].x,
                                  segs[current].ends[end].X,
                                  vm,
                                  e});
                if (leave.key == start)
                  break;
                unsigned int next = numbers::invalid_unsigned_int;
                for (const unsigned int k : at[{kind, leave.key}])
                  if (!used[k])
                    next = k;
                if (next == numbers::invalid_unsigned_int)
                  {
                    // An open outline (it leaves the reach): its last point
                    // too.
                    const auto &sh = at[{kind, leave.key}];
                    double      v2 = 0., e2 = 0.;
                    for (const unsigned int k : sh)
                      {
                        v2 += segs[k].vm / sh.size();
                        e2 += segs[k].e / sh.size();
                      }
                    loop.push_back(points.size());
                    points.push_back({kind, n_loops, leave.x, leave.X, v2, e2});
                    loop.push_back(
                      numbers::invalid_unsigned_int); // marks "open"
                    break;
                  }
                used[next] = true;
                end        = segs[next].ends[0].key == leave.key ? 0 : 1;
                current    = next;
              }
            loops.push_back(loop);
            ++n_loops;
          }

      char number[16];
      std::snprintf(number, sizeof(number), "%04u", index);
      const std::string base   = prefix + "_" + sl.name + "_" + number;
      const std::string dir    = get_output_directory() + "/";
      const auto        radius = [&](const Point<3> &x) {
        const Tensor<1, 3> d = x - sl.origin;
        return (d - (d * sl.normal) * sl.normal).norm();
      };
      {
        AtomicFile csv(dir + base + ".csv");
        csv
          << "surface,loop,point,x,y,z,X,Y,Z,angle,radius,von_mises,max_principal_green_lagrange\n"
          << std::setprecision(12);
        std::vector<unsigned int> counter(n_loops, 0);
        for (const auto &p : points)
          {
            const Tensor<1, 3> d = p.x - sl.origin;
            csv << (p.kind == 0 ? "lumen" : "abluminal") << ',' << p.loop << ','
                << counter[p.loop]++;
            for (unsigned int k = 0; k < 3; ++k)
              csv << ',' << p.x[k];
            for (unsigned int k = 0; k < 3; ++k)
              csv << ',' << p.X[k];
            csv << ',' << std::atan2(d * sl.e2, d * sl.e1) << ',' << radius(p.x)
                << ',' << p.vm << ',' << p.e << '\n';
          }
      }
      {
        AtomicFile vtu(dir + base + ".vtu");
        vtu
          << std::setprecision(12)
          << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
          << points.size() << "\" NumberOfCells=\"" << loops.size()
          << "\">\n<Points>\n"
          << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
        for (const auto &p : points)
          vtu << p.x[0] << ' ' << p.x[1] << ' ' << p.x[2] << '\n';
        vtu
          << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
             "format=\"ascii\">\n";
        for (const auto &l : loops)
          {
            const bool open =
              !l.empty() && l.back() == numbers::invalid_unsigned_int;
            for (unsigned int i = 0; i + (open ? 1 : 0) < l.size(); ++i)
              vtu << l[i] << ' ';
            if (!open && !l.empty())
              vtu << l[0]; // closed polygon: back to the first point
            vtu << '\n';
          }
        vtu
          << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
        unsigned int offset = 0;
        for (const auto &l : loops)
          {
            const bool open =
              !l.empty() && l.back() == numbers::invalid_unsigned_int;
            offset += open ? l.size() - 1 : l.size() + 1;
            vtu << offset << '\n';
          }
        vtu
          << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
        for (unsigned int i = 0; i < loops.size(); ++i)
          vtu << "4\n"; // VTK_POLY_LINE
        vtu << "</DataArray>\n</Cells>\n<PointData Scalars=\"von_mises\">\n";
        const auto array =
          [&](const std::string                             &name,
              const std::function<double(const OutPoint &)> &value) {
            vtu << "<DataArray type=\"Float64\" Name=\"" << name
                << "\" format=\"ascii\">\n";
            for (const auto &p : points)
              vtu << value(p) << '\n';
            vtu << "</DataArray>\n";
          };
        array("von_mises", [](const OutPoint &p) { return p.vm; });
        array("max_principal_green_lagrange",
              [](const OutPoint &p) { return p.e; });
        array("radius", [&](const OutPoint &p) { return radius(p.x); });
        array("surface", [](const OutPoint &p) { return double(p.kind); });
        vtu << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
      }
      AtomicFile(dir + prefix + ".csv", AtomicFile::append)
        << index << ',' << stage << ',' << step << ',' << std::setprecision(12)
        << get_time() << ',' << sl.name << ',' << sl.s << ',' << sl.origin[0]
        << ',' << sl.origin[1] << ',' << sl.origin[2] << ',' << sl.normal[0]
        << ',' << sl.normal[1] << ',' << sl.normal[2] << ',' << base
        << ".csv\n";
    }

    std::vector<std::string> body_names;
    std::string              slices_text, prefix;
    std::vector<Slice>       slices;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    VesselSlicesObserver,
    "vessel slices",
    "slice_<slice>_<NNNN>.vtu and .csv: the luminal and abluminal outlines of the vessel in "
    "planes normal to its centreline through the proximal landing zone, the most curved "
    "neck section, the widest sac section and the distal landing zone, with von Mises "
    "stress and largest principal Green-Lagrange strain along them (METHOD section 6).")
} // namespace evar
