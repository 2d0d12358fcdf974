#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <contact/contact_kernel.h>
#include <modules/core/solid_system.h>

#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace evar
{
  namespace contact
  {
    using namespace dealii;

    /**
     * A trilinear (Q1) boundary face of a body as the coupling sees it, on
     * the rank that owns its cell or on a rank that received it. Vertices in
     * the face's own order, reordered if needed so that (t0 x t1) of the
     * bilinear map points out of the body. dofs[3 v + d]: component d at
     * vertex v.
     */
    struct SurfaceFace
    {
      std::array<types::global_dof_index, 12> dofs;
      std::array<Point<3>, 4>                 X;     // stress-free reference positions
      std::array<Point<3>, 4>                 x;     // current positions
      std::array<Point<3>, 4>                 x_old; // current positions at the last converged step
      std::array<bool, 12>                    constrained{};
      types::material_id                      body     = 0;
      types::boundary_id                      boundary = 0;
      double                                  youngs_modulus = 0.; // of its body (MPa)
      double                                  size = 0.; // sqrt of the reference area (mm)

      /** Identity of the face within a run (its four vertices' first dofs). */
      std::array<types::global_dof_index, 4>
      key() const;
      /** Current bounding box, grown by half the face size on every side. */
      BoundingBox<3>
      search_box() const;

      static constexpr unsigned int n_doubles = 12 * 5 + 4;
      void
      pack(std::vector<double> &buffer) const;
      void
      unpack(const double *data);
    };

    /**
     * Mortar coupling of a slave surface to a master surface (METHOD (E3)-(E5)),
     * a core Coupling of the SolidSystem:
     *
     * - Type = tying: the current positions of slave and master are tied,
     *   x_s(xi) - x_m(eta) = d_0 at the mortar integration points found in the
     *   configuration when the coupling is set up (d_0 = the offset there, zero
     *   for coincident surfaces), enforced by a penalty on the mortar integral
     *   W = eps/2 int_{Gamma_s} |x_s - x_m - d_0|^2 dA. Tying current positions
     *   keeps tied points tied when a body's reference configuration changes
     *   later (stent predeformation). The penalty form is linear, its tangent is
     *   constant and exact, it passes the patch test exactly (a constant traction
     *   gives a constant jump t/eps that a linear field reproduces) and it does
     *   not clash with morphing or Dirichlet constraints on the same nodes, which
     *   condensed dual-mortar constraints would (a dof cannot be a slave of two
     *   constraints).
     *
     * - Type = contact: frictional contact of the slave surface against the
     *   master surface at finite deformation and large sliding, as a mortar
     *   penalty at the slave nodes. Segment-based mortar integration in the
     *   current configuration (auxiliary plane, clipping, triangles;
     *   contact/mortar_segment.h) gives per slave node j the weighted gap
     *   g_j = int N_j g dA / int N_j dA (g = (x_m - x_s) . n, n the slave's
     *   outward normal), p_j = eps_n <-g_j> (E4), and the weighted relative
     *   tangential increment since the last converged step; Coulomb friction
     *   (E5) by a tangential penalty and a nodal return map, stick if
     *   |t_tr| <= mu p_j, else t_j = mu p_j t_tr / |t_tr|, with the nodal
     *   tangential traction of the last converged step as history. The pair
     *   integrals are differentiated with Sacado over the pair's 24 nodal
     *   coordinates (segments, projections and normal included) and lifted
     *   into the node's variables (contact/contact_kernel.h), so the tangent
     *   is the exact derivative of the discrete residual (quadratic Newton
     *   away from stick/slip and contact-set switches). Nodal (rather than
     *   integration-point) penalties keep the pressure free of the
     *   point-to-point oscillation of over-constrained penalty mortar.
     *
     * Penalty: eps = (Penalty factor) x E_min / h, E_min the smaller Young's
     * modulus of the two bodies (small-strain value of their laws), h the slave
     * face size (sqrt of its reference area); factor 10 for contact, 100 for
     * tying by default; a positive 'Penalty' overrides.
     * Tangential eps_t = (Tangential penalty ratio, default 0.1) x eps.
     *
     * Search: each face's current bounding box grown by half its size on every
     * side; a Boost.Geometry R-tree over the master boxes, rebuilt at every
     * assembly, is queried with the slave boxes. No radius to tune: a pair whose
     * boxes are more than half a face apart cannot be in contact at penalty
     * penetrations, which are a small fraction of an element.
     *
     * Parallel: slave faces are those of locally owned and ghost cells (a
     * node's weighted gap needs every face around it); each owned slave node
     * is evaluated by its owner. Every rank gathers
     * the bounding box of its slave faces (one box per rank, all_gather); each
     * rank sends its locally owned master faces that meet another rank's box to
     * that rank (point to point, some_to_some) with positions, dofs and which of
     * their dofs are constrained. The slave rank assembles the pair and writes
     * master rows through the system's writable coupled rows. No rank holds more
     * than the master faces near its own slave faces.
     *
     * Signorini mode (METHOD 4.3): if the slave body is fully prescribed, its
     * rows are constrained and skipped, and the same machinery leaves only the
     * master side unknown; nothing to switch.
     *
     * Limits: Q1 faces (Finite element degree = 1).
     */
    class MortarCoupling : public Coupling<3>
    {
    public:
      enum class Type
      {
        tying,
        contact
      };

      static void
      declare_parameters(ParameterHandler &prm);
      void
      parse_parameters(ParameterHandler &prm) override;

      bool
      prepare(const SolidSystem<3> &system, const AffineConstraints<double> &constraints) override;
      void
      add_coupled_dofs(const SolidSystem<3> &system, IndexSet &dofs) const override;
      void
      add_sparsity_entries(const SolidSystem<3> &system, TrilinosWrappers::SparsityPattern &sp) const override;
      bool
      assemble(const SolidSystem<3> &           system,
               const AffineConstraints<double> &constraints,
               const AffineConstraints<double> &zero_constraints,
               TrilinosWrappers::SparseMatrix * matrix,
               TrilinosWrappers::MPI::Vector &  rhs,
               TrilinosWrappers::MPI::Vector &  residual) override;
      void
      commit_step(const SolidSystem<3> &system) override;
      /** The history: whether set up, the committed offset X_mesh -> x and the friction traction t_old. */
      void
      save_checkpoint(CheckpointOut &out) const override;
      void
      load_checkpoint(CheckpointIn &in) override;
      std::string
      report(const SolidSystem<3> &system) const override;
      /** contact: '<name>_traction' (vector) and '<name>_gap', '_pressure', '_slip'. */
      void
      output_fields(const SolidSystem<3> &system, std::vector<OutputField> &fields) const override;
      double
      normal_force(const SolidSystem<3> &system, const std::set<types::boundary_id> &slave_ids) const override
      {
        return normal_force(slave_ids, system.mpi_communicator);
      }
      /** Contact: the largest p_j of the slave nodes with a share in these faces (MPa). */
      double
      largest_normal_pressure(const SolidSystem<3> &system, const std::set<types::boundary_id> &slave_ids) const override;
      /** Contact: sum of the shares in these faces of A_j of the nodes with p_j > 0 (mm^2). */
      double
      contact_area(const SolidSystem<3> &system, const std::set<types::boundary_id> &slave_ids) const override;
      /** contact: active and slipping slave nodes, largest penetration, normal force. */
      void
      add_results(const SolidSystem<3> &system, std::vector<std::pair<std::string, double>> &results) const override;

      /**
       * Contact: sum over all ranks of int p_n dA over slave faces with these
       * boundary ids (all if empty) (N). Tying: the normal tie force on the
       * whole slave surface, positive where it pushes the slave away from the
       * master (the ids are ignored).
       */
      double
      normal_force(const std::set<types::boundary_id> &slave_boundaries, const MPI_Comm comm) const;
      /** Sum over all ranks of the contact force on the slave, int (-p n + t) dA (N). */
      Tensor<1, 3>
      total_force(const std::set<types::boundary_id> &slave_boundaries, const MPI_Comm comm) const;
      /** Largest penetration max(-g_n, 0) over all ranks (mm). */
      double
      max_penetration(const MPI_Comm comm) const;

      /** Active slave nodes owned by this rank at the last assembly (contact). */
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
      nodal_fields(const SolidSystem<3> &          system,
                   TrilinosWrappers::MPI::Vector &traction,
                   TrilinosWrappers::MPI::Vector &state) const;

      Type                          type = Type::contact;
      std::set<types::boundary_id>  slave_boundaries, master_boundaries;
      double                        penalty_factor  = 10.;
      double                        penalty         = 0.; // > 0: overrides the scaled value
      double                        friction_coefficient = 0.;
      double                        tangential_ratio = 0.1;
      unsigned int                  segment_degree  = 4;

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
      update_slave_faces(const SolidSystem<3> &system, const AffineConstraints<double> &constraints);
      void
      exchange_master_faces(const SolidSystem<3> &system, const AffineConstraints<double> &constraints);
      double
      pair_penalty(const SurfaceFace &slave, const SurfaceFace &master) const;
      void
      setup_tying();

      bool                                              initialized = false;
      /** Restored from a checkpoint before this process set the coupling up (load_checkpoint()). */
      bool                                              keep_committed_offset = false;
      std::vector<std::pair<typename DoFHandler<3>::active_cell_iterator, unsigned int>> slave_cells;
      std::vector<SurfaceFace>                          slave_faces;
      std::vector<SurfaceFace>                          master_faces; // near this rank's slave faces
      std::map<std::array<types::global_dof_index, 4>, unsigned int> master_index;
      std::set<std::pair<unsigned int, std::array<types::global_dof_index, 4>>> pairs;
      mutable std::set<std::pair<unsigned int, std::array<types::global_dof_index, 4>>> previous_pairs; // in the pattern
      /** Candidate pairs whose mortar points did not project: of the last assembly (contact, counted as not touching) or of the set-up (tying, not tied). */
      unsigned int unprojected_pairs = 0;
      /** Contact: the pairs in a fixed order, and for each owned slave node (by its x dof) its pairs and vertex. */
      std::vector<std::pair<unsigned int, std::array<types::global_dof_index, 4>>> pair_list;
      std::map<types::global_dof_index, std::vector<std::pair<unsigned int, unsigned int>>> node_pairs;
      std::vector<types::global_dof_index>
      node_variables(const std::vector<std::pair<unsigned int, unsigned int>> &around) const;
      std::vector<TyingPoint>                           tying_points;
      double                                            tying_normal_force = 0.;
      std::vector<ContactPoint>                         contact_points;
      TrilinosWrappers::MPI::Vector                     committed_offset; // X_mesh -> x at the last converged step
      TrilinosWrappers::MPI::Vector                     history;          // nodal t_old (ghosted)
    };
  } // namespace contact
} // namespace evar
