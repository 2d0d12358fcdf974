#pragma once

#include <deal.II/base/conditional_ostream.h>

#include <modules/core/boundary_load.h>
#include <modules/core/solid_system.h>
#include <modules/solver/step_record.h>

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  class Simulation;
  class Stage;
  struct ModelGeometry;

  /**
   * The narrow view of the running simulation that plugins (stages, step
   * observers) get, after ASPECT's SimulatorAccess: read access to the
   * system (mesh, dofs, positions, quadrature-point state), the loads, the
   * stages and the history; changes only through the named operations
   * below. The Simulation calls initialize_simulator() before any hook.
   */
  class SimulatorAccess
  {
  public:
    virtual ~SimulatorAccess() = default;

    /** Connect to @p simulation (done by the Simulation). */
    void
    initialize_simulator(Simulation &simulation);

  protected:
    /** @name Read access */
    /** @{ */
    const SolidSystem<3> &
    get_system() const;

    MPI_Comm
    get_mpi_communicator() const;

    const ConditionalOStream &
    get_pcout() const;

    /** The case's output directory (exists after set-up). */
    const std::string &
    get_output_directory() const;

    /** Write fields every this many converged steps (0: never). */
    unsigned int
    get_output_interval() const;

    /** Pseudo-time t of the last converged state. */
    double
    get_time() const;

    /** Every converged step so far. */
    const std::vector<StepRecord> &
    get_history() const;

    /** The loads, in the order of 'Loads'. */
    const std::vector<BoundaryLoad> &
    get_loads() const;

    /** The magnitude load @p index had in the last converged step (MPa or MPa/mm). */
    double
    get_load_value(const unsigned int index) const;

    /** Material id of body @p name; throws naming the bodies. */
    types::material_id
    get_body_id(const std::string &name) const;

    /** Names of the bodies, in the order of 'Bodies'. */
    const std::vector<std::string> &
    get_body_names() const;

    /** The EVAR model geometry (Mesh/Type = EVAR model), else null. */
    std::shared_ptr<const ModelGeometry>
    get_model_geometry() const;

    /** The stages in run order, the index of the running one (or of the last
     * that ran). */
    std::vector<const Stage *>
    get_stages() const;

    unsigned int
    get_current_stage_index() const;

    /** The stages that ran before the running one, in run order. */
    std::vector<const Stage *>
    get_stages_before() const;

    /** The coupling called @p name, or null. */
    const Coupling<3> *
    find_coupling(const std::string &name) const;

    /** Names of the couplings, in the order of 'Couplings'. */
    std::vector<std::string>
    get_coupling_names() const;

    /**
     * A result a stage published for the current step (e.g. "oversizing"),
     * or @p fallback if none did. Results persist until overwritten.
     */
    double
    get_result(const std::string &name, const double fallback) const;
    /** @} */

    /** @name Named operations */
    /** @{ */
    /**
     * Change the stress-free reference configuration of body @p body, the
     * current configuration staying
     * (SolidSystem::change_reference_configuration).
     */
    void
    change_reference_configuration(
      const types::material_id body,
      const std::function<Point<3>(const Node<3> &, const Point<3> &)>
        &new_reference) const;

    /** u += displacement(node, x) on body @p body (SolidSystem::displace_current_configuration). */
    void
    displace_current_configuration(
      const types::material_id body,
      const std::function<Tensor<1, 3>(const Node<3> &, const Point<3> &)>
        &displacement) const;

    /** MULF fold on @p bodies (SolidSystem::fold_prestress; of
     * @p relaxation times u), then commit the couplings. */
    void
    fold_prestress(const std::set<types::material_id> &bodies,
                   const double                        relaxation = 1.) const;

    /**
     * Solve one more step at the current pseudo-time (loads held), record it
     * under @p label and run the observers; throws if it fails (no cutback:
     * the loads do not change).
     */
    StepRecord
    solve_held_step(const std::string &label) const;

    /** Switch coupling @p name on or off (SolidSystem::set_coupling_active()). Collective. */
    void
    set_coupling_active(const std::string &name, const bool active) const;

    /** New boundary ids of faces (SolidSystem::relabel_boundary_faces()). */
    void
    relabel_boundary_faces(
      const std::function<
        types::boundary_id(const typename DoFHandler<3>::active_cell_iterator &,
                           const unsigned int,
                           const types::boundary_id)> &new_id) const;

    /** Publish a named result for the observers (e.g. "oversizing"); same value
     * on every rank. */
    void
    set_result(const std::string &name, const double value) const;
    /** @} */

  private:
    Simulation *simulation = nullptr;
  };
} // namespace evar
