#pragma once

#include <contact/mortar_interface.h>

#include <map>
#include <string>
#include <vector>

namespace evar
{
  namespace contact
  {
    /**
     * Frictional mortar contact (METHOD (E4), (E5)), coupling type `mortar
     * contact`: the slave surface against the master surface at finite
     * deformation and large sliding, as a mortar penalty at the slave nodes.
     * Segment-based mortar integration in the current configuration
     * (auxiliary plane, clipping, triangles; contact/mortar_segment.h) gives
     * per slave node j the weighted gap g_j = int N_j g dA / int N_j dA
     * (g = (x_m - x_s) . n, n the slave's outward normal), p_j = eps_n <-g_j>
     * (E4), and the weighted relative tangential increment since the last
     * converged step; Coulomb friction (E5) by a tangential penalty and a
     * nodal return map, stick if |t_tr| <= mu p_j, else
     * t_j = mu p_j t_tr / |t_tr|, with the nodal tangential traction of the
     * last converged step as history. The pair integrals are differentiated
     * with Sacado over the pair's 24 nodal coordinates (segments, projections
     * and normal included) and lifted into the node's variables
     * (contact/contact_kernel.h), so the tangent is the exact derivative of
     * the discrete residual (quadratic Newton away from stick/slip and
     * contact-set switches). Nodal (rather than integration-point) penalties
     * keep the pressure free of the point-to-point oscillation of
     * over-constrained penalty mortar. Tangential eps_t = (Tangential penalty
     * ratio, default 0.1) x eps_n.
     *
     * The slave faces of ghost cells are used too (a node's weighted gap
     * needs every face around it); each owned slave node is evaluated by its
     * owner.
     *
     * Signorini mode (METHOD 4.3): if the slave body is fully prescribed, its
     * rows are constrained and skipped, and the same machinery leaves only
     * the master side unknown; nothing to switch.
     */
    class MortarContact : public MortarInterface
    {
    public:
      /** The interface's parameters, friction coefficient and tangential
       * penalty. */
      static void
      declare_parameters(ParameterHandler &prm);
      void
      parse_parameters(ParameterHandler &prm) override;

      void
      add_sparsity_entries(
        const SolidSystem<3>              &system,
        TrilinosWrappers::SparsityPattern &sp) const override;
      bool
      assemble(const SolidSystem<3>            &system,
               const AffineConstraints<double> &constraints,
               const AffineConstraints<double> &zero_constraints,
               TrilinosWrappers::SparseMatrix  *matrix,
               TrilinosWrappers::MPI::Vector   &rhs,
               TrilinosWrappers::MPI::Vector   &residual) override;
      /** The committed configuration and the friction history t_old. */
      void
      commit_step(const SolidSystem<3> &system) override;
      void
      save_checkpoint(CheckpointOut &out) const override;
      void
      load_checkpoint(CheckpointIn &in) override;
      std::string
      report(const SolidSystem<3> &system) const override;
      /** '<name>_traction' (vector) and '<name>_gap', '_pressure', '_slip'. */
      void
      output_fields(const SolidSystem<3>     &system,
                    std::vector<OutputField> &fields) const override;
      double
      normal_force(const SolidSystem<3>               &system,
                   const std::set<types::boundary_id> &slave_ids) const override
      {
        return normal_force(slave_ids, system.mpi_communicator);
      }
      /** The largest p_j of the slave nodes with a share in these faces (MPa).
       */
      double
      largest_normal_pressure(
        const SolidSystem<3>               &system,
        const std::set<types::boundary_id> &slave_ids) const override;
      /** Sum of the shares in these faces of A_j of the nodes with p_j > 0
       * (mm^2). */
      double
      contact_area(
        const SolidSystem<3>               &system,
        const std::set<types::boundary_id> &slave_ids) const override;
      /** Active and slipping slave nodes, largest penetration, normal force. */
      void
      add_results(
        const SolidSystem<3>                        &system,
        std::vector<std::pair<std::string, double>> &results) const override;

      /** Sum over all ranks of int p_n dA over slave faces with these boundary
       * ids (all if empty) (N). */
      double
      normal_force(const std::set<types::boundary_id> &slave_boundaries,
                   const MPI_Comm                      comm) const;
      /** Sum over all ranks of the contact force on the slave, int (-p n + t)
       * dA (N). */
      Tensor<1, 3>
      total_force(const std::set<types::boundary_id> &slave_boundaries,
                  const MPI_Comm                      comm) const;
      /** Largest penetration max(-g_n, 0) over all ranks (mm). */
      double
      max_penetration(const MPI_Comm comm) const;

      /** Active slave nodes owned by this rank at the last assembly. */
      const std::vector<ContactPoint> &
      points() const
      {
        return contact_points;
      }

      /**
       * Nodal fields (lumped L2 projection of the point values onto the slave
       * nodes; ghosted vectors of the system's dof layout): traction -p n + t,
       * and (gap, pressure, slip indicator) in components (0, 1, 2).
       */
      void
      nodal_fields(const SolidSystem<3>          &system,
                   TrilinosWrappers::MPI::Vector &traction,
                   TrilinosWrappers::MPI::Vector &state) const;

      double friction_coefficient = 0.;
      double tangential_ratio     = 0.1;
      /** 'Pattern margin': the sparsity pattern holds the pairs of a wider
       * search than the current candidates (update_pairs()). */
      bool pattern_margin = true;

    protected:
      double
      default_penalty_factor() const override
      {
        return 10.;
      }
      bool
      uses_ghost_slave_faces() const override
      {
        return true;
      }
      bool
      can_set_up_after_restart() const override
      {
        return true;
      }
      bool
      update_pairs(const SolidSystem<3> &system, const bool first) override;

    private:
      std::vector<types::global_dof_index>
      node_variables(
        const std::vector<std::pair<unsigned int, unsigned int>> &around) const;

      /** The pairs in a fixed order, and for each owned slave node (by its x
       * dof) its pairs and vertex. */
      std::vector<
        std::pair<unsigned int, std::array<types::global_dof_index, 4>>>
        pair_list;
      std::map<types::global_dof_index,
               std::vector<std::pair<unsigned int, unsigned int>>>
                                    node_pairs;
      std::vector<ContactPoint>     contact_points;
      TrilinosWrappers::MPI::Vector history; // nodal t_old (ghosted)
    };
  } // namespace contact
} // namespace evar
