#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <modules/core/plugin_state.h>
#include <modules/core/plugins.h>

#include <any>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace evar
{
  using namespace dealii;

  template <int dim>
  class SolidSystem;

  /**
   * Something that adds to the residual and tangent beyond cells and
   * boundary loads (mortar tying, contact): a plugin selected with
   * `set Type = <name>` in a subsection `Coupling <instance name>`, whose
   * parameters (declare_parameters()) sit in that subsection.
   * doc/architecture.md, "One Newton step". Per assembly the system calls, on
   * every active coupling, collectively:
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
   *
   * Stages switch couplings on and off (SolidSystem::set_coupling_active());
   * an inactive coupling contributes nothing and is not prepared; activate()
   * runs when it is switched on, with the state of that moment.
   */
  template <int dim>
  class Coupling : public plugins::InterfaceBase, public RestorableState
  {
  public:
    virtual ~Coupling() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "coupling";
    }

    /** Called when a stage switches the coupling on (collective). */
    virtual void
    activate(const SolidSystem<dim> &system)
    {
      (void)system;
    }

    virtual bool
    prepare(const SolidSystem<dim>          &system,
            const AffineConstraints<double> &constraints)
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
    add_sparsity_entries(const SolidSystem<dim>            &system,
                         TrilinosWrappers::SparsityPattern &sp) const = 0;
    /** Returns false if the current iterate is unusable (the step is cut back).
     */
    virtual bool
    assemble(const SolidSystem<dim>          &system,
             const AffineConstraints<double> &constraints,
             const AffineConstraints<double> &zero_constraints,
             TrilinosWrappers::SparseMatrix  *matrix,
             TrilinosWrappers::MPI::Vector   &rhs,
             TrilinosWrappers::MPI::Vector   &residual) = 0;
    /** After a converged step (history variables). Collective. */
    virtual void
    commit_step(const SolidSystem<dim> &system)
    {
      (void)system;
    }

    /** One line for the screen after a converged step (may be empty).
     * Collective. */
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
      std::vector<std::string>
        component_names; // equal names = one vector-valued field
      TrilinosWrappers::MPI::Vector values;
    };
    virtual void
    output_fields(const SolidSystem<dim>   &system,
                  std::vector<OutputField> &fields) const
    {
      (void)system;
      (void)fields;
    }

    /**
     * Normal contact force (N) over the slave faces with boundary ids
     * @p slave_ids (every slave face if empty) at the last assembly, summed
     * over all ranks (METHOD section 6: fixation force); 0 for couplings that
     * carry no contact force. Collective.
     */
    virtual double
    normal_force(const SolidSystem<dim>             &system,
                 const std::set<types::boundary_id> &slave_ids) const
    {
      (void)system;
      (void)slave_ids;
      return 0.;
    }

    /**
     * Largest normal contact pressure p_j (MPa) over the slave nodes that
     * have a share of their mortar area A_j in the slave faces with boundary
     * ids @p slave_ids (every slave face if empty), at the last assembly,
     * over all ranks; 0 for couplings that carry no contact pressure.
     * Collective.
     */
    virtual double
    largest_normal_pressure(const SolidSystem<dim>             &system,
                            const std::set<types::boundary_id> &slave_ids) const
    {
      (void)system;
      (void)slave_ids;
      return 0.;
    }

    /**
     * Contact area (mm^2) in the slave faces with boundary ids @p slave_ids
     * (every slave face if empty) at the last assembly: the sum of the
     * shares in those faces of the mortar areas A_j of the slave nodes with
     * p_j > 0, over all ranks (the same shares normal_force() integrates
     * with); 0 for couplings without contact. Collective.
     */
    virtual double
    contact_area(const SolidSystem<dim>             &system,
                 const std::set<types::boundary_id> &slave_ids) const
    {
      (void)system;
      (void)slave_ids;
      return 0.;
    }

    /**
     * Named results of the last converged step (columns of results.csv, e.g.
     * active and slipping nodes, largest penetration), summed or maximised
     * over all ranks. Collective.
     */
    virtual void
    add_results(const SolidSystem<dim>                      &system,
                std::vector<std::pair<std::string, double>> &results) const
    {
      (void)system;
      (void)results;
    }

    /** The instance name (from its subsection 'Coupling <name>'). */
    std::string name;
    /** Whether it contributes (SolidSystem::set_coupling_active()). */
    bool active = true;
  };

  /** The registry of couplings (modules/core/plugins.h). */
  using CouplingList = plugins::PluginList<Coupling<3>>;
} // namespace evar

/** Register the coupling class @p Class under @p name (bottom of its .cc). */
#define EVAR_REGISTER_COUPLING(Class, name, description) \
  EVAR_REGISTER_PLUGIN(                                  \
    ::evar::CouplingList, ::evar::Coupling<3>, Class, name, description)
