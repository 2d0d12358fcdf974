#include <deal.II/base/mpi.h>

#include <modules/core/geometry_ids.h>
#include <morphing/placement_stage.h>
#include <morphing/stent_graft_stage_tools.h>

namespace evar
{
  /**
   * Pressure switch (METHOD 4.4): before deployment the systolic pressure
   * acts on the vessel lumen not covered by the graft and on the graft
   * lumen, none on the covered vessel lumen (the sac is excluded). At the
   * stage start the covered part of the vessel lumen is computed from the
   * placed SG and those faces get the boundary id of 'vessel lumen covered'
   * (BoundaryIds::lumen_covered); the cell field 'covered_lumen' of the
   * output shows it. Definition: a vessel lumen face is covered if the
   * nearest point of C_T (the centreline of the placed SG, from the
   * placement stage) to the face centre (current position) lies strictly
   * inside C_T, i.e. the face lies between the planes normal to the SG axis
   * at its two ends. The loads are switched by the stage's 'Load values'
   * (e.g. 'lumen pressure: 80 + 50*xi; covered lumen pressure: 80*(1 - xi);
   * graft pressure: 130*xi' in mmHg), over the stage's steps; the SG stays
   * where placement put it (list it in 'Held bodies').
   */
  class PressureSwitchStage : public Stage
  {
  public:
    void
    check_prerequisites(const std::vector<const Stage *> &before) const override
    {
      AssertThrow(
        find_last_stage<PlacementStage>(before) != nullptr,
        ExcMessage(
          "Stage " + settings().name +
          " (pressure switch) needs a placement stage before it in 'Stages': the covered "
          "lumen is computed from the placed stent-graft."));
    }

    void
    start() override
    {
      const auto *p = find_last_stage<PlacementStage>(get_stages_before());
      const ControlCurve &c_t = p->target_curve();
      const double        L   = c_t.length();
      unsigned int        n   = 0;
      relabel_boundary_faces([&](const auto              &cell,
                                 const unsigned int       f,
                                 const types::boundary_id id) {
        if (id != BoundaryIds::lumen)
          return id;
        const double s = stent_graft::projected_arc_length(
          c_t, get_system().current_face_centre(cell, f));
        if (s > 0. && s < L)
          {
            n += cell->is_locally_owned() ? 1 : 0;
            return BoundaryIds::lumen_covered;
          }
        return id;
      });
      get_pcout()
        << "  pressure switch: "
        << Utilities::MPI::sum(n, get_mpi_communicator())
        << " vessel lumen faces covered by the stent-graft (now 'vessel lumen covered')"
        << std::endl;
    }
  };

  EVAR_REGISTER_STAGE(
    PressureSwitchStage,
    "pressure switch",
    "Pressure switch (METHOD 4.4): the vessel lumen covered by the placed SG becomes "
    "'vessel lumen covered' (zero pressure), the loads change by the stage's 'Load values'.")
} // namespace evar
