#include <deal.II/base/mpi.h>
#include <deal.II/numerics/rtree.h>

#include <Sacado.hpp>
#include <contact/mortar_coupling.h>
#include <contact/mortar_segment.h>
#include <modules/core/checkpoint.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <limits>
#include <cstdlib>

namespace evar
{
  namespace contact
  {
    namespace
    {
      /** Young's modulus of the small-strain limit of a body's law. */
      double
      youngs_modulus(const MaterialLaw<3> &law, const MaterialPointFields<3> &fields)
      {
        const double G = law.reference_shear_modulus(fields);
        const double K = law.reference_bulk_modulus(fields);
        return 9. * K * G / (3. * K + G);
      }

      bool
      boxes_meet(const BoundingBox<3> &a, const BoundingBox<3> &b)
      {
        for (unsigned int d = 0; d < 3; ++d)
          if (a.get_boundary_points().second[d] < b.get_boundary_points().first[d] ||
              b.get_boundary_points().second[d] < a.get_boundary_points().first[d])
            return false;
        return true;
      }

      template <typename Number>
      BilinearFace<Number>
      bilinear(const std::array<Point<3>, 4> &x)
      {
        BilinearFace<Number> f;
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int d = 0; d < 3; ++d)
            f.x[v][d] = x[v][d];
        return f;
      }

      /**
       * Contact candidates: growth of a slave face (about its centre) for
       * the overlap test of candidate_pair(), and the largest opening, in
       * slave face sizes, at which a master face is still a candidate.
       */
      constexpr double pair_growth      = 1.5;
      constexpr double pair_gap_margin  = 0.5;

      /**
       * Whether a slave face fs (its grown copy fg, outward unit normal ns at
       * its centre, size h) and a master face fm that are in each other's
       * search boxes can touch before the next search: they face each other
       * (assemble() skips the others), the master is not further than
       * pair_gap_margin h in front of the slave, and the grown slave
       * overlaps the master in projection on its auxiliary plane. The
       * grown overlap contains the pair's own, so every pair that assemble()
       * integrates is kept; the margin is the hysteresis of the pattern
       * (a pair that slides into overlap is in it before it overlaps).
       * Only these pairs enter the sparsity pattern: a box candidate that
       * cannot touch only added fill to the direct solver's factors.
       */
      bool
      candidate_pair(const BilinearFace<double> &fs,
                     const BilinearFace<double> &fg,
                     const Tensor<1, 3> &        ns,
                     const BilinearFace<double> &fm,
                     const double                h)
      {
        const Tensor<1, 2> mid({0.5, 0.5});
        if (ns * fm.unit_normal(mid) >= 0.)
          return false;
        const Tensor<1, 3> c     = fs.point(mid);
        double             front = std::numeric_limits<double>::max();
        for (const auto &x : fm.x)
          front = std::min(front, (x - c) * ns);
        if (front > pair_gap_margin * h)
          return false;
        try
          {
            return !segment_integration_points(fg, fm, 0).empty();
          }
        catch (const std::exception &)
          {
            return true; // no projection of the grown face: keep it, assemble() decides
          }
      }

      std::array<double, 4>
      shape(const Tensor<1, 2> &xi)
      {
        return {{(1 - xi[0]) * (1 - xi[1]), xi[0] * (1 - xi[1]), (1 - xi[0]) * xi[1], xi[0] * xi[1]}};
      }
    } // namespace

    std::array<types::global_dof_index, 4>
    SurfaceFace::key() const
    {
      std::array<types::global_dof_index, 4> k{{dofs[0], dofs[3], dofs[6], dofs[9]}};
      std::sort(k.begin(), k.end());
      return k;
    }

    BoundingBox<3>
    SurfaceFace::search_box() const
    {
      Point<3> lo = x[0], hi = x[0];
      for (const auto &p : x)
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], p[d]);
            hi[d] = std::max(hi[d], p[d]);
          }
      double diameter = 0.;
      for (unsigned int a = 0; a < 4; ++a)
        for (unsigned int b = a + 1; b < 4; ++b)
          diameter = std::max(diameter, x[a].distance(x[b]));
      for (unsigned int d = 0; d < 3; ++d)
        {
          lo[d] -= 0.5 * diameter;
          hi[d] += 0.5 * diameter;
        }
      return BoundingBox<3>(std::make_pair(lo, hi));
    }

    void
    SurfaceFace::pack(std::vector<double> &b) const
    {
      for (const auto i : dofs)
        b.push_back(static_cast<double>(i));
      for (const auto *set : {&X, &x, &x_old})
        for (const auto &p : *set)
          for (unsigned int d = 0; d < 3; ++d)
            b.push_back(p[d]);
      for (const bool c : constrained)
        b.push_back(c ? 1. : 0.);
      b.push_back(body);
      b.push_back(boundary);
      b.push_back(youngs_modulus);
      b.push_back(size);
    }

    void
    SurfaceFace::unpack(const double *b)
    {
      for (auto &i : dofs)
        i = static_cast<types::global_dof_index>(*b++);
      for (auto *set : {&X, &x, &x_old})
        for (auto &p : *set)
          for (unsigned int d = 0; d < 3; ++d)
            p[d] = *b++;
      for (unsigned int i = 0; i < 12; ++i)
        constrained[i] = (*b++ != 0.);
      body           = static_cast<types::material_id>(*b++);
      boundary       = static_cast<types::boundary_id>(*b++);
      youngs_modulus = *b++;
      size           = *b++;
    }

    namespace
    {
      /**
       * The face of a cell as a SurfaceFace at the system's current state,
       * vertices ordered so that (t0 x t1) points out of the cell.
       */
      SurfaceFace
      make_face(const SolidSystem<3> &                              system,
                const typename DoFHandler<3>::active_cell_iterator &cell,
                const unsigned int                                  f,
                const AffineConstraints<double> &                   constraints,
                const TrilinosWrappers::MPI::Vector &               committed_offset)
      {
        SurfaceFace sf;
        const auto  face = cell->face(f);
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int d = 0; d < 3; ++d)
            {
              const auto dof          = face->vertex_dof_index(v, d);
              sf.dofs[3 * v + d]      = dof;
              sf.X[v][d]              = face->vertex(v)[d] + system.reference_shift[dof];
              sf.x[v][d]              = sf.X[v][d] + system.solution[dof];
              sf.x_old[v][d]          = committed_offset.size() > 0 ?
                                          face->vertex(v)[d] + committed_offset[dof] :
                                          sf.x[v][d];
              sf.constrained[3 * v + d] = constraints.is_constrained(dof);
            }
        Point<3> cell_centre;
        for (const unsigned int v : cell->vertex_indices())
          {
            Point<3> X = cell->vertex(v);
            for (unsigned int d = 0; d < 3; ++d)
              X[d] += system.reference_shift[cell->vertex_dof_index(v, d)];
            cell_centre += X / 8.;
          }
        const Point<3>     face_centre = 0.25 * (sf.X[0] + sf.X[1] + sf.X[2] + sf.X[3]);
        const Tensor<1, 3> t0          = 0.5 * ((sf.X[1] - sf.X[0]) + (sf.X[3] - sf.X[2]));
        const Tensor<1, 3> t1          = 0.5 * ((sf.X[2] - sf.X[0]) + (sf.X[3] - sf.X[1]));
        const Tensor<1, 3> n           = cross_product_3d(t0, t1);
        if (n * (face_centre - cell_centre) < 0.)
          {
            std::swap(sf.X[1], sf.X[2]);
            std::swap(sf.x[1], sf.x[2]);
            std::swap(sf.x_old[1], sf.x_old[2]);
            for (unsigned int d = 0; d < 3; ++d)
              {
                std::swap(sf.dofs[3 + d], sf.dofs[6 + d]);
                std::swap(sf.constrained[3 + d], sf.constrained[6 + d]);
              }
          }
        sf.body     = cell->material_id();
        sf.boundary = face->boundary_id();
        sf.size     = std::sqrt(n.norm());
        // Small-strain modulus of the body's law at default material fields
        // (ghost cells have no quadrature-point data).
        sf.youngs_modulus = youngs_modulus(*system.body(cell->material_id()).law, MaterialPointFields<3>());
        return sf;
      }

      /** Add a pair's local residual and tangent, skipping constrained rows. */
      void
      distribute(const std::array<types::global_dof_index, 24> &dofs,
                 const std::array<bool, 24> &                   constrained,
                 const std::array<double, 24> &                 R,
                 const FullMatrix<double> *                     K,
                 TrilinosWrappers::SparseMatrix *               matrix,
                 TrilinosWrappers::MPI::Vector &                rhs,
                 TrilinosWrappers::MPI::Vector &                residual)
      {
        std::vector<types::global_dof_index> rows;
        std::vector<double>                  r, minus_r;
        std::vector<types::global_dof_index> cols(dofs.begin(), dofs.end());
        for (unsigned int i = 0; i < 24; ++i)
          if (!constrained[i])
            {
              rows.push_back(dofs[i]);
              r.push_back(R[i]);
              minus_r.push_back(-R[i]);
              if (matrix && K)
                {
                  std::vector<double> row(24);
                  for (unsigned int j = 0; j < 24; ++j)
                    row[j] = (*K)(i, j);
                  matrix->add(dofs[i], 24, cols.data(), row.data(), true, false);
                }
            }
        if (!rows.empty())
          {
            rhs.add(rows, minus_r);
            residual.add(rows, r);
          }
      }
    } // namespace

    void
    MortarCoupling::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Slave surface", "", Patterns::Anything(),
                        "Boundary ids or surface names of the slave surface (e.g. 'graft luminal' for "
                        "tying, 'graft outer' for contact). Surface names:\n" +
                          surface_names_documentation());
      prm.declare_entry("Master surface", "", Patterns::Anything(),
                        "Boundary ids or surface names of the master surface (e.g. 'stent exterior', "
                        "'vessel lumen').");
      prm.declare_entry("Penalty factor", "0", Patterns::Double(0.),
                        "Penalty eps = factor x E_min / h, E_min the smaller small-strain Young's "
                        "modulus of the two bodies, h the slave face size (sqrt of its area). "
                        "Dimensionless; the penetration (tying: the jump) is about p h / (factor "
                        "E_min), the largest is reported every step. 0: 10 for contact, 100 for tying "
                        "(bilateral and linear, so a stiffer penalty costs no Newton iterations).");
      prm.declare_entry("Penalty", "0", Patterns::Double(0.),
                        "If > 0: the normal (and tying) penalty in MPa/mm, instead of the scaled one.");
      prm.declare_entry("Friction coefficient", "0", Patterns::Double(0.),
                        "Coulomb coefficient mu (METHOD (E5): 0.4); 0: frictionless.");
      prm.declare_entry("Tangential penalty ratio", "0.1", Patterns::Double(0.),
                        "eps_t / eps_n of the tangential (stick) penalty. Stiffer sticking (ratio 1) "
                        "made Newton cycle between stick and slip in tests/mpi/mortar_contact_patch.cc; "
                        "0.1 converges quadratically there and gives the sliding force mu N within 1 %.");
      prm.declare_entry("Segment quadrature degree", "4", Patterns::Selection("2|4|6"),
                        "Polynomial degree integrated exactly on each mortar segment triangle.");
    }

    void
    MortarCoupling::parse_parameters(ParameterHandler &prm)
    {
      slave_boundaries  = parse_surfaces(prm.get("Slave surface"), "Coupling/Slave surface");
      master_boundaries = parse_surfaces(prm.get("Master surface"), "Coupling/Master surface");
      AssertThrow(!slave_boundaries.empty() && !master_boundaries.empty(),
                  ExcMessage("Coupling: 'Slave surface' and 'Master surface' must not be empty."));
      for (const auto id : slave_boundaries)
        AssertThrow(master_boundaries.count(id) == 0,
                    ExcMessage("Coupling: boundary id " + std::to_string(id) +
                               " is both slave and master."));
      penalty_factor = prm.get_double("Penalty factor");
      if (penalty_factor == 0.)
        penalty_factor = type == Type::tying ? 100. : 10.;
      penalty              = prm.get_double("Penalty");
      friction_coefficient = prm.get_double("Friction coefficient");
      tangential_ratio     = prm.get_double("Tangential penalty ratio");
      segment_degree       = prm.get_integer("Segment quadrature degree");
    }

    double
    MortarCoupling::pair_penalty(const SurfaceFace &slave, const SurfaceFace &master) const
    {
      if (penalty > 0.)
        return penalty;
      return penalty_factor * std::min(slave.youngs_modulus, master.youngs_modulus) / slave.size;
    }

    void
    MortarCoupling::update_slave_faces(const SolidSystem<3> &system, const AffineConstraints<double> &constraints)
    {
      if (!initialized)
        {
          AssertThrow(system.fe.degree == 1,
                      ExcMessage("Mortar coupling '" + name +
                                 "': only Finite element degree = 1 (Q1 faces) is implemented."));
          // Slave faces of owned and ghost cells: a slave node owned here
          // needs every slave face around it (METHOD: weighted nodal gaps).
          slave_cells.clear();
          for (const auto &cell : system.dof_handler.active_cell_iterators())
            if (cell->is_locally_owned() || (type == Type::contact && cell->is_ghost()))
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() && slave_boundaries.count(cell->face(f)->boundary_id()))
                  slave_cells.emplace_back(cell, f);
        }
      slave_faces.resize(slave_cells.size());
      for (unsigned int i = 0; i < slave_cells.size(); ++i)
        slave_faces[i] = make_face(system, slave_cells[i].first, slave_cells[i].second, constraints,
                                   committed_offset);
    }

    void
    MortarCoupling::exchange_master_faces(const SolidSystem<3> &system, const AffineConstraints<double> &constraints)
    {
      const MPI_Comm     comm   = system.mpi_communicator;
      const unsigned int myrank = Utilities::MPI::this_mpi_process(comm);

      // One bounding box per rank around its slave faces' search boxes.
      std::array<double, 7> box{{0., 0., 0., 0., 0., 0., 0.}};
      for (unsigned int i = 0; i < slave_faces.size(); ++i)
        {
          const auto b = slave_faces[i].search_box().get_boundary_points();
          for (unsigned int d = 0; d < 3; ++d)
            {
              box[1 + d] = (i == 0) ? b.first[d] : std::min(box[1 + d], b.first[d]);
              box[4 + d] = (i == 0) ? b.second[d] : std::max(box[4 + d], b.second[d]);
            }
          box[0] = 1.;
        }
      const std::vector<std::array<double, 7>> boxes = Utilities::MPI::all_gather(comm, box);

      std::map<unsigned int, std::vector<double>> send;
      std::vector<SurfaceFace>                    own;
      for (const auto &cell : system.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() && master_boundaries.count(cell->face(f)->boundary_id()))
              {
                const SurfaceFace    face = make_face(system, cell, f, constraints, committed_offset);
                const BoundingBox<3> fb   = face.search_box();
                for (unsigned int q = 0; q < boxes.size(); ++q)
                  if (boxes[q][0] > 0. &&
                      boxes_meet(fb, BoundingBox<3>(std::make_pair(
                                       Point<3>(boxes[q][1], boxes[q][2], boxes[q][3]),
                                       Point<3>(boxes[q][4], boxes[q][5], boxes[q][6])))))
                    {
                      if (q == myrank)
                        own.push_back(face);
                      else
                        face.pack(send[q]);
                    }
              }
      const auto received = Utilities::MPI::some_to_some(comm, send);

      master_faces = std::move(own);
      for (const auto &r : received)
        for (std::size_t k = 0; k + SurfaceFace::n_doubles <= r.second.size(); k += SurfaceFace::n_doubles)
          {
            master_faces.emplace_back();
            master_faces.back().unpack(r.second.data() + k);
          }
      master_index.clear();
      for (unsigned int i = 0; i < master_faces.size(); ++i)
        master_index[master_faces[i].key()] = i;
    }

    bool
    MortarCoupling::prepare(const SolidSystem<3> &system, const AffineConstraints<double> &constraints)
    {
      if (!initialized && !keep_committed_offset)
        {
          TrilinosWrappers::MPI::Vector offset(system.locally_owned_dofs, system.mpi_communicator);
          offset = system.reference_shift;
          TrilinosWrappers::MPI::Vector u(system.locally_owned_dofs, system.mpi_communicator);
          u = system.solution;
          offset += u;
          committed_offset.reinit(system.locally_owned_dofs, system.locally_relevant_dofs,
                                  system.mpi_communicator);
          committed_offset = offset;
        }
      update_slave_faces(system, constraints);
      exchange_master_faces(system, constraints);
      if (!initialized)
        {
          const auto count = [&](const std::set<types::boundary_id> &ids) {
            unsigned int n = 0;
            for (const auto &cell : system.triangulation.active_cell_iterators())
              if (cell->is_locally_owned())
                for (const auto f : cell->face_indices())
                  n += (cell->face(f)->at_boundary() && ids.count(cell->face(f)->boundary_id())) ? 1 : 0;
            return Utilities::MPI::sum(n, system.mpi_communicator);
          };
          const auto list = [](const std::set<types::boundary_id> &ids) {
            std::string l;
            for (const auto id : ids)
              l += (l.empty() ? "" : ", ") + std::to_string(id);
            return l;
          };
          AssertThrow(count(slave_boundaries) > 0,
                      ExcMessage("Coupling '" + name + "': no boundary face of the mesh has one of the "
                                 "'Slave boundary ids' (" + list(slave_boundaries) + ")."));
          AssertThrow(count(master_boundaries) > 0,
                      ExcMessage("Coupling '" + name + "': no boundary face of the mesh has one of the "
                                 "'Master boundary ids' (" + list(master_boundaries) + ")."));
        }

      if (type == Type::tying)
        {
          if (!initialized)
            setup_tying();
          initialized           = true;
          keep_committed_offset = false;
          // Pairs are fixed; they change only if a master face is missing.
          const bool changed = pairs != previous_pairs;
          previous_pairs     = pairs;
          return changed;
        }
      initialized           = true;
      keep_committed_offset = false;

      // R-tree of the master faces' search boxes, queried by each slave face.
      std::vector<std::pair<BoundingBox<3>, unsigned int>> leaves;
      for (unsigned int i = 0; i < master_faces.size(); ++i)
        leaves.emplace_back(master_faces[i].search_box(), i);
      const auto tree = pack_rtree(leaves);
      pairs.clear();
      for (unsigned int s = 0; s < slave_faces.size(); ++s)
        {
          std::vector<std::pair<BoundingBox<3>, unsigned int>> hits;
          tree.query(boost::geometry::index::intersects(slave_faces[s].search_box()),
                     std::back_inserter(hits));
          bool has_owned_node = false;
          for (unsigned int v = 0; v < 4; ++v)
            has_owned_node |= system.locally_owned_dofs.is_element(slave_faces[s].dofs[3 * v]);
          if (!has_owned_node)
            continue;
          const auto fs = bilinear<double>(slave_faces[s].x);
          // The slave face grown by pair_growth about its centre: the same
          // auxiliary plane (centre and normal unchanged), its projection
          // scaled about the projected centre, so its overlap with a master
          // contains the slave face's own.
          std::array<Point<3>, 4> grown = slave_faces[s].x;
          Point<3>                centre;
          for (const auto &p : grown)
            centre += 0.25 * p;
          for (auto &p : grown)
            p = centre + pair_growth * (p - centre);
          const auto         fg = bilinear<double>(grown);
          const Tensor<1, 2> mid({0.5, 0.5});
          const auto         ns = fs.unit_normal(mid);
          for (const auto &h : hits)
            {
              const SurfaceFace &m = master_faces[h.second];
              if (m.body == slave_faces[s].body)
                continue;
              if (candidate_pair(fs, fg, ns, bilinear<double>(m.x), slave_faces[s].size))
                pairs.emplace(s, m.key());
            }
        }
      pair_list.assign(pairs.begin(), pairs.end());
      node_pairs.clear();
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        {
          const SurfaceFace &f = slave_faces[pair_list[k].first];
          for (unsigned int v = 0; v < 4; ++v)
            if (system.locally_owned_dofs.is_element(f.dofs[3 * v]))
              node_pairs[f.dofs[3 * v]].emplace_back(k, v);
        }
      // Keep the pattern as long as it covers the current pairs.
      bool changed = false;
      for (const auto &p : pairs)
        if (previous_pairs.count(p) == 0)
          {
            changed = true;
            break;
          }
      if (changed)
        previous_pairs = pairs;
      return changed;
    }

    void
    MortarCoupling::setup_tying()
    {
      tying_points.clear();
      pairs.clear();
      unprojected_pairs = 0;
      std::vector<std::pair<BoundingBox<3>, unsigned int>> leaves;
      for (unsigned int i = 0; i < master_faces.size(); ++i)
        leaves.emplace_back(master_faces[i].search_box(), i);
      const auto tree = pack_rtree(leaves);
      for (unsigned int s = 0; s < slave_faces.size(); ++s)
        {
          std::vector<std::pair<BoundingBox<3>, unsigned int>> hits;
          tree.query(boost::geometry::index::intersects(slave_faces[s].search_box()),
                     std::back_inserter(hits));
          const auto fs = bilinear<double>(slave_faces[s].x);
          for (const auto &h : hits)
            {
              const SurfaceFace &m = master_faces[h.second];
              if (m.body == slave_faces[s].body)
                continue;
              const auto         fm = bilinear<double>(m.x);
              const Tensor<1, 2> centre({0.5, 0.5});
              // Only faces that face each other are tied (not, e.g., the
              // graft's luminal face and a wire's side face).
              if (fs.unit_normal(centre) * fm.unit_normal(centre) >= 0.)
                continue;
              std::vector<MortarPoint<double>> pts;
              try
                {
                  pts = segment_integration_points(fs, fm, segment_degree);
                }
              catch (const std::exception &)
                {
                  // The slave's points do not project along its normal onto
                  // the master face (a face at a steep angle, far outside
                  // the slave face's reach): the faces are not in contact.
                  ++unprojected_pairs;
                  continue;
                }
              for (const auto &p : pts)
                {
                  TyingPoint t;
                  t.slave_face = s;
                  t.master_key = m.key();
                  t.slave_xi   = p.slave_xi;
                  t.master_xi  = p.master_xi;
                  t.weight     = p.weight;
                  t.offset     = fs.point(p.slave_xi) - fm.point(p.master_xi);
                  // Only surfaces in contact are tied: points whose offset is
                  // more than a tenth of the face size apart are not.
                  if (t.offset.norm() <= 0.1 * std::min(slave_faces[s].size, m.size))
                    tying_points.push_back(t);
                }
              if (!tying_points.empty() && tying_points.back().slave_face == s &&
                  tying_points.back().master_key == m.key())
                pairs.emplace(s, m.key());
            }
        }
    }

    void
    MortarCoupling::add_coupled_dofs(const SolidSystem<3> &, IndexSet &dofs) const
    {
      // The pattern is rebuilt from the current pairs.
      previous_pairs = pairs;
      std::vector<types::global_dof_index> d;
      for (const auto &p : pairs)
        {
          const auto &m = master_faces[master_index.at(p.second)];
          d.insert(d.end(), m.dofs.begin(), m.dofs.end());
        }
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      dofs.add_indices(d.begin(), d.end());
    }

    std::vector<types::global_dof_index>
    MortarCoupling::node_variables(const std::vector<std::pair<unsigned int, unsigned int>> &around) const
    {
      std::vector<types::global_dof_index> d;
      for (const auto &pa : around)
        {
          const auto &s = slave_faces[pair_list[pa.first].first];
          const auto &m = master_faces[master_index.at(pair_list[pa.first].second)];
          d.insert(d.end(), s.dofs.begin(), s.dofs.end());
          d.insert(d.end(), m.dofs.begin(), m.dofs.end());
        }
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      return d;
    }

    void
    MortarCoupling::add_sparsity_entries(const SolidSystem<3> &, TrilinosWrappers::SparsityPattern &sp) const
    {
      if (type == Type::tying)
        {
          for (const auto &p : pairs)
            {
              const auto &s = slave_faces[p.first];
              const auto &m = master_faces[master_index.at(p.second)];
              std::vector<types::global_dof_index> d(s.dofs.begin(), s.dofs.end());
              d.insert(d.end(), m.dofs.begin(), m.dofs.end());
              std::sort(d.begin(), d.end());
              for (const auto row : d)
                sp.add_entries(row, d.begin(), d.end(), true);
            }
          return;
        }
      // A node's pressure and friction traction couple every coordinate of
      // the pairs around it.
      for (const auto &node : node_pairs)
        {
          const auto d = node_variables(node.second);
          for (const auto row : d)
            sp.add_entries(row, d.begin(), d.end(), true);
        }
    }

    bool
    MortarCoupling::assemble(const SolidSystem<3> &,
                             const AffineConstraints<double> &,
                             const AffineConstraints<double> &,
                             TrilinosWrappers::SparseMatrix *matrix,
                             TrilinosWrappers::MPI::Vector & rhs,
                             TrilinosWrappers::MPI::Vector & residual)
    {
      contact_points.clear();
      std::array<types::global_dof_index, 24> dofs;
      std::array<bool, 24>                    constrained;
      std::array<double, 24>                  R;
      FullMatrix<double>                      K(24, 24);
      const auto                              gather = [&](const SurfaceFace &s, const SurfaceFace &m) {
        for (unsigned int i = 0; i < 12; ++i)
          {
            dofs[i]             = s.dofs[i];
            dofs[12 + i]        = m.dofs[i];
            constrained[i]      = s.constrained[i];
            constrained[12 + i] = m.constrained[i];
          }
      };

      if (type == Type::tying)
        {
          tying_normal_force = 0.;
          // Tying points are stored pair by pair.
          std::size_t k = 0;
          while (k < tying_points.size())
            {
              const TyingPoint & first = tying_points[k];
              const SurfaceFace &s     = slave_faces[first.slave_face];
              const auto         it    = master_index.find(first.master_key);
              AssertThrow(it != master_index.end(),
                          ExcMessage("Mortar tying '" + name +
                                     "': a tied master face is no longer near its slave face "
                                     "(the tied surfaces separated by more than a face size)."));
              const SurfaceFace &m   = master_faces[it->second];
              const double       eps = pair_penalty(s, m);
              gather(s, m);
              R.fill(0.);
              K = 0.;
              for (; k < tying_points.size() && tying_points[k].slave_face == first.slave_face &&
                     tying_points[k].master_key == first.master_key;
                   ++k)
                {
                  const TyingPoint &t  = tying_points[k];
                  const auto        Ns = shape(t.slave_xi), Nm = shape(t.master_xi);
                  std::array<double, 8> N;
                  for (unsigned int a = 0; a < 4; ++a)
                    {
                      N[a]     = Ns[a];
                      N[4 + a] = -Nm[a];
                    }
                  Tensor<1, 3> jump = -t.offset;
                  for (unsigned int a = 0; a < 4; ++a)
                    jump += Ns[a] * s.x[a] - Nm[a] * m.x[a];
                  // Normal tie force on the slave, -eps w jump along -n (n the
                  // slave's outward normal, towards the master): positive
                  // pushes the slave away from the master (compression).
                  tying_normal_force +=
                    eps * t.weight * (jump * bilinear<double>(s.x).unit_normal(t.slave_xi));
                  for (unsigned int a = 0; a < 8; ++a)
                    for (unsigned int d = 0; d < 3; ++d)
                      {
                        R[3 * a + d] += eps * t.weight * N[a] * jump[d];
                        for (unsigned int b = 0; b < 8; ++b)
                          K(3 * a + d, 3 * b + d) += eps * t.weight * N[a] * N[b];
                      }
                }
              distribute(dofs, constrained, R, &K, matrix, rhs, residual);
            }
          return true;
        }

      // Mortar integrals of every pair that overlaps, first in plain numbers:
      // many candidate pairs (neighbours in the search boxes) do not overlap,
      // and most slave nodes are open (a gap > 0): for those the contact law
      // adds nothing, so only the pairs around nodes that are closed, or
      // within a margin of it, are evaluated again with derivatives by the
      // pair's 24 coordinates (the expensive part). The AD pass decides
      // activity itself (node_contact()) from the same integrals, so the
      // margin only has to cover round-off between the two passes.
      std::vector<PairIntegrals<double>> plain(pair_list.size());
      unprojected_pairs = 0;
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        {
          const SurfaceFace &s = slave_faces[pair_list[k].first];
          const SurfaceFace &m = master_faces[master_index.at(pair_list[k].second)];
          const auto         fs = bilinear<double>(s.x), fm = bilinear<double>(m.x);
          // Only faces that face each other can touch.
          const Tensor<1, 2> centre({0.5, 0.5});
          if (fs.unit_normal(centre) * fm.unit_normal(centre) >= 0.)
            continue;
          try
            {
              pair_integrals(fs, fm, s.x_old, m.x_old, segment_degree, plain[k]);
            }
          catch (const std::exception &)
            {
              // A candidate pair whose integration points do not project
              // along the slave normal onto the master face (faces far
              // apart or at a steep angle, e.g. a crimped SG in a bent
              // neck when contact is switched on) has no mortar segment:
              // it does not touch. Faces that do touch project.
              plain[k]         = PairIntegrals<double>();
              plain[k].overlap = false;
              ++unprojected_pairs;
            }
        }
      std::vector<bool> needed(pair_list.size(), false);
      std::set<types::global_dof_index> closed_nodes;
      for (const auto &node : node_pairs)
        {
          double G = 0., A = 0., size = 0.;
          for (const auto &pa : node.second)
            if (plain[pa.first].overlap)
              {
                G += plain[pa.first].gap[pa.second];
                A += plain[pa.first].area[pa.second];
                size = slave_faces[pair_list[pa.first].first].size;
              }
          // node_contact()'s test is g <= 1e-10 size; the margin is 1e-6 size.
          if (A > 0. && G / A <= 1e-6 * size)
            {
              closed_nodes.insert(node.first);
              for (const auto &pa : node.second)
                needed[pa.first] = plain[pa.first].overlap;
            }
        }
      // Only the needed pairs get AD integrals (each is 160 numbers with 24
      // derivatives: allocating and zeroing them for every candidate cost
      // about a tenth of the contact assembly).
      std::vector<unsigned int> slot(pair_list.size(), numbers::invalid_unsigned_int);
      unsigned int              n_needed = 0;
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        if (needed[k])
          slot[k] = n_needed++;
      std::vector<PairIntegrals<PairAD>> ad_integrals(n_needed);
      const auto integrals = [&](const unsigned int k) -> PairIntegrals<PairAD> & {
        Assert(slot[k] != numbers::invalid_unsigned_int, ExcInternalError());
        return ad_integrals[slot[k]];
      };
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        if (needed[k])
          {
            const SurfaceFace &  s = slave_faces[pair_list[k].first];
            const SurfaceFace &  m = master_faces[master_index.at(pair_list[k].second)];
            BilinearFace<PairAD> as, am;
            for (unsigned int v = 0; v < 4; ++v)
              for (unsigned int d = 0; d < 3; ++d)
                {
                  as.x[v][d] = PairAD(24, 3 * v + d, s.x[v][d]);
                  am.x[v][d] = PairAD(24, 12 + 3 * v + d, m.x[v][d]);
                }
            try
              {
                pair_integrals(as, am, s.x_old, m.x_old, segment_degree, integrals(k));
              }
            catch (const std::exception &)
              {
                // Projected in plain numbers, not here (round-off at a steep angle): as above.
                integrals(k)         = PairIntegrals<PairAD>();
                integrals(k).overlap = false;
                ++unprojected_pairs;
              }
          }

      // The contact law at each owned slave node.
      std::vector<double>                  R_local;
      FullMatrix<double>                   K_local;
      std::vector<NodePair>                around;
      std::map<types::global_dof_index, unsigned int> position;
      for (const auto &node : node_pairs)
        {
          if (closed_nodes.count(node.first) == 0)
            continue; // open: nothing to add (node_contact() would return false)
          const auto V = node_variables(node.second);
          position.clear();
          for (unsigned int k = 0; k < V.size(); ++k)
            position[V[k]] = k;
          std::vector<bool> is_constrained(V.size(), false);
          around.clear();
          PairLaw law;
          law.eps_n            = std::numeric_limits<double>::max();
          law.mu               = friction_coefficient;
          law.segment_degree   = segment_degree;
          ContactPoint cp;
          for (const auto &pa : node.second)
            {
              if (!needed[pa.first] || !integrals(pa.first).overlap)
                continue;
              const SurfaceFace &s = slave_faces[pair_list[pa.first].first];
              const SurfaceFace &m = master_faces[master_index.at(pair_list[pa.first].second)];
              NodePair           np;
              np.integrals = &integrals(pa.first);
              np.a         = pa.second;
              for (unsigned int i = 0; i < 12; ++i)
                {
                  np.var[i]      = position.at(s.dofs[i]);
                  np.var[12 + i] = position.at(m.dofs[i]);
                  is_constrained[np.var[i]]      = s.constrained[i];
                  is_constrained[np.var[12 + i]] = m.constrained[i];
                }
              around.push_back(np);
              law.eps_n            = std::min(law.eps_n, pair_penalty(s, m));
              law.active_tolerance = 1e-10 * s.size;
              if (cp.areas.empty())
                {
                  cp.boundary = s.boundary;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      cp.dofs[d] = s.dofs[3 * pa.second + d];
                      cp.x[d]    = s.x[pa.second][d];
                    }
                }
              cp.areas.emplace_back(s.boundary, integrals(pa.first).area[pa.second].val());
            }
          if (around.empty())
            continue;
          law.eps_t = tangential_ratio * law.eps_n;
          Tensor<1, 3> h;
          if (history.size() > 0)
            for (unsigned int d = 0; d < 3; ++d)
              h[d] = history[cp.dofs[d]];
          R_local.assign(V.size(), 0.);
          K_local.reinit(V.size(), V.size());
          if (!node_contact(around, V.size(), h, law, R_local, matrix ? &K_local : nullptr, cp))
            continue;
          contact_points.push_back(cp);

          std::vector<types::global_dof_index> rows;
          std::vector<double>                  r, minus_r;
          for (unsigned int i = 0; i < V.size(); ++i)
            if (!is_constrained[i])
              {
                rows.push_back(V[i]);
                r.push_back(R_local[i]);
                minus_r.push_back(-R_local[i]);
                if (matrix)
                  matrix->add(V[i], V.size(), V.data(), &K_local(i, 0), true, true);
              }
          if (!rows.empty())
            {
              rhs.add(rows, minus_r);
              residual.add(rows, r);
            }
        }
      if (std::getenv("EVAR_CONTACT_DEBUG"))
        {
          unsigned int n_slip = 0;
          double       pmin = 1e300, pmax = -1e300;
          for (const auto &cp : contact_points)
            {
              n_slip += cp.slip;
              pmin = std::min(pmin, cp.pressure);
              pmax = std::max(pmax, cp.pressure);
            }
          std::cerr << "      [contact debug] active " << contact_points.size() << " slip " << n_slip
                    << " p in [" << pmin << ", " << pmax << "]" << std::endl;
        }
      return true;
    }

    void
    MortarCoupling::commit_step(const SolidSystem<3> &system)
    {
      const MPI_Comm comm = system.mpi_communicator;
      {
        TrilinosWrappers::MPI::Vector offset(system.locally_owned_dofs, comm), u(system.locally_owned_dofs, comm);
        offset = system.reference_shift;
        u      = system.solution;
        offset += u;
        committed_offset = offset;
      }
      if (type != Type::contact || friction_coefficient == 0.)
        return;
      // Nodal history: the tangential traction of the converged step at the
      // owned slave nodes (zero where not in contact).
      TrilinosWrappers::MPI::Vector h(system.locally_owned_dofs, comm);
      for (const auto &cp : contact_points)
        for (unsigned int d = 0; d < 3; ++d)
          h[cp.dofs[d]] = cp.tangential[d];
      h.compress(VectorOperation::insert);
      history.reinit(system.locally_owned_dofs, system.locally_relevant_dofs, comm);
      history = h;
    }

    void
    MortarCoupling::save_checkpoint(CheckpointOut &out) const
    {
      out.write(initialized);
      for (const auto *v : {&committed_offset, &history})
        {
          const bool present = v->size() > 0;
          out.write(present);
          if (present)
            out.write_vector(*v);
        }
    }

    void
    MortarCoupling::load_checkpoint(CheckpointIn &in)
    {
      // Set up in the checkpoint's run: if not yet here (a contact switched
      // on inside a stage, which a restart does not replay), the next
      // prepare() collects the slave faces but keeps the committed offset.
      // A tying's pairs are set up from the state of its first prepare(), a
      // stage start, which the restart replays.
      const bool was_initialized = in.read<bool>();
      AssertThrow(!was_initialized || initialized || type == Type::contact,
                  ExcMessage("Coupling '" + name + "': a mortar tying first switched on inside a stage cannot be "
                             "restarted (its pairs depend on the state at that moment)."));
      for (auto *v : {&committed_offset, &history})
        {
          const bool present = in.read<bool>();
          v->clear();
          if (present)
            in.read_vector(*v); // ghosted: owned and locally relevant dofs
        }
      if (!was_initialized)
        initialized = false;
      keep_committed_offset = was_initialized && !initialized;
    }

    void
    MortarCoupling::nodal_fields(const SolidSystem<3> &          system,
                                 TrilinosWrappers::MPI::Vector &traction,
                                 TrilinosWrappers::MPI::Vector &state) const
    {
      const MPI_Comm                comm = system.mpi_communicator;
      TrilinosWrappers::MPI::Vector t(system.locally_owned_dofs, comm), s(system.locally_owned_dofs, comm);
      for (const auto &cp : contact_points)
        {
          for (unsigned int d = 0; d < 3; ++d)
            t[cp.dofs[d]] = -cp.pressure * cp.normal[d] + cp.tangential[d];
          s[cp.dofs[0]] = cp.gap;
          s[cp.dofs[1]] = cp.pressure;
          s[cp.dofs[2]] = cp.slip ? 1. : 0.;
        }
      t.compress(VectorOperation::insert);
      s.compress(VectorOperation::insert);
      traction.reinit(system.locally_owned_dofs, system.locally_relevant_dofs, comm);
      state.reinit(system.locally_owned_dofs, system.locally_relevant_dofs, comm);
      traction = t;
      state    = s;
    }

    void
    MortarCoupling::output_fields(const SolidSystem<3> &system, std::vector<OutputField> &fields) const
    {
      if (type != Type::contact)
        return;
      OutputField traction, state;
      nodal_fields(system, traction.values, state.values);
      std::string name = this->name.empty() ? "contact" : this->name;
      std::replace(name.begin(), name.end(), ' ', '_');
      traction.component_names = std::vector<std::string>(3, name + "_traction");
      state.component_names    = {name + "_gap", name + "_pressure", name + "_slip"};
      fields.push_back(std::move(traction));
      fields.push_back(std::move(state));
    }

    double
    MortarCoupling::normal_force(const std::set<types::boundary_id> &ids, const MPI_Comm comm) const
    {
      if (type == Type::tying)
        return Utilities::MPI::sum(tying_normal_force, comm);
      double f = 0.;
      for (const auto &cp : contact_points)
        for (const auto &a : cp.areas)
          if (ids.empty() || ids.count(a.first))
            f += cp.pressure * a.second;
      return Utilities::MPI::sum(f, comm);
    }

    double
    MortarCoupling::largest_normal_pressure(const SolidSystem<3> &system, const std::set<types::boundary_id> &ids) const
    {
      double p = 0.;
      if (type == Type::contact)
        for (const auto &cp : contact_points)
          for (const auto &a : cp.areas)
            if ((ids.empty() || ids.count(a.first)) && a.second > 0.)
              p = std::max(p, cp.pressure);
      return Utilities::MPI::max(p, system.mpi_communicator);
    }

    double
    MortarCoupling::contact_area(const SolidSystem<3> &system, const std::set<types::boundary_id> &ids) const
    {
      double area = 0.;
      if (type == Type::contact)
        for (const auto &cp : contact_points)
          if (cp.pressure > 0.)
            for (const auto &a : cp.areas)
              if (ids.empty() || ids.count(a.first))
                area += a.second;
      return Utilities::MPI::sum(area, system.mpi_communicator);
    }

    Tensor<1, 3>
    MortarCoupling::total_force(const std::set<types::boundary_id> &ids, const MPI_Comm comm) const
    {
      // The contact force on the slave: sum_j (-p_j int N_j n dA + t_j A_j),
      // exactly the negative of the slave rows of the residual (for a node
      // in a region, its share of A_j in the region).
      Tensor<1, 3> f;
      for (const auto &cp : contact_points)
        {
          double share = 0.;
          for (const auto &a : cp.areas)
            if (ids.empty() || ids.count(a.first))
              share += a.second;
          if (cp.weight > 0.)
            f += (share / cp.weight) * (-cp.pressure * cp.weighted_normal + cp.weight * cp.tangential);
        }
      return Utilities::MPI::sum(f, comm);
    }

    double
    MortarCoupling::max_penetration(const MPI_Comm comm) const
    {
      double g = 0.;
      for (const auto &cp : contact_points)
        g = std::max(g, -cp.gap);
      return Utilities::MPI::max(g, comm);
    }

    void
    MortarCoupling::add_results(const SolidSystem<3> &system, std::vector<std::pair<std::string, double>> &results) const
    {
      const MPI_Comm comm = system.mpi_communicator;
      if (type == Type::tying)
        return;
      unsigned int n_slip = 0;
      for (const auto &cp : contact_points)
        n_slip += cp.slip ? 1 : 0;
      results.emplace_back("active_nodes", Utilities::MPI::sum(contact_points.size(), comm));
      results.emplace_back("slipping_nodes", Utilities::MPI::sum(n_slip, comm));
      results.emplace_back("max_penetration", max_penetration(comm));
      results.emplace_back("normal_force", normal_force({}, comm));
    }

    std::string
    MortarCoupling::report(const SolidSystem<3> &system) const
    {
      const MPI_Comm comm = system.mpi_communicator;
      std::ostringstream out;
      out << std::setprecision(12);
      if (type == Type::tying)
        {
          out << "tying, " << Utilities::MPI::sum(tying_points.size(), comm) << " mortar points";
          const unsigned int n_unprojected = Utilities::MPI::sum(unprojected_pairs, comm);
          if (n_unprojected > 0)
            out << "; " << n_unprojected << " facing pairs did not project (not tied)";
          return out.str();
        }
      unsigned int n_slip = 0;
      for (const auto &cp : contact_points)
        n_slip += cp.slip ? 1 : 0;
      out << "contact, " << Utilities::MPI::sum(contact_points.size(), comm) << " active points ("
          << Utilities::MPI::sum(n_slip, comm) << " slipping), max penetration "
          << max_penetration(comm) << " mm, normal force " << normal_force({}, comm) << " N";
      const unsigned int n_unprojected = Utilities::MPI::sum(unprojected_pairs, comm);
      if (n_unprojected > 0)
        out << "; " << n_unprojected << " candidate pairs did not project (not touching)";
      return out.str();
    }

    namespace
    {
      /** Mortar tying (METHOD (E3)). */
      class MortarTying : public MortarCoupling
      {
      public:
        MortarTying()
        {
          type = Type::tying;
        }
      };

      /** Frictional mortar contact (METHOD (E4), (E5)). */
      class MortarContact : public MortarCoupling
      {
      public:
        MortarContact()
        {
          type = Type::contact;
        }
      };
    } // namespace

    EVAR_REGISTER_COUPLING(MortarTying,
                           "mortar tying",
                           "Tying of slave and master current positions by a penalty on the mortar integral "
                           "(METHOD (E3)): stent exterior to graft luminal surface.")
    EVAR_REGISTER_COUPLING(MortarContact,
                           "mortar contact",
                           "Frictional contact of the slave surface against the master surface, nodal mortar "
                           "penalty with Coulomb friction (METHOD (E4), (E5)): graft outer against vessel lumen.")
  } // namespace contact
} // namespace evar
