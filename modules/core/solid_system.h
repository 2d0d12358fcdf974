#pragma once

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/quadrature_point_data.h>

#include <deal.II/distributed/fully_distributed_tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q_eulerian.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <modules/core/boundary_load.h>
#include <modules/core/cell_kernel.h>
#include <modules/core/coupling.h>
#include <modules/core/material_law.h>
#include <modules/core/quadrature_point_state.h>

#include <any>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A body of the multibody model: a set of cells with one material id, a
   * constitutive law and an element technology (doc/architecture.md,
   * "Where things live").
   */
  template <int dim>
  struct Body
  {
    std::string                       name;
    types::material_id                id = 0;
    std::string                       law_name;
    std::string                       kernel_name;
    std::unique_ptr<MaterialLaw<dim>> law;
    /** The same law with the AD number type (optional; AD-tangent kernels need
     * it). */
    std::unique_ptr<MaterialLaw<dim, ADNumber>> law_ad;
    std::unique_ptr<CellKernel<dim>>            kernel;
  };

  /**
   * A mesh node (support point of the vector-valued FE_Q): its dofs, its
   * position in the mesh, its body. Positions: stress-free reference
   * X_ref = X_mesh + shift, current x = X_ref + u (dof-wise, from the
   * vectors, so every rank computes the same numbers for the same node).
   */
  template <int dim>
  struct Node
  {
    std::array<types::global_dof_index, dim> dofs;
    Point<dim>                               mesh_position;
    types::material_id                       body  = 0;
    bool                                     owned = false;
  };

  /**
   * The discretised multibody system: one parallel::fullydistributed
   * triangulation holding every body (each body split over all ranks,
   * create_triangulation()), one vector-valued DoFHandler, the
   * reference-configuration mapping, quadrature-point states, Trilinos
   * matrix and vectors, and the assembly of R(u) and dR/du from the body
   * kernels, boundary loads and couplings.
   *
   * The stress-free reference configuration is the mesh moved by a shift
   * field (MappingQEulerian); changing it (METHOD 4.2, 4.6) moves the shift
   * and subtracts the same from u, so the current configuration stays.
   */
  template <int dim>
  class SolidSystem
  {
  public:
    SolidSystem(const MPI_Comm comm, const unsigned int degree);

    /** Register a body before setup(). */
    void
    add_body(Body<dim> body);

    /**
     * Distribute @p serial (the whole mesh, the same on every rank; it is
     * left partitioned) over the ranks: the cells of each body (material
     * id) in the order of a Hilbert curve through their centres, cut into
     * one part per rank of equal size. Each rank so holds a compact piece of
     * every body and does its share of every body's work: of the element
     * kernels of each technology and of the coupling surfaces (contact and
     * tying on the stent-graft). p4est or METIS over the whole mesh kept
     * the bodies in few ranks' pieces (p4est: whole bodies in tree order),
     * and the rank with the stent-graft did all the contact. Collective;
     * call once, before setup(). The cell ids do not depend on the number
     * of ranks (restarts on other rank counts).
     */
    void
    create_triangulation(Triangulation<dim> &serial);

    /**
     * Boundary id of the faces of ghost cells that face cells this rank does
     * not hold: they are boundary faces of the rank's piece of the mesh
     * (a fully distributed triangulation holds its cells and one layer of
     * ghosts only), not of the mesh. create_triangulation() gives them this
     * id, so that nothing that looks for a surface's boundary id on ghost
     * cells (Dirichlet values, coupling surfaces) mistakes them for it.
     */
    static constexpr types::boundary_id ghost_layer_boundary_id =
      numbers::internal_face_boundary_id - 1;

    /** Distribute dofs, build node table, vectors, sparsity and states. */
    void
    setup();

    /**
     * Assemble at the current solution with the loads given and their
     * magnitudes (@p load_values, one per load, MPa or MPa/mm): system_rhs = -R with @p constraints applied (inhomogeneities
     * enter through the matrix), residual = R with constrained rows zeroed.
     * Returns false if any element on any rank inverted.
     */
    bool
    assemble(const std::vector<BoundaryLoad> &loads,
             const std::vector<double>       &load_values,
             const AffineConstraints<double> &constraints,
             const AffineConstraints<double> &zero_constraints,
             const bool                       assemble_matrix);

    /**
     * MULF (METHOD 4.1): F_p <- (I + Grad u) F_p on @p bodies, the springs'
     * prestress displacement += u there, then u = 0 there. With
     * @p relaxation w the fold moves w u instead (F_u of w u; the MULF hold's
     * Aitken acceleration).
     */
    void
    fold_prestress(const std::set<types::material_id> &bodies,
                   const double                        relaxation = 1.);

    /**
     * Change the stress-free reference configuration of @p body by the map
     * X_ref -> new_reference(X_ref, node) while the current configuration
     * stays where it is.
     */
    void
    change_reference_configuration(
      const types::material_id                             body,
      const std::function<Point<dim>(const Point<dim> &)> &new_reference);

    /** The same with a map that also sees the node (its dofs identify it). */
    void
    change_reference_configuration(
      const types::material_id body,
      const std::function<Point<dim>(const Node<dim> &, const Point<dim> &)>
        &new_reference);

    /**
     * Move the current configuration of @p body by displacement(node, x)
     * at its current node positions x (u += displacement; the reference
     * stays): a predictor for a step whose loads move the body.
     */
    void
    displace_current_configuration(
      const types::material_id body,
      const std::function<Tensor<1, dim>(const Node<dim> &, const Point<dim> &)>
        &displacement);

    /**
     * Rebuild the sparsity pattern, matrix and writable rhs/residual vectors
     * from the cells and every coupling's entries and dofs (setup() and
     * assemble() call it; call it after adding couplings to a set-up system).
     */
    void
    rebuild_pattern();
    /** Incremented by every rebuild_pattern(): a matrix with the same value
     * has the same sparsity pattern (the direct solver reuses its analysis). */
    unsigned int pattern_generation = 0;

    /** Every active coupling's commit_step() (after a converged step). */
    void
    commit_couplings();

    /**
     * Switch coupling @p name on or off (collective; the sparsity pattern is
     * rebuilt when the set of active couplings changes). Switching on calls
     * the coupling's activate() with the current state. Throws naming the
     * couplings if there is none of that name.
     */
    void
    set_coupling_active(const std::string &name, const bool active);

    /** The coupling called @p name, or null. */
    const Coupling<dim> *
    find_coupling(const std::string &name) const;

    /**
     * Everything a failed Newton step may have changed and a cutback must
     * restore: displacement, reference shift, the springs' prestress offset,
     * the prestress deformation gradient at every quadrature point, the
     * element kernels' state (enhanced parameters) and the couplings' state
     * (history). An in-memory copy on this rank.
     */
    struct Snapshot
    {
      TrilinosWrappers::MPI::Vector solution, reference_shift,
        prestress_displacement;
      std::vector<Tensor<2, dim>>            prestress_deformation_gradients;
      std::map<types::material_id, std::any> kernel_states;
      std::vector<std::any>                  coupling_states;
    };

    Snapshot
    snapshot() const;

    /** Go back to @p snapshot (collective). */
    void
    restore(const Snapshot &snapshot);

    /**
     * The element kernels' state alone (the enhanced parameters of the EAS
     * and solid-shell kernels, per body). Newton's step-length control takes
     * it back to that of the last accepted iterate before it tries a shorter
     * step, so that a kernel's local solve at the shorter step starts from
     * the state that belongs to a nearby displacement, not from the one the
     * rejected trial left behind. An in-memory copy on this rank.
     */
    std::map<types::material_id, std::any>
    kernel_states() const;

    /** Go back to kernel states from kernel_states() (not collective). */
    void
    restore_kernel_states(const std::map<types::material_id, std::any> &states);

    /**
     * The state a Snapshot holds, to a checkpoint file (per rank, keyed
     * partition-independently, modules/core/checkpoint.h), and each
     * coupling's active flag. The mesh, dofs, material fields and boundary
     * ids are not written: a restart builds them from the parameter file
     * and replays the stage starts that change them (doc/architecture.md).
     */
    void
    save_checkpoint(CheckpointOut &out) const;

    /** Read what save_checkpoint() wrote (collective); active couplings are
     * prepared again. */
    void
    load_checkpoint(CheckpointIn &in);

    /** Set u from an owned (non-ghosted) vector and update ghosts. */
    void
    set_solution(const TrilinosWrappers::MPI::Vector &owned_u);

    /** Set the material fields at every quadrature point of @p body. */
    void
    set_material_fields(
      const types::material_id                               body,
      const std::function<void(const Point<dim> &X_ref,
                               MaterialPointFields<dim> &)> &provider);

    Point<dim>
    reference_position(const Node<dim> &node) const;
    Point<dim>
    current_position(const Node<dim> &node) const;

    /**
     * Give boundary faces new ids: for every boundary face of every locally
     * owned or ghost cell, @p new_id(cell, face, current id) (return the
     * current id to keep it). Every rank must decide a face the same way (from
     * the face's geometry), so that ghosts agree with owners; loads and
     * couplings see the new ids from the next assembly on. Not collective.
     */
    void
    relabel_boundary_faces(
      const std::function<types::boundary_id(
        const typename DoFHandler<dim>::active_cell_iterator &,
        const unsigned int,
        const types::boundary_id)> &new_id);

    /** Centre of a face in the current configuration (mean of its vertices' x =
     * X_ref + u). */
    Point<dim>
    current_face_centre(
      const typename DoFHandler<dim>::active_cell_iterator &cell,
      const unsigned int                                    face) const;

    /** Largest |u| over all nodes of all ranks (mm). */
    double
    max_displacement() const;

    const Mapping<dim> &
    reference_mapping() const
    {
      return *mapping;
    }

    const Body<dim> &
    body(const types::material_id id) const;

    MPI_Comm                                       mpi_communicator;
    parallel::fullydistributed::Triangulation<dim> triangulation;
    FESystem<dim>                                  fe;
    DoFHandler<dim>                                dof_handler;
    QGauss<dim>                                    quadrature;
    QGauss<dim - 1>                                face_quadrature;
    IndexSet locally_owned_dofs, locally_relevant_dofs;
    /** locally_relevant_dofs and every dof a coupling reads or writes. */
    IndexSet coupled_dofs;

    std::vector<Node<dim>> nodes; // locally relevant nodes

    TrilinosWrappers::MPI::Vector solution;        // u, ghosted
    TrilinosWrappers::MPI::Vector reference_shift; // X_ref - X_mesh, ghosted
    /**
     * Displacement folded away by MULF (ghosted): Robin springs act on
     * u + this, so the tissue support carries its share of the prestress
     * load after u is reset (METHOD 4.1 with (E2)).
     */
    TrilinosWrappers::MPI::Vector  prestress_displacement;
    TrilinosWrappers::SparseMatrix system_matrix;
    TrilinosWrappers::MPI::Vector
      system_rhs; // -R (constraints applied); writable at coupled_dofs
    TrilinosWrappers::MPI::Vector
      residual; // R, constrained rows zero; writable at coupled_dofs
    /**
     * Dead external forces at single dofs (N; locally owned dofs, others are
     * ignored), added by assemble() at the rows that are not constrained:
     * set for one step by a stage (the ramped-down reactions of released
     * constraints, DeploymentStage), empty otherwise.
     */
    std::map<types::global_dof_index, double> nodal_forces;

    /**
     * Automatic stabilisation of a quasi-static step (a viscous
     * regularisation in pseudo-time, as Abaqus' "automatic stabilization"):
     * while set, assemble() adds the force f_s = m (u - u_0) at every free
     * row and m to the diagonal of the tangent, with m = (c / dxi) M_L per
     * dof (c the stage's 'Stabilisation factor', MPa/mm; M_L the lumped
     * volume of the dof's node, lumped_volume(), mm^3; dxi the step's
     * increment of the stage's pseudo-time) and u_0 the displacement at the
     * step start. It gives the near-singular modes of an unstable step (a
     * released graft membrane that wrinkles) a stiffness; a converged step
     * carries f_s as an extra force, which is reported
     * (stabilisation_force_norm(), stabilisation_work()), so that a user sees
     * how far the state is from equilibrium.
     */
    struct Stabilisation
    {
      /** m per dof (N/mm), locally owned entries; zero: not stabilised. */
      TrilinosWrappers::MPI::Vector damping;
      /** u_0 (mm), locally owned entries. */
      TrilinosWrappers::MPI::Vector origin;
    };
    std::optional<Stabilisation> stabilisation;

    /**
     * The row-sum lumped volume int N_i dV (mm^3, reference configuration)
     * at every locally owned dof of the bodies @p body_ids (zero elsewhere).
     * Collective.
     */
    TrilinosWrappers::MPI::Vector
    lumped_volume(const std::set<types::material_id> &body_ids) const;

    /** |f_s| (N) of the stabilisation at the last assembly, over all ranks (0
     * when off). */
    double
    stabilisation_force_norm() const
    {
      return stabilisation_force_norm_;
    }

    /** f_s . (u - u_0) (N mm), the work of the stabilisation forces in the step
     * at the last assembly. */
    double
    stabilisation_work() const
    {
      return stabilisation_work_;
    }
    /**
     * Whether assemble() prints a coupling or element that throws at an
     * iterate (its message and the rank) when it happens (default); the
     * Simulation prints them so only with 'Verbose', since a rejected iterate
     * of a converging step (halved back) is no news. Either way this rank's
     * messages of the last assembly are kept: print_last_failures().
     */
    bool print_failures = true;
    /** This rank's failure messages of the last assembly to std::cerr (for the
     * solver that gives up on the iterate); nothing if there were none. */
    void
    print_last_failures() const
    {
      if (!last_failures.empty())
        std::cerr << last_failures << std::flush;
    }

    /** Bodies in which an element inverted at the last assembly (same on every
     * rank). */
    const std::set<types::material_id> &
    inverted_bodies() const
    {
      return inverted_bodies_;
    }

    /**
     * The force level of the state at the last assembly (N): the norm of the
     * element force vectors before assembly, sqrt(sum_cells |r_e|^2). Forces
     * that balance between neighbouring cells (the stress of a prestressed
     * body) count, so it also measures the round-off of the assembled
     * residual; Newton's residual test scales with it.
     */
    double
    internal_force_norm() const
    {
      return internal_force_norm_;
    }

    CellDataStorage<typename Triangulation<dim>::cell_iterator,
                    QuadraturePointState<dim>>
      quadrature_point_states;

    /**
     * This rank's wall time in assemble() so far (s), by part, cumulative
     * (differences over a step give the step's split): the cells of each body
     * (element kernel and boundary loads, by material id), each coupling:
     * its assemble() by name and its prepare() (e.g. the contact search and
     * the exchange of surfaces between ranks) as "<name> prepare", the
     * sparsity pattern rebuilds, and all of assemble() (the rest is the
     * global assembly, stabilisation and compress).
     */
    struct AssemblyTimes
    {
      std::map<types::material_id, double> cells;
      std::map<std::string, double>        couplings;
      double                               pattern          = 0.;
      unsigned int                         pattern_rebuilds = 0;
      double                               total            = 0.;
      unsigned int                         assemblies       = 0;
    };
    AssemblyTimes assembly_times;

    std::vector<std::unique_ptr<Coupling<dim>>> couplings;

  private:
    void
    build_node_table();

    std::map<types::material_id, Body<dim>> bodies;
    double                                  internal_force_norm_      = 0.;
    double                                  stabilisation_force_norm_ = 0.;
    double                                  stabilisation_work_       = 0.;
    std::set<types::material_id>            inverted_bodies_;
    std::string                             last_failures;
    std::unique_ptr<MappingQEulerian<dim, TrilinosWrappers::MPI::Vector>>
      mapping;
  };
} // namespace evar
