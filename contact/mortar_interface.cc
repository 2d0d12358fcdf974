// The mortar interface shared by mortar tying and mortar contact
// (contact/mortar_interface.h): surfaces, faces, search, master exchange,
// penalty scaling, committed configuration.
#include <deal.II/base/mpi.h>

#include <deal.II/numerics/rtree.h>

#include <contact/mortar_interface.h>
#include <modules/core/checkpoint.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>

#include <algorithm>
#include <cmath>

namespace evar
{
  namespace contact
  {
    namespace
    {
      /** Young's modulus of the small-strain limit of a body's law. */
      double
      youngs_modulus(const MaterialLaw<3>         &law,
                     const MaterialPointFields<3> &fields)
      {
        const double G = law.reference_shear_modulus(fields);
        const double K = law.reference_bulk_modulus(fields);
        return 9. * K * G / (3. * K + G);
      }

      bool
      boxes_meet(const BoundingBox<3> &a, const BoundingBox<3> &b)
      {
        for (unsigned int d = 0; d < 3; ++d)
          if (a.get_boundary_points().second[d] <
                b.get_boundary_points().first[d] ||
              b.get_boundary_points().second[d] <
                a.get_boundary_points().first[d])
            return false;
        return true;
      }

      /**
       * The face of a cell as a SurfaceFace at the system's current state,
       * vertices ordered so that (t0 x t1) points out of the cell.
       */
      SurfaceFace
      make_face(const SolidSystem<3>                               &system,
                const typename DoFHandler<3>::active_cell_iterator &cell,
                const unsigned int                                  f,
                const AffineConstraints<double>                    &constraints,
                const TrilinosWrappers::MPI::Vector &committed_offset)
      {
        SurfaceFace sf;
        const auto  face = cell->face(f);
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int d = 0; d < 3; ++d)
            {
              const auto dof     = face->vertex_dof_index(v, d);
              sf.dofs[3 * v + d] = dof;
              sf.X[v][d]     = face->vertex(v)[d] + system.reference_shift[dof];
              sf.x[v][d]     = sf.X[v][d] + system.solution[dof];
              sf.x_old[v][d] = committed_offset.size() > 0 ?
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
        const Point<3> face_centre =
          0.25 * (sf.X[0] + sf.X[1] + sf.X[2] + sf.X[3]);
        const Tensor<1, 3> t0 =
          0.5 * ((sf.X[1] - sf.X[0]) + (sf.X[3] - sf.X[2]));
        const Tensor<1, 3> t1 =
          0.5 * ((sf.X[2] - sf.X[0]) + (sf.X[3] - sf.X[1]));
        const Tensor<1, 3> n = cross_product_3d(t0, t1);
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
        sf.youngs_modulus =
          youngs_modulus(*system.body(cell->material_id()).law,
                         MaterialPointFields<3>());
        return sf;
      }
    } // namespace

    std::array<types::global_dof_index, 4>
    SurfaceFace::key() const
    {
      std::array<types::global_dof_index, 4> k{
        {dofs[0], dofs[3], dofs[6], dofs[9]}};
      std::sort(k.begin(), k.end());
      return k;
    }

    BoundingBox<3>
    SurfaceFace::search_box(const double growth) const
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
          lo[d] -= growth * diameter;
          hi[d] += growth * diameter;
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

    void
    MortarInterface::declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Slave surface",
        "",
        Patterns::Anything(),
        "Boundary ids or surface names of the slave surface (e.g. 'graft luminal' for "
        "tying, 'graft outer' for contact). Surface names:\n" +
          surface_names_documentation());
      prm.declare_entry(
        "Master surface",
        "",
        Patterns::Anything(),
        "Boundary ids or surface names of the master surface (e.g. 'stent exterior', "
        "'vessel lumen').");
      prm.declare_entry(
        "Penalty factor",
        "0",
        Patterns::Double(0.),
        "Penalty eps = factor x E_min / h, E_min the smaller small-strain Young's "
        "modulus of the two bodies, h the slave face size (sqrt of its area). "
        "Dimensionless; the penetration (tying: the jump) is about p h / (factor "
        "E_min), the largest is reported every step. 0: the coupling's default, 10 "
        "for contact, 100 for tying (bilateral and linear, so a stiffer penalty costs no "
        "Newton iterations).");
      prm.declare_entry(
        "Penalty",
        "0",
        Patterns::Double(0.),
        "If > 0: the normal (and tying) penalty in MPa/mm, instead of the scaled one.");
      prm.declare_entry(
        "Segment quadrature degree",
        "4",
        Patterns::Selection("2|4|6"),
        "Polynomial degree integrated exactly on each mortar segment triangle.");
    }

    void
    MortarInterface::parse_parameters(ParameterHandler &prm)
    {
      slave_boundaries =
        parse_surfaces(prm.get("Slave surface"), "Coupling/Slave surface");
      master_boundaries =
        parse_surfaces(prm.get("Master surface"), "Coupling/Master surface");
      AssertThrow(
        !slave_boundaries.empty() && !master_boundaries.empty(),
        ExcMessage(
          "Coupling: 'Slave surface' and 'Master surface' must not be empty."));
      for (const auto id : slave_boundaries)
        AssertThrow(master_boundaries.count(id) == 0,
                    ExcMessage("Coupling: boundary id " + std::to_string(id) +
                               " is both slave and master."));
      penalty_factor = prm.get_double("Penalty factor");
      if (penalty_factor == 0.)
        penalty_factor = default_penalty_factor();
      penalty        = prm.get_double("Penalty");
      segment_degree = prm.get_integer("Segment quadrature degree");
    }

    double
    MortarInterface::pair_penalty(const SurfaceFace &slave,
                                  const SurfaceFace &master) const
    {
      if (penalty > 0.)
        return penalty;
      return penalty_factor *
             std::min(slave.youngs_modulus, master.youngs_modulus) / slave.size;
    }

    void
    MortarInterface::update_slave_faces(
      const SolidSystem<3>            &system,
      const AffineConstraints<double> &constraints)
    {
      if (!initialized)
        {
          AssertThrow(
            system.fe.degree == 1,
            ExcMessage(
              "Mortar coupling '" + name +
              "': only Finite element degree = 1 (Q1 faces) is implemented."));
          // Slave faces of owned and ghost cells: a slave node owned here
          // needs every slave face around it (METHOD: weighted nodal gaps).
          slave_cells.clear();
          for (const auto &cell : system.dof_handler.active_cell_iterators())
            if (cell->is_locally_owned() ||
                (uses_ghost_slave_faces() && cell->is_ghost()))
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() &&
                    slave_boundaries.count(cell->face(f)->boundary_id()))
                  slave_cells.emplace_back(cell, f);
        }
      slave_faces.resize(slave_cells.size());
      for (unsigned int i = 0; i < slave_cells.size(); ++i)
        slave_faces[i] = make_face(system,
                                   slave_cells[i].first,
                                   slave_cells[i].second,
                                   constraints,
                                   committed_offset);
    }

    void
    MortarInterface::exchange_master_faces(
      const SolidSystem<3>            &system,
      const AffineConstraints<double> &constraints)
    {
      const MPI_Comm     comm   = system.mpi_communicator;
      const unsigned int myrank = Utilities::MPI::this_mpi_process(comm);

      // One bounding box per rank around its slave faces' search boxes.
      std::array<double, 7> box{{0., 0., 0., 0., 0., 0., 0.}};
      for (unsigned int i = 0; i < slave_faces.size(); ++i)
        {
          const auto b =
            slave_faces[i].search_box(exchange_growth).get_boundary_points();
          for (unsigned int d = 0; d < 3; ++d)
            {
              box[1 + d] =
                (i == 0) ? b.first[d] : std::min(box[1 + d], b.first[d]);
              box[4 + d] =
                (i == 0) ? b.second[d] : std::max(box[4 + d], b.second[d]);
            }
          box[0] = 1.;
        }
      const std::vector<std::array<double, 7>> boxes =
        Utilities::MPI::all_gather(comm, box);

      std::map<unsigned int, std::vector<double>> send;
      std::vector<SurfaceFace>                    own;
      for (const auto &cell : system.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                master_boundaries.count(cell->face(f)->boundary_id()))
              {
                const SurfaceFace face =
                  make_face(system, cell, f, constraints, committed_offset);
                const BoundingBox<3> fb = face.search_box();
                for (unsigned int q = 0; q < boxes.size(); ++q)
                  if (boxes[q][0] > 0. &&
                      boxes_meet(
                        fb,
                        BoundingBox<3>(std::make_pair(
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
        for (std::size_t k = 0; k + SurfaceFace::n_doubles <= r.second.size();
             k += SurfaceFace::n_doubles)
          {
            master_faces.emplace_back();
            master_faces.back().unpack(r.second.data() + k);
          }
      master_index.clear();
      for (unsigned int i = 0; i < master_faces.size(); ++i)
        master_index[master_faces[i].key()] = i;
    }

    bool
    MortarInterface::prepare(const SolidSystem<3>            &system,
                             const AffineConstraints<double> &constraints)
    {
      if (!initialized && !keep_committed_offset)
        {
          TrilinosWrappers::MPI::Vector offset(system.locally_owned_dofs,
                                               system.mpi_communicator);
          offset = system.reference_shift;
          TrilinosWrappers::MPI::Vector u(system.locally_owned_dofs,
                                          system.mpi_communicator);
          u = system.solution;
          offset += u;
          committed_offset.reinit(system.locally_owned_dofs,
                                  system.locally_relevant_dofs,
                                  system.mpi_communicator);
          committed_offset = offset;
        }
      update_slave_faces(system, constraints);
      exchange_master_faces(system, constraints);
      if (!initialized)
        {
          const auto count = [&](const std::set<types::boundary_id> &ids) {
            unsigned int n = 0;
            for (const auto &cell :
                 system.triangulation.active_cell_iterators())
              if (cell->is_locally_owned())
                for (const auto f : cell->face_indices())
                  n += (cell->face(f)->at_boundary() &&
                        ids.count(cell->face(f)->boundary_id())) ?
                         1 :
                         0;
            return Utilities::MPI::sum(n, system.mpi_communicator);
          };
          const auto list = [](const std::set<types::boundary_id> &ids) {
            std::string l;
            for (const auto id : ids)
              l += (l.empty() ? "" : ", ") + std::to_string(id);
            return l;
          };
          AssertThrow(count(slave_boundaries) > 0,
                      ExcMessage(
                        "Coupling '" + name +
                        "': no boundary face of the mesh has one of the "
                        "'Slave boundary ids' (" +
                        list(slave_boundaries) + ")."));
          AssertThrow(count(master_boundaries) > 0,
                      ExcMessage(
                        "Coupling '" + name +
                        "': no boundary face of the mesh has one of the "
                        "'Master boundary ids' (" +
                        list(master_boundaries) + ")."));
        }

      const bool first      = !initialized;
      initialized           = true;
      keep_committed_offset = false;
      return update_pairs(system, first);
    }

    void
    MortarInterface::add_coupled_dofs(const SolidSystem<3> &,
                                      IndexSet &dofs) const
    {
      // The pattern is rebuilt from the current pairs and the coupling's
      // margin (previous_pairs, set by update_pairs()), of those the master
      // faces of which this rank knows now.
      previous_pairs.insert(pairs.begin(), pairs.end());
      for (auto p = previous_pairs.begin(); p != previous_pairs.end();)
        if (master_index.count(p->second) == 0)
          p = previous_pairs.erase(p);
        else
          ++p;
      std::vector<types::global_dof_index> d;
      for (const auto &p : previous_pairs)
        {
          const auto &m = master_faces[master_index.at(p.second)];
          d.insert(d.end(), m.dofs.begin(), m.dofs.end());
        }
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      dofs.add_indices(d.begin(), d.end());
    }

    void
    MortarInterface::commit_step(const SolidSystem<3> &system)
    {
      const MPI_Comm comm = system.mpi_communicator;
      {
        TrilinosWrappers::MPI::Vector offset(system.locally_owned_dofs, comm),
          u(system.locally_owned_dofs, comm);
        offset = system.reference_shift;
        u      = system.solution;
        offset += u;
        committed_offset = offset;
      }
    }

    void
    MortarInterface::save_checkpoint(CheckpointOut &out) const
    {
      out.write(initialized);
      const bool present = committed_offset.size() > 0;
      out.write(present);
      if (present)
        out.write_vector(committed_offset);
    }

    void
    MortarInterface::load_checkpoint(CheckpointIn &in)
    {
      // Set up in the checkpoint's run: if not yet here (a contact switched
      // on inside a stage, which a restart does not replay), the next
      // prepare() collects the slave faces but keeps the committed offset.
      // A tying's pairs are set up from the state of its first prepare(), a
      // stage start, which the restart replays.
      const bool was_initialized = in.read<bool>();
      AssertThrow(
        !was_initialized || initialized || can_set_up_after_restart(),
        ExcMessage(
          "Coupling '" + name +
          "': a mortar tying first switched on inside a stage cannot be "
          "restarted (its pairs depend on the state at that moment)."));
      const bool present = in.read<bool>();
      committed_offset.clear();
      if (present)
        in.read_vector(
          committed_offset); // ghosted: owned and locally relevant dofs
      if (!was_initialized)
        initialized = false;
      keep_committed_offset = was_initialized && !initialized;
    }

    void
    MortarInterface::distribute(
      const std::array<types::global_dof_index, 24> &dofs,
      const std::array<bool, 24>                    &constrained,
      const std::array<double, 24>                  &R,
      const FullMatrix<double>                      *K,
      TrilinosWrappers::SparseMatrix                *matrix,
      TrilinosWrappers::MPI::Vector                 &rhs,
      TrilinosWrappers::MPI::Vector                 &residual)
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
  } // namespace contact
} // namespace evar
