#pragma once

#include <contact/mortar_interface.h>

#include <string>
#include <vector>

namespace evar
{
  namespace contact
  {
    /**
     * Mortar tying (METHOD (E3)), coupling type `mortar tying`: the current
     * positions of slave and master are tied, x_s(xi) - x_m(eta) = d_0 at the
     * mortar integration points found in the configuration when the coupling
     * is set up (d_0 = the offset there, zero for coincident surfaces),
     * enforced by a penalty on the mortar integral
     * W = eps/2 int_{Gamma_s} |x_s - x_m - d_0|^2 dA. Tying current positions
     * keeps tied points tied when a body's reference configuration changes
     * later (stent predeformation). The penalty form is linear, its tangent
     * is constant and exact, it passes the patch test exactly (a constant
     * traction gives a constant jump t/eps that a linear field reproduces)
     * and it does not clash with morphing or Dirichlet constraints on the
     * same nodes, which condensed dual-mortar constraints would (a dof cannot
     * be a slave of two constraints). Only faces that face each other and
     * points closer than a tenth of the face size are tied; a facing pair
     * whose points do not project is not tied (counted in the report).
     */
    class MortarTying : public MortarInterface
    {
    public:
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
      std::string
      report(const SolidSystem<3> &system) const override;
      double
      normal_force(const SolidSystem<3>               &system,
                   const std::set<types::boundary_id> &slave_ids) const override
      {
        return normal_force(slave_ids, system.mpi_communicator);
      }

      /**
       * The normal tie force on the whole slave surface, positive where it
       * pushes the slave away from the master (N; the ids are ignored).
       */
      double
      normal_force(const std::set<types::boundary_id> &slave_boundaries,
                   const MPI_Comm                      comm) const;

    protected:
      double
      default_penalty_factor() const override
      {
        return 100.; // bilateral and linear: a stiffer penalty costs no Newton
                     // iterations
      }
      bool
      uses_ghost_slave_faces() const override
      {
        return false;
      }
      bool
      can_set_up_after_restart() const override
      {
        return false;
      }
      bool
      update_pairs(const SolidSystem<3> &system, const bool first) override;

    private:
      struct TyingPoint
      {
        unsigned int                           slave_face;
        std::array<types::global_dof_index, 4> master_key;
        Tensor<1, 2>                           slave_xi, master_xi;
        double                                 weight;
        Tensor<1, 3>                           offset;
      };

      void
      setup_tying();

      std::vector<TyingPoint> tying_points;
      double                  tying_normal_force = 0.;
    };
  } // namespace contact
} // namespace evar
