#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <contact/contact_kernel.h>
#include <contact/mortar_segment.h>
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
      std::array<Point<3>, 4> X; // stress-free reference positions
      std::array<Point<3>, 4> x; // current positions
      std::array<Point<3>, 4>
        x_old; // current positions at the last converged step
      std::array<bool, 12> constrained{};
      types::material_id   body           = 0;
      types::boundary_id   boundary       = 0;
      double               youngs_modulus = 0.; // of its body (MPa)
      double               size = 0.; // sqrt of the reference area (mm)

      /** Identity of the face within a run (its four vertices' first dofs). */
      std::array<types::global_dof_index, 4>
      key() const;
      /** Current bounding box, grown by @p growth times the face size (its
       * largest vertex distance) on every side. */
      BoundingBox<3>
      search_box(const double growth = 0.5) const;

      static constexpr unsigned int n_doubles = 12 * 5 + 4;
      void
      pack(std::vector<double> &buffer) const;
      void
      unpack(const double *data);
    };


    /**
     * The mortar interface shared by the two mortar couplings (as 4C keeps
     * src/mortar apart from src/contact): a slave surface and a master
     * surface of the SolidSystem (boundary ids or surface names), their
     * faces at the current state (SurfaceFace), the search and the exchange
     * of master faces between ranks, the penalty scaling and the committed
     * configuration of the last converged step. MortarTying
     * (contact/mortar_tying.h, METHOD (E3)) and MortarContact
     * (contact/mortar_contact.h, (E4), (E5)) add what they integrate.
     *
     * Per prepare(): the slave faces (of locally owned cells, and of ghost
     * cells where a coupling needs every face around an owned node), the
     * master faces near this rank's slave faces, then the coupling's pairs
     * (update_pairs()).
     *
     * Penalty: eps = (Penalty factor) x E_min / h, E_min the smaller Young's
     * modulus of the two bodies (small-strain value of their laws), h the
     * slave face size (sqrt of its reference area); the factor's default is
     * the coupling's (100 for tying, 10 for contact); a positive 'Penalty'
     * overrides.
     *
     * Search: each face's current bounding box grown by half its size on
     * every side; a Boost.Geometry R-tree over the master boxes, rebuilt at
     * every assembly, is queried with the slave boxes. No radius to tune: a
     * pair whose boxes are more than half a face apart cannot be in contact
     * at penalty penetrations, which are a small fraction of an element.
     *
     * Parallel: every rank gathers the bounding box of its slave faces (one
     * box per rank, all_gather); each rank sends its locally owned master
     * faces that meet another rank's box to that rank (point to point,
     * some_to_some) with positions, dofs and which of their dofs are
     * constrained. The slave rank assembles the pair and writes master rows
     * through the system's writable coupled rows. No rank holds more than the
     * master faces near its own slave faces.
     *
     * Limits: Q1 faces (Finite element degree = 1).
     */
    class MortarInterface : public Coupling<3>
    {
    public:
      /** Slave and master surface, penalty and segment quadrature. */
      static void
      declare_parameters(ParameterHandler &prm);
      void
      parse_parameters(ParameterHandler &prm) override;

      /** Faces, master exchange, then the coupling's pairs; true if the pattern
       * must grow. */
      bool
      prepare(const SolidSystem<3>            &system,
              const AffineConstraints<double> &constraints) override;
      /** The master dofs of the current pairs (their rows are written here). */
      void
      add_coupled_dofs(const SolidSystem<3> &system,
                       IndexSet             &dofs) const override;
      /** The committed configuration (X_mesh -> x) of the converged step. */
      void
      commit_step(const SolidSystem<3> &system) override;
      /** Whether set up, and the committed configuration. */
      void
      save_checkpoint(CheckpointOut &out) const override;
      void
      load_checkpoint(CheckpointIn &in) override;

      std::set<types::boundary_id> slave_boundaries, master_boundaries;
      double                       penalty_factor = 10.;
      double       penalty        = 0.; // > 0: overrides the scaled value
      unsigned int segment_degree = 4;

    protected:
      /** The default of 'Penalty factor'. */
      virtual double
      default_penalty_factor() const = 0;
      /** Whether the slave faces of ghost cells are needed (weighted nodal
       * quantities). */
      virtual bool
      uses_ghost_slave_faces() const = 0;
      /**
       * Whether a checkpoint written after this coupling was set up may be
       * read into one that is not set up yet (its next prepare() then keeps
       * the committed configuration): true unless the set-up depends on the
       * state at the moment it happened (tying).
       */
      virtual bool
      can_set_up_after_restart() const = 0;
      /**
       * The pairs (slave face, master key) after the faces were updated;
       * @p first: the first prepare() of this coupling. Returns whether the
       * sparsity pattern must be rebuilt.
       */
      virtual bool
      update_pairs(const SolidSystem<3> &system, const bool first) = 0;

      /** eps of a pair (MPa/mm). */
      double
      pair_penalty(const SurfaceFace &slave, const SurfaceFace &master) const;

      /** Add a pair's local residual and tangent, skipping constrained rows. */
      static void
      distribute(const std::array<types::global_dof_index, 24> &dofs,
                 const std::array<bool, 24>                    &constrained,
                 const std::array<double, 24>                  &R,
                 const FullMatrix<double>                      *K,
                 TrilinosWrappers::SparseMatrix                *matrix,
                 TrilinosWrappers::MPI::Vector                 &rhs,
                 TrilinosWrappers::MPI::Vector                 &residual);

      /** The bilinear map of four positions. */
      template <typename Number>
      static BilinearFace<Number>
      bilinear(const std::array<Point<3>, 4> &x)
      {
        BilinearFace<Number> f;
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int d = 0; d < 3; ++d)
            f.x[v][d] = x[v][d];
        return f;
      }

      /** Q1 face shape functions at xi. */
      static std::array<double, 4>
      shape(const Tensor<1, 2> &xi)
      {
        return {{(1 - xi[0]) * (1 - xi[1]),
                 xi[0] * (1 - xi[1]),
                 (1 - xi[0]) * xi[1],
                 xi[0] * xi[1]}};
      }

      bool initialized = false;
      /** Restored from a checkpoint before this process set the coupling up
       * (load_checkpoint()). */
      bool keep_committed_offset = false;
      std::vector<
        std::pair<typename DoFHandler<3>::active_cell_iterator, unsigned int>>
                               slave_cells;
      std::vector<SurfaceFace> slave_faces;
      std::vector<SurfaceFace> master_faces; // near this rank's slave faces
      std::map<std::array<types::global_dof_index, 4>, unsigned int>
        master_index;
      std::set<std::pair<unsigned int, std::array<types::global_dof_index, 4>>>
        pairs;
      /** The pairs in the sparsity pattern: the current pairs when it was
       * built, and those a coupling adds as a margin (contact, whose pairs
       * change with the motion); add_coupled_dofs() keeps those whose master
       * face is known. */
      mutable std::set<
        std::pair<unsigned int, std::array<types::global_dof_index, 4>>>
        previous_pairs;
      /** The growth of the slave faces' search boxes (search_box()) for the
       * exchange of master faces: the coupling's widest search. */
      double exchange_growth = 0.5;
      /** Candidate pairs whose mortar points did not project: of the last
       * assembly (contact, counted as not touching) or of the set-up (tying,
       * not tied). */
      unsigned int unprojected_pairs = 0;
      /** X_mesh -> x at the last converged step (ghosted). */
      TrilinosWrappers::MPI::Vector committed_offset;

    private:
      void
      update_slave_faces(const SolidSystem<3>            &system,
                         const AffineConstraints<double> &constraints);
      void
      exchange_master_faces(const SolidSystem<3>            &system,
                            const AffineConstraints<double> &constraints);
    };
  } // namespace contact
} // namespace evar
