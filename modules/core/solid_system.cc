#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/grid/tria_description.h>

#include <deal.II/lac/sparsity_tools.h>

#include <modules/core/checkpoint.h>
#include <modules/core/solid_system.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace evar
{
  namespace
  {
    /** The additional information of a deal.II exception (no file, line or
     * stack), else what(). */
    std::string
    short_message(const std::exception &e)
    {
      if (const auto *d = dynamic_cast<const ExceptionBase *>(&e))
        {
          std::ostringstream out;
          d->print_info(out);
          std::string text = out.str();
          std::replace(text.begin(), text.end(), '\n', ' ');
          return text;
        }
      return e.what();
    }
  } // namespace

  template <int dim>
  SolidSystem<dim>::SolidSystem(const MPI_Comm comm, const unsigned int degree)
    : mpi_communicator(comm)
    , triangulation(comm)
    , fe(FE_Q<dim>(degree), dim)
    , dof_handler(triangulation)
    , quadrature(degree + 1)
    , face_quadrature(degree + 1)
  {}

  template <int dim>
  void
  SolidSystem<dim>::add_body(Body<dim> b)
  {
    AssertThrow(bodies.count(b.id) == 0,
                ExcMessage("Two bodies have material id " +
                           std::to_string(b.id) + "."));
    bodies.emplace(b.id, std::move(b));
  }

  template <int dim>
  void
  SolidSystem<dim>::create_triangulation(Triangulation<dim> &serial)
  {
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    // One Hilbert curve through the centres of all cells, so that the parts
    // of bodies that overlap (stent and graft) tend to fall on the same rank.
    std::vector<Point<dim>> centres;
    for (const auto &cell : serial.active_cell_iterators())
      centres.push_back(cell->center());
    const auto hilbert =
      Utilities::inverse_Hilbert_space_filling_curve(centres, 21);
    std::map<types::material_id, std::vector<unsigned int>> by_body;
    for (const auto &cell : serial.active_cell_iterators())
      by_body[cell->material_id()].push_back(cell->active_cell_index());
    std::vector<unsigned int> owner(serial.n_active_cells(), 0);
    for (auto &b : by_body)
      {
        auto &cells = b.second;
        std::stable_sort(cells.begin(),
                         cells.end(),
                         [&](const unsigned int a, const unsigned int c) {
                           return hilbert[a] < hilbert[c];
                         });
        for (unsigned int k = 0; k < cells.size(); ++k)
          owner[cells[k]] = static_cast<unsigned int>(
            (static_cast<std::uint64_t>(k) * n_ranks) / cells.size());
      }
    for (const auto &cell : serial.active_cell_iterators())
      cell->set_subdomain_id(owner[cell->active_cell_index()]);
    triangulation.create_triangulation(
      TriangulationDescription::Utilities::
        create_description_from_triangulation(serial, mpi_communicator));
    // A face of a ghost cell at the edge of this rank's piece is a boundary
    // face here, with the default boundary id 0: it gets
    // ghost_layer_boundary_id unless it is a boundary face of the mesh (the
    // serial cell's face with the same centre).
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_ghost())
        {
          const auto serial_cell = serial.create_cell_iterator(cell->id());
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const Point<dim> c           = cell->face(f)->center();
                bool             of_the_mesh = false;
                for (const auto g : serial_cell->face_indices())
                  if (serial_cell->face(g)->center().distance(c) <
                      1e-10 * cell->diameter())
                    of_the_mesh = serial_cell->face(g)->at_boundary();
                if (!of_the_mesh)
                  cell->face(f)->set_boundary_id(ghost_layer_boundary_id);
              }
        }
  }

  template <int dim>
  const Body<dim> &
  SolidSystem<dim>::body(const types::material_id id) const
  {
    const auto it = bodies.find(id);
    AssertThrow(
      it != bodies.end(),
      ExcMessage(
        "The mesh has cells with material id " + std::to_string(id) +
        " but no body declares that id ('Material id' in a 'Body' subsection)."));
    return it->second;
  }

  template <int dim>
  void
  SolidSystem<dim>::setup()
  {
    // Every material id in the mesh must belong to a body.
    std::set<types::material_id> ids;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        ids.insert(cell->material_id());
    for (const auto id : ids)
      (void)body(id);

    dof_handler.distribute_dofs(fe);
    locally_owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant_dofs);

    solution.reinit(locally_owned_dofs,
                    locally_relevant_dofs,
                    mpi_communicator);
    reference_shift.reinit(locally_owned_dofs,
                           locally_relevant_dofs,
                           mpi_communicator);
    prestress_displacement.reinit(locally_owned_dofs,
                                  locally_relevant_dofs,
                                  mpi_communicator);
    mapping =
      std::make_unique<MappingQEulerian<dim, TrilinosWrappers::MPI::Vector>>(
        fe.degree, dof_handler, reference_shift);

    for (auto &b : bodies)
      b.second.kernel->initialize(*mapping, fe, quadrature);

    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        quadrature_point_states.initialize(cell, quadrature.size());

    build_node_table();
    // Couplings' prepare() may need the node table and the mapping.
    for (const auto &c : couplings)
      if (c->active)
        c->prepare(*this, AffineConstraints<double>());
    rebuild_pattern();
  }

  template <int dim>
  void
  SolidSystem<dim>::rebuild_pattern()
  {
    coupled_dofs = locally_relevant_dofs;
    for (const auto &c : couplings)
      if (c->active)
        c->add_coupled_dofs(*this, coupled_dofs);
    coupled_dofs.compress();

    // The pattern does not depend on which dofs are constrained (deployment
    // releases constraints step by step); rows of other ranks' dofs that
    // this rank touches are writable (couplings across partitions).
    TrilinosWrappers::SparsityPattern sp(locally_owned_dofs,
                                         locally_owned_dofs,
                                         coupled_dofs,
                                         mpi_communicator);
    DoFTools::make_sparsity_pattern(dof_handler,
                                    sp,
                                    AffineConstraints<double>(),
                                    true,
                                    Utilities::MPI::this_mpi_process(
                                      mpi_communicator));
    for (const auto &c : couplings)
      if (c->active)
        c->add_sparsity_entries(*this, sp);
    sp.compress();
    system_matrix.reinit(sp);
    ++pattern_generation;
    system_rhs.reinit(locally_owned_dofs, coupled_dofs, mpi_communicator, true);
    residual.reinit(locally_owned_dofs, coupled_dofs, mpi_communicator, true);
  }

  template <int dim>
  void
  SolidSystem<dim>::commit_couplings()
  {
    for (const auto &c : couplings)
      if (c->active)
        c->commit_step(*this);
  }

  template <int dim>
  const Coupling<dim> *
  SolidSystem<dim>::find_coupling(const std::string &name) const
  {
    for (const auto &c : couplings)
      if (c->name == name)
        return c.get();
    return nullptr;
  }

  template <int dim>
  void
  SolidSystem<dim>::set_coupling_active(const std::string &name,
                                        const bool         active)
  {
    Coupling<dim> *coupling = nullptr;
    std::string    names;
    for (const auto &c : couplings)
      {
        names += (names.empty() ? "" : ", ") + c->name;
        if (c->name == name)
          coupling = c.get();
      }
    AssertThrow(coupling != nullptr,
                ExcMessage(
                  "There is no coupling '" + name + "'; the couplings are: " +
                  (names.empty() ? std::string("none") : names) + "."));
    if (coupling->active == active)
      return;
    coupling->active = active;
    if (active)
      {
        coupling->activate(*this);
        coupling->prepare(*this, AffineConstraints<double>());
      }
    rebuild_pattern();
  }

  template <int dim>
  typename SolidSystem<dim>::Snapshot
  SolidSystem<dim>::snapshot() const
  {
    Snapshot s;
    s.solution               = solution;
    s.reference_shift        = reference_shift;
    s.prestress_displacement = prestress_displacement;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &state : quadrature_point_states.get_data(cell))
          s.prestress_deformation_gradients.push_back(
            state->prestress_deformation_gradient);
    s.kernel_states = kernel_states();
    for (const auto &c : couplings)
      s.coupling_states.push_back(c->save_state());
    return s;
  }

  template <int dim>
  std::map<types::material_id, std::any>
  SolidSystem<dim>::kernel_states() const
  {
    std::map<types::material_id, std::any> states;
    for (const auto &b : bodies)
      states[b.first] = b.second.kernel->save_state();
    return states;
  }

  template <int dim>
  void
  SolidSystem<dim>::restore_kernel_states(
    const std::map<types::material_id, std::any> &states)
  {
    for (auto &b : bodies)
      b.second.kernel->restore_state(states.at(b.first));
  }

  template <int dim>
  void
  SolidSystem<dim>::restore(const Snapshot &s)
  {
    solution               = s.solution;
    reference_shift        = s.reference_shift;
    prestress_displacement = s.prestress_displacement;
    std::size_t k          = 0;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &state : quadrature_point_states.get_data(cell))
          state->prestress_deformation_gradient =
            s.prestress_deformation_gradients.at(k++);
    restore_kernel_states(s.kernel_states);
    for (unsigned int i = 0; i < couplings.size(); ++i)
      couplings[i]->restore_state(s.coupling_states.at(i));
  }

  template <int dim>
  void
  SolidSystem<dim>::save_checkpoint(CheckpointOut &out) const
  {
    out.write_vector(solution);
    out.write_vector(reference_shift);
    out.write_vector(prestress_displacement);
    std::map<CellId, std::vector<Tensor<2, dim>>> F_p;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          auto &f = F_p[cell->id()];
          for (const auto &state : quadrature_point_states.get_data(cell))
            f.push_back(state->prestress_deformation_gradient);
        }
    out.write_cell_map(F_p);
    out.write(static_cast<unsigned int>(bodies.size()));
    for (const auto &b : bodies)
      {
        out.write(static_cast<unsigned int>(b.first));
        b.second.kernel->save_checkpoint(out);
      }
    out.write(static_cast<unsigned int>(couplings.size()));
    for (const auto &c : couplings)
      {
        out.write(c->name);
        out.write(c->active);
        c->save_checkpoint(out);
      }
  }

  template <int dim>
  void
  SolidSystem<dim>::load_checkpoint(CheckpointIn &in)
  {
    in.read_vector(solution);
    in.read_vector(reference_shift);
    in.read_vector(prestress_displacement);
    std::map<CellId, std::vector<Tensor<2, dim>>> F_p;
    in.read_cell_map(F_p);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto it = F_p.find(cell->id());
          AssertThrow(
            it != F_p.end(),
            ExcMessage("The checkpoint has no quadrature-point state of cell " +
                       cell->id().to_string() + "."));
          const auto states = quadrature_point_states.get_data(cell);
          AssertThrow(it->second.size() == states.size(),
                      ExcMessage(
                        "The checkpoint has another quadrature rule."));
          for (unsigned int q = 0; q < states.size(); ++q)
            states[q]->prestress_deformation_gradient = it->second[q];
        }
    AssertThrow(in.read<unsigned int>() == bodies.size(),
                ExcMessage("The checkpoint has other bodies."));
    for (auto &b : bodies)
      {
        AssertThrow(in.read<unsigned int>() == b.first,
                    ExcMessage("The checkpoint has other bodies."));
        b.second.kernel->load_checkpoint(in);
      }
    AssertThrow(in.read<unsigned int>() == couplings.size(),
                ExcMessage("The checkpoint has other couplings."));
    for (auto &c : couplings)
      {
        AssertThrow(in.read<std::string>() == c->name,
                    ExcMessage("The checkpoint has other couplings."));
        in.read(c->active);
        c->load_checkpoint(in);
      }
    for (const auto &c : couplings)
      if (c->active)
        c->prepare(*this, AffineConstraints<double>());
    rebuild_pattern();
  }

  template <int dim>
  void
  SolidSystem<dim>::build_node_table()
  {
    nodes.clear();
    const FiniteElement<dim> &base = fe.base_element(0);
    const Quadrature<dim>     support(base.get_unit_support_points());
    const MappingQ1<dim>      mesh_mapping;
    FEValues<dim>             fe_values(mesh_mapping,
                            fe,
                            support,
                            update_quadrature_points);
    std::unordered_map<types::global_dof_index, unsigned int> node_of_dof;
    std::vector<types::global_dof_index> dofs(fe.dofs_per_cell);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial())
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(dofs);
          std::vector<Node<dim>> cell_nodes(base.dofs_per_cell);
          for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
            {
              const auto ci = fe.system_to_component_index(i);
              cell_nodes[ci.second].dofs[ci.first] = dofs[i];
            }
          for (unsigned int k = 0; k < base.dofs_per_cell; ++k)
            {
              Node<dim> &n = cell_nodes[k];
              if (node_of_dof.count(n.dofs[0]))
                continue;
              n.mesh_position        = fe_values.quadrature_point(k);
              n.body                 = cell->material_id();
              n.owned                = locally_owned_dofs.is_element(n.dofs[0]);
              node_of_dof[n.dofs[0]] = nodes.size();
              nodes.push_back(n);
            }
        }
  }

  template <int dim>
  Point<dim>
  SolidSystem<dim>::reference_position(const Node<dim> &n) const
  {
    Point<dim> X = n.mesh_position;
    for (unsigned int d = 0; d < dim; ++d)
      X[d] += reference_shift[n.dofs[d]];
    return X;
  }

  template <int dim>
  Point<dim>
  SolidSystem<dim>::current_position(const Node<dim> &n) const
  {
    Point<dim> x = reference_position(n);
    for (unsigned int d = 0; d < dim; ++d)
      x[d] += solution[n.dofs[d]];
    return x;
  }

  template <int dim>
  void
  SolidSystem<dim>::relabel_boundary_faces(
    const std::function<
      types::boundary_id(const typename DoFHandler<dim>::active_cell_iterator &,
                         const unsigned int,
                         const types::boundary_id)> &new_id)
  {
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            cell->face(f)->set_boundary_id(
              new_id(cell, f, cell->face(f)->boundary_id()));
  }

  template <int dim>
  Point<dim>
  SolidSystem<dim>::current_face_centre(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const unsigned int                                    f) const
  {
    const auto face = cell->face(f);
    Point<dim> c;
    for (const unsigned int v : face->vertex_indices())
      for (unsigned int d = 0; d < dim; ++d)
        {
          const auto dof = face->vertex_dof_index(v, d);
          c[d] += (face->vertex(v)[d] + reference_shift[dof] + solution[dof]) /
                  face->n_vertices();
        }
    return c;
  }

  template <int dim>
  double
  SolidSystem<dim>::max_displacement() const
  {
    double m = 0.;
    for (const auto &n : nodes)
      if (n.owned)
        {
          Tensor<1, dim> u;
          for (unsigned int d = 0; d < dim; ++d)
            u[d] = solution[n.dofs[d]];
          m = std::max(m, u.norm());
        }
    return Utilities::MPI::max(m, mpi_communicator);
  }

  template <int dim>
  void
  SolidSystem<dim>::set_solution(const TrilinosWrappers::MPI::Vector &owned_u)
  {
    solution = owned_u;
  }

  template <int dim>
  bool
  SolidSystem<dim>::assemble(const std::vector<BoundaryLoad> &loads,
                             const std::vector<double>       &load_values,
                             const AffineConstraints<double> &constraints,
                             const AffineConstraints<double> &zero_constraints,
                             const bool                       assemble_matrix)
  {
    using Clock             = std::chrono::steady_clock;
    const auto seconds_from = [](const Clock::time_point &t0) {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    };
    const auto assembly_start = Clock::now();
    ++assembly_times.assemblies;
    if (assemble_matrix)
      system_matrix = 0.;
    // A coupling that throws on one rank (e.g. a contact projection that
    // fails at a wild Newton iterate) must not leave that rank out of the
    // collectives the others go on to (the matrix compress, the timers): a
    // hang. Its message is printed with the rank, the iterate counts as
    // unusable on every rank (the step is halved or cut back).
    bool coupling_failed = false;
    last_failures.clear();
    const auto record_failure = [this](const std::string &what) {
      last_failures += what + "\n";
      if (print_failures)
        std::cerr << what << std::endl;
    };
    const auto report_coupling_failure = [&](const std::string    &c,
                                             const std::exception &e) {
      record_failure(
        "  coupling '" + c + "' failed on rank " +
        std::to_string(Utilities::MPI::this_mpi_process(mpi_communicator)) +
        ": " + short_message(e));
      coupling_failed = true;
    };
    bool pattern_changed = false;
    for (const auto &c : couplings)
      if (c->active)
        {
          const auto t0 = Clock::now();
          try
            {
              pattern_changed =
                c->prepare(*this, constraints) || pattern_changed;
            }
          catch (const std::exception &e)
            {
              report_coupling_failure(c->name, e);
            }
          assembly_times.couplings[c->name + " prepare"] += seconds_from(t0);
        }
    if (Utilities::MPI::logical_or(pattern_changed, mpi_communicator))
      {
        const auto t0 = Clock::now();
        rebuild_pattern();
        assembly_times.pattern += seconds_from(t0);
        ++assembly_times.pattern_rebuilds;
      }

    system_rhs                    = 0.;
    residual                      = 0.;
    double element_forces_squared = 0.;

    const unsigned int n = fe.dofs_per_cell;
    FullMatrix<double> cell_matrix(n, n);
    Vector<double> cell_residual(n), cell_rhs(n), local_u(n), local_spring_u(n);
    std::vector<types::global_dof_index> dofs(n);
    FEFaceValues<dim>                    fe_face_values(*mapping,
                                     fe,
                                     face_quadrature,
                                     update_values | update_gradients |
                                       update_normal_vectors |
                                       update_JxW_values);

    AssertThrow(load_values.size() == loads.size(), ExcInternalError());
    bool ok            = true;
    bool kernel_failed = false;
    inverted_bodies_.clear();
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto cell_start = Clock::now();
          double    &cell_time  = assembly_times.cells[cell->material_id()];
          // Ends this cell's time however the cell leaves the loop.
          const auto add_cell_time = [&]() {
            cell_time += seconds_from(cell_start);
          };
          cell_matrix   = 0.;
          cell_residual = 0.;
          cell->get_dof_indices(dofs);
          cell->get_dof_values(solution, local_u);
          const auto states =
            std::as_const(quadrature_point_states).get_data(cell);
          // A cell whose every dof is prescribed (a held body, a body placed
          // by the morphing operator) adds nothing to the matrix but the
          // diagonal of its own rows, which distribute_local_to_global()
          // writes for a constrained row without it: its tangent is not
          // computed, only the residual (the reactions, the force level).
          bool cell_matrix_needed = assemble_matrix;
          if (cell_matrix_needed)
            {
              cell_matrix_needed = false;
              for (const auto i : dofs)
                {
                  const auto *entries = constraints.get_constraint_entries(i);
                  if (entries == nullptr || !entries->empty())
                    {
                      cell_matrix_needed = true;
                      break;
                    }
                }
            }

          Body<dim>       &b = bodies.at(cell->material_id());
          CellContext<dim> ctx;
          ctx.cell               = cell;
          ctx.local_displacement = &local_u;
          ctx.states             = &states;
          ctx.law                = b.law.get();
          ctx.law_ad             = b.law_ad.get();
          // A kernel or law that throws at an iterate (e.g. an exponential
          // fibre term overflowing at a wild Newton iterate) is handled like
          // a coupling that throws (see above): reported, the iterate
          // unusable on every rank, no rank left out of the collectives.
          bool cell_ok = false;
          try
            {
              cell_ok =
                b.kernel->assemble(ctx,
                                   cell_matrix_needed ? &cell_matrix : nullptr,
                                   cell_residual);
            }
          catch (const std::exception &e)
            {
              if (!kernel_failed)
                record_failure("  element of body '" + b.name +
                               "' failed on rank " +
                               std::to_string(Utilities::MPI::this_mpi_process(
                                 mpi_communicator)) +
                               ": " + short_message(e));
              kernel_failed = true;
              ok            = false;
              add_cell_time();
              continue;
            }
          if (!cell_ok)
            {
              ok = false;
              inverted_bodies_.insert(cell->material_id());
              add_cell_time();
              continue;
            }
          element_forces_squared += cell_residual.norm_sqr();

          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              for (unsigned int l = 0; l < loads.size(); ++l)
                if (loads[l].boundary_ids.count(cell->face(f)->boundary_id()) &&
                    load_values[l] != 0.)
                  {
                    fe_face_values.reinit(cell, f);
                    if (loads[l].type == BoundaryLoad::Type::follower_pressure)
                      assemble_follower_pressure(fe_face_values,
                                                 local_u,
                                                 load_values[l],
                                                 cell_matrix_needed ?
                                                   &cell_matrix :
                                                   nullptr,
                                                 cell_residual);
                    else if (loads[l].type == BoundaryLoad::Type::robin_spring)
                      {
                        cell->get_dof_values(prestress_displacement,
                                             local_spring_u);
                        local_spring_u += local_u;
                        assemble_robin_spring(fe_face_values,
                                              local_spring_u,
                                              load_values[l],
                                              cell_matrix_needed ?
                                                &cell_matrix :
                                                nullptr,
                                              cell_residual);
                      }
                    else
                      assemble_dead_traction(fe_face_values,
                                             Tensor<1, dim>(load_values[l] *
                                                            loads[l].direction),
                                             cell_residual);
                  }

          for (unsigned int i = 0; i < n; ++i)
            cell_rhs[i] = -cell_residual[i];
          if (assemble_matrix)
            constraints.distribute_local_to_global(
              cell_matrix, cell_rhs, dofs, system_matrix, system_rhs);
          else
            constraints.distribute_local_to_global(cell_rhs, dofs, system_rhs);
          zero_constraints.distribute_local_to_global(cell_residual,
                                                      dofs,
                                                      residual);
          add_cell_time();
        }

    for (const auto &c : couplings)
      if (c->active && !coupling_failed)
        {
          const auto t0 = Clock::now();
          try
            {
              if (!c->assemble(*this,
                               constraints,
                               zero_constraints,
                               assemble_matrix ? &system_matrix : nullptr,
                               system_rhs,
                               residual))
                ok = false;
            }
          catch (const std::exception &e)
            {
              report_coupling_failure(c->name, e);
            }
          assembly_times.couplings[c->name] += seconds_from(t0);
        }
    if (coupling_failed)
      ok = false;

    // Dead nodal forces (a stage's ramped-down reactions): R -= f at free rows.
    for (const auto &f : nodal_forces)
      if (locally_owned_dofs.is_element(f.first) &&
          !zero_constraints.is_constrained(f.first))
        {
          residual.add(std::vector<types::global_dof_index>{f.first},
                       std::vector<double>{-f.second});
          system_rhs.add(std::vector<types::global_dof_index>{f.first},
                         std::vector<double>{f.second});
        }

    // Automatic stabilisation: f_s = m (u - u_0) at free rows, m on the
    // diagonal.
    double stab_f2 = 0., stab_work = 0.;
    if (stabilisation)
      {
        std::vector<types::global_dof_index> rows;
        std::vector<double>                  f, minus_f;
        for (const auto i : locally_owned_dofs)
          {
            const double m = stabilisation->damping[i];
            if (m == 0. || zero_constraints.is_constrained(i))
              continue;
            const double du = solution[i] - stabilisation->origin[i];
            rows.push_back(i);
            f.push_back(m * du);
            minus_f.push_back(-m * du);
            stab_f2 += m * du * m * du;
            stab_work += m * du * du;
            if (assemble_matrix)
              system_matrix.add(i, i, m);
          }
        residual.add(rows, f);
        system_rhs.add(rows, minus_f);
      }

    if (assemble_matrix)
      system_matrix.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
    residual.compress(VectorOperation::add);
    internal_force_norm_ =
      std::sqrt(Utilities::MPI::sum(element_forces_squared, mpi_communicator));
    stabilisation_force_norm_ =
      std::sqrt(Utilities::MPI::sum(stab_f2, mpi_communicator));
    stabilisation_work_ = Utilities::MPI::sum(stab_work, mpi_communicator);
    const bool all_ok = Utilities::MPI::min(ok ? 1 : 0, mpi_communicator) == 1;
    if (!all_ok)
      {
        // Which bodies inverted, on any rank (for the message of the cutback).
        std::vector<unsigned int> mine(256, 0), all(256, 0);
        for (const auto b : inverted_bodies_)
          mine[b] = 1;
        Utilities::MPI::max(mine, mpi_communicator, all);
        inverted_bodies_.clear();
        for (unsigned int b = 0; b < 256; ++b)
          if (all[b])
            inverted_bodies_.insert(b);
      }
    assembly_times.total += seconds_from(assembly_start);
    return all_ok;
  }

  template <int dim>
  TrilinosWrappers::MPI::Vector
  SolidSystem<dim>::lumped_volume(
    const std::set<types::material_id> &body_ids) const
  {
    TrilinosWrappers::MPI::Vector sum;
    sum.reinit(locally_owned_dofs,
               locally_relevant_dofs,
               mpi_communicator,
               true);
    FEValues<dim>                        fe_values(*mapping,
                            fe,
                            quadrature,
                            update_values | update_JxW_values);
    std::vector<types::global_dof_index> dofs(fe.dofs_per_cell);
    std::vector<double>                  local(fe.dofs_per_cell);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && body_ids.count(cell->material_id()))
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < fe.dofs_per_cell; ++i)
            {
              const unsigned int c = fe.system_to_component_index(i).first;
              local[i]             = 0.;
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                local[i] +=
                  fe_values.shape_value_component(i, q, c) * fe_values.JxW(q);
            }
          sum.add(dofs, local);
        }
    sum.compress(VectorOperation::add);
    TrilinosWrappers::MPI::Vector owned(locally_owned_dofs, mpi_communicator);
    for (const auto i : locally_owned_dofs)
      owned[i] = sum[i];
    owned.compress(VectorOperation::insert);
    return owned;
  }

  template <int dim>
  void
  SolidSystem<dim>::fold_prestress(
    const std::set<types::material_id> &prestressed,
    const double                        relaxation)
  {
    FEValues<dim>  fe_values(*mapping, fe, quadrature, update_gradients);
    Vector<double> local_u(fe.dofs_per_cell);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && prestressed.count(cell->material_id()))
        {
          fe_values.reinit(cell);
          cell->get_dof_values(solution, local_u);
          local_u *= relaxation;
          const auto states = quadrature_point_states.get_data(cell);
          // The F_u the body's kernel evaluates the law with (F-bar: the
          // barred one), so that the fold leaves the stress as it is.
          Body<dim>       &b = bodies.at(cell->material_id());
          CellContext<dim> ctx;
          ctx.cell               = cell;
          ctx.local_displacement = &local_u;
          const auto const_states =
            std::as_const(quadrature_point_states).get_data(cell);
          ctx.states = &const_states;
          ctx.law    = b.law.get();
          ctx.law_ad = b.law_ad.get();
          std::vector<Tensor<2, dim>> F_kernel;
          const bool                  from_kernel =
            b.kernel->incremental_deformation_gradients(ctx, F_kernel);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              Tensor<2, dim> F_u;
              if (from_kernel)
                F_u = F_kernel[q];
              else
                {
                  F_u = displacement_gradient(fe_values, local_u, q);
                  for (unsigned int d = 0; d < dim; ++d)
                    F_u[d][d] += 1.;
                }
              states[q]->prestress_deformation_gradient =
                F_u * states[q]->prestress_deformation_gradient;
            }
        }
    TrilinosWrappers::MPI::Vector u(locally_owned_dofs, mpi_communicator);
    TrilinosWrappers::MPI::Vector offset(locally_owned_dofs, mpi_communicator);
    u      = solution;
    offset = prestress_displacement;
    for (const auto &node : nodes)
      if (node.owned && prestressed.count(node.body))
        for (unsigned int d = 0; d < dim; ++d)
          {
            // Assignments only, values from the ghosted vectors (see
            // change_reference_configuration()).
            offset[node.dofs[d]] = prestress_displacement[node.dofs[d]] +
                                   relaxation * solution[node.dofs[d]];
            u[node.dofs[d]] = 0.;
          }
    u.compress(VectorOperation::insert);
    offset.compress(VectorOperation::insert);
    solution               = u;
    prestress_displacement = offset;
  }

  template <int dim>
  void
  SolidSystem<dim>::change_reference_configuration(
    const types::material_id                             body_id,
    const std::function<Point<dim>(const Point<dim> &)> &new_reference)
  {
    change_reference_configuration(body_id,
                                   [&](const Node<dim> &, const Point<dim> &X) {
                                     return new_reference(X);
                                   });
  }

  template <int dim>
  void
  SolidSystem<dim>::change_reference_configuration(
    const types::material_id body_id,
    const std::function<Point<dim>(const Node<dim> &, const Point<dim> &)>
      &new_reference)
  {
    TrilinosWrappers::MPI::Vector u(locally_owned_dofs, mpi_communicator);
    TrilinosWrappers::MPI::Vector shift(locally_owned_dofs, mpi_communicator);
    u     = solution;
    shift = reference_shift;
    for (const auto &node : nodes)
      if (node.owned && node.body == body_id)
        {
          const Point<dim>     X     = reference_position(node);
          const Tensor<1, dim> delta = new_reference(node, X) - X;
          for (unsigned int d = 0; d < dim; ++d)
            {
              // Assignments only (values read from the ghosted vectors): a
              // '+=' after an insert makes TrilinosWrappers call the
              // collective GlobalAssemble on the ranks that write only, which
              // deadlocks when a rank owns no node of the body.
              shift[node.dofs[d]] = reference_shift[node.dofs[d]] + delta[d];
              u[node.dofs[d]]     = solution[node.dofs[d]] - delta[d];
            }
        }
    u.compress(VectorOperation::insert);
    shift.compress(VectorOperation::insert);
    solution        = u;
    reference_shift = shift;
  }

  template <int dim>
  void
  SolidSystem<dim>::displace_current_configuration(
    const types::material_id body_id,
    const std::function<Tensor<1, dim>(const Node<dim> &, const Point<dim> &)>
      &displacement)
  {
    TrilinosWrappers::MPI::Vector u(locally_owned_dofs, mpi_communicator);
    u = solution;
    for (const auto &node : nodes)
      if (node.owned && node.body == body_id)
        {
          const Tensor<1, dim> delta =
            displacement(node, current_position(node));
          for (unsigned int d = 0; d < dim; ++d)
            u[node.dofs[d]] =
              solution[node.dofs[d]] + delta[d]; // assignment: see above
        }
    u.compress(VectorOperation::insert);
    solution = u;
  }

  template <int dim>
  void
  SolidSystem<dim>::set_material_fields(
    const types::material_id body_id,
    const std::function<void(const Point<dim> &, MaterialPointFields<dim> &)>
      &provider)
  {
    FEValues<dim> fe_values(*mapping, fe, quadrature, update_quadrature_points);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == body_id)
        {
          fe_values.reinit(cell);
          const auto states = quadrature_point_states.get_data(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            provider(fe_values.quadrature_point(q), states[q]->fields);
        }
  }

  template class SolidSystem<3>;
} // namespace evar
