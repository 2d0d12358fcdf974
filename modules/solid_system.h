#pragma once

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q_eulerian.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <modules/boundary_load.h>
#include <modules/cell_kernel.h>
#include <modules/material_law.h>
#include <modules/quadrature_point_state.h>

#include <array>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A body of the multibody model: a set of cells with one material id, a
   * constitutive law and an element technology (ARCHITECTURE "one model,
   * several bodies").
   */
  template <int dim>
  struct Body
  {
    std::string                       name;
    types::material_id                id = 0;
    std::string                       law_name;
    std::string                       kernel_name;
    std::unique_ptr<MaterialLaw<dim>> law;
    /** The same law with the AD number type (optional; AD-tangent kernels need it). */
    std::unique_ptr<MaterialLaw<dim, ADNumber>> law_ad;
    std::unique_ptr<CellKernel<dim>>  kernel;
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
   * Something that adds to the residual and tangent beyond cells and
   * boundary loads (mortar tying, contact). ARCHITECTURE "assembled from
   * contributions". Per assembly the system calls, collectively:
   *  1. prepare(): search and exchange of the geometry the coupling needs
   *     at the current state; returns true if its matrix entries or its
   *     off-rank dofs changed since the last call (the system then rebuilds
   *     the sparsity pattern and the writable vectors),
   *  2. add_coupled_dofs() / add_sparsity_entries() if the pattern is rebuilt,
   *  3. assemble().
   * A coupling may write rows and read values of dofs that are not locally
   * relevant (master faces owned by other ranks): it announces them in
   * add_coupled_dofs(); the system's matrix rows and rhs/residual vectors
   * are writable there. Rows of constrained dofs must not be written
   * (the coupling knows remote dofs' constraints from their owners).
   * After each converged step commit_step() updates history (friction).
   */
  template <int dim>
  class SolidSystem;

  template <int dim>
  class Coupling
  {
  public:
    virtual ~Coupling() = default;
    virtual bool
    prepare(const SolidSystem<dim> &system, const AffineConstraints<double> &constraints)
    {
      (void)system;
      (void)constraints;
      return false;
    }
    virtual void
    add_coupled_dofs(const SolidSystem<dim> &system, IndexSet &dofs) const
    {
      (void)system;
      (void)dofs;
    }
    virtual void
    add_sparsity_entries(const SolidSystem<dim> &system, TrilinosWrappers::SparsityPattern &sp) const = 0;
    /** Returns false if the current iterate is unusable (the step is cut back). */
    virtual bool
    assemble(const SolidSystem<dim> &          system,
             const AffineConstraints<double> & constraints,
             const AffineConstraints<double> & zero_constraints,
             TrilinosWrappers::SparseMatrix *  matrix,
             TrilinosWrappers::MPI::Vector &   rhs,
             TrilinosWrappers::MPI::Vector &   residual) = 0;
    /** After a converged step (history variables). Collective. */
    virtual void
    commit_step(const SolidSystem<dim> &system)
    {
      (void)system;
    }
    /** One line for the screen after a converged step (may be empty). Collective. */
    virtual std::string
    report(const SolidSystem<dim> &system) const
    {
      (void)system;
      return "";
    }
    /**
     * Fields to write with the solution, in the dof layout of the system
     * (three components per node): a name per component and ghosted values.
     */
    struct OutputField
    {
      std::vector<std::string>      component_names; // equal names = one vector-valued field
      TrilinosWrappers::MPI::Vector values;
    };
    virtual void
    output_fields(const SolidSystem<dim> &system, std::vector<OutputField> &fields) const
    {
      (void)system;
      (void)fields;
    }
    std::string name;
  };

  /**
   * The discretised multibody system: one parallel::distributed
   * triangulation holding every body, one vector-valued DoFHandler, the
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

    /** Distribute dofs, build node table, vectors, sparsity and states. */
    void
    setup();

    /**
     * Assemble at the current solution and pseudo-time t with the loads
     * given: system_rhs = -R with @p constraints applied (inhomogeneities
     * enter through the matrix), residual = R with constrained rows zeroed.
     * Returns false if any element on any rank inverted.
     */
    bool
    assemble(const double                     t,
             const std::vector<BoundaryLoad> &loads,
             const AffineConstraints<double> &constraints,
             const AffineConstraints<double> &zero_constraints,
             const bool                       assemble_matrix);

    /**
     * MULF (METHOD 4.1): F_p <- (I + Grad u) F_p on @p bodies, the springs'
     * prestress displacement += u there, then u = 0 there.
     */
    void
    fold_prestress(const std::set<types::material_id> &bodies);

    /**
     * Change the stress-free reference configuration of @p body by the map
     * X_ref -> new_reference(X_ref, node) while the current configuration
     * stays where it is.
     */
    void
    change_reference_configuration(
      const types::material_id                                  body,
      const std::function<Point<dim>(const Point<dim> &)> &     new_reference);

    /** The same with a map that also sees the node (its dofs identify it). */
    void
    change_reference_configuration(
      const types::material_id                                                  body,
      const std::function<Point<dim>(const Node<dim> &, const Point<dim> &)> &new_reference);

    /**
     * Rebuild the sparsity pattern, matrix and writable rhs/residual vectors
     * from the cells and every coupling's entries and dofs (setup() and
     * assemble() call it; call it after adding couplings to a set-up system).
     */
    void
    rebuild_pattern();

    /** Every coupling's commit_step() (after a converged step). */
    void
    commit_couplings();

    /** Set u from an owned (non-ghosted) vector and update ghosts. */
    void
    set_solution(const TrilinosWrappers::MPI::Vector &owned_u);

    /** Set the material fields at every quadrature point of @p body. */
    void
    set_material_fields(
      const types::material_id body,
      const std::function<void(const Point<dim> &X_ref, MaterialPointFields<dim> &)> &provider);

    Point<dim>
    reference_position(const Node<dim> &node) const;
    Point<dim>
    current_position(const Node<dim> &node) const;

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

    MPI_Comm                                  mpi_communicator;
    parallel::distributed::Triangulation<dim> triangulation;
    FESystem<dim>                             fe;
    DoFHandler<dim>                           dof_handler;
    QGauss<dim>                               quadrature;
    QGauss<dim - 1>                           face_quadrature;
    IndexSet                                  locally_owned_dofs, locally_relevant_dofs;
    /** locally_relevant_dofs and every dof a coupling reads or writes. */
    IndexSet                                  coupled_dofs;

    std::vector<Node<dim>> nodes; // locally relevant nodes

    TrilinosWrappers::MPI::Vector  solution;        // u, ghosted
    TrilinosWrappers::MPI::Vector  reference_shift; // X_ref - X_mesh, ghosted
    /**
     * Displacement folded away by MULF (ghosted): Robin springs act on
     * u + this, so the tissue support carries its share of the prestress
     * load after u is reset (METHOD 4.1 with (E2)).
     */
    TrilinosWrappers::MPI::Vector  prestress_displacement;
    TrilinosWrappers::SparseMatrix system_matrix;
    TrilinosWrappers::MPI::Vector  system_rhs; // -R (constraints applied); writable at coupled_dofs
    TrilinosWrappers::MPI::Vector  residual;   // R, constrained rows zero; writable at coupled_dofs

    CellDataStorage<typename Triangulation<dim>::cell_iterator, QuadraturePointState<dim>>
      quadrature_point_states;

    std::vector<std::unique_ptr<Coupling<dim>>> couplings;

  private:
    void
    build_node_table();

    std::map<types::material_id, Body<dim>>       bodies;
    std::unique_ptr<MappingQEulerian<dim, TrilinosWrappers::MPI::Vector>> mapping;
  };
} // namespace evar
