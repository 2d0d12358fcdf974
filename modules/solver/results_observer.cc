// Step observer "results": results.csv, the EVAR quantities of every converged
// step.
#include <deal.II/base/mpi.h>

#include <modules/core/atomic_file.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/parameter_tools.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/step_observer.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numeric>

namespace evar
{
  /**
   * results.csv in the output directory, one row per converged step (METHOD
   * section 6): stage, step, pseudo-time t, the stage's xi, the oversizing
   * D_G / D_Ao - 1 (published by the continuation stage, else the nominal
   * one of the model), the passive normal fixation forces F_prox and F_dist
   * (N) over the graft outer surface under the most proximal and the most
   * distal stent limb, the total normal contact force (N), the largest
   * penetration (mm), the active and slipping contact nodes of the contact
   * coupling, the prescribed dofs of the stent-graft bodies, Newton and
   * linear iterations of the step and the wall time since the start (s).
   * Every number with 12 significant digits.
   */
  class ResultsObserver : public StepObserver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Contact coupling",
        "",
        Patterns::Anything(),
        "The coupling (graft outer against vessel lumen) whose forces are reported; empty: none.");
      prm.declare_entry(
        "Stent-graft bodies",
        "stent, graft",
        Patterns::List(Patterns::Anything()),
        "Bodies whose prescribed dofs are counted (those of them that exist).");
      prm.declare_entry(
        "Proximal limb surface",
        "",
        Patterns::Anything(),
        "Slave surface of F_prox; empty: the graft outer surface under the most proximal limb "
        "of the EVAR model ('graft outer under limb 1').");
      prm.declare_entry(
        "Distal limb surface",
        "",
        Patterns::Anything(),
        "Slave surface of F_dist; empty: the graft outer surface under the most distal limb.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      contact   = Utilities::trim(prm.get("Contact coupling"));
      sg_names  = get_names(prm, "Stent-graft bodies");
      prox_text = Utilities::trim(prm.get("Proximal limb surface"));
      dist_text = Utilities::trim(prm.get("Distal limb surface"));
    }

    void
    initialize() override
    {
      const auto geo = get_model_geometry();
      if (!prox_text.empty())
        proximal =
          parse_surfaces(prox_text,
                         "Step observer results/Proximal limb surface");
      else if (geo && geo->has_stent_graft)
        proximal = {BoundaryIds::graft_outer_limb(0)};
      if (!dist_text.empty())
        distal = parse_surfaces(dist_text,
                                "Step observer results/Distal limb surface");
      else if (geo && geo->has_stent_graft)
        distal = {
          BoundaryIds::graft_outer_limb(geo->stent_graft.limbs.size() - 1)};
      nominal_oversizing = std::numeric_limits<double>::quiet_NaN();
      if (geo && geo->has_stent_graft && geo->has_vessel &&
          geo->vessel.reference_diameter > 0.)
        nominal_oversizing =
          geo->stent_graft.nominal_diameter / geo->vessel.reference_diameter -
          1.;
      const auto names = get_body_names();
      for (const auto &b : sg_names)
        if (std::find(names.begin(), names.end(), b) != names.end())
          sg_bodies.insert(get_body_id(b));
      if (!contact.empty())
        AssertThrow(find_coupling(contact) != nullptr,
                    ExcMessage("Step observer results/Contact coupling: '" +
                               contact + "' is not one of the 'Couplings'."));
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) == 0)
        AtomicFile(get_output_directory() + "/results.csv")
          << "stage,step,t,xi,oversizing,F_prox,F_dist,normal_force,max_penetration,active_contact_nodes,"
             "slipping_contact_nodes,constrained_sg_dofs,newton_iterations,linear_iterations,wall_time,force_level,"
             "stabilisation_force,stabilisation_work\n";
    }

    void
    after_step(const StepRecord &r) override
    {
      double f_prox = 0., f_dist = 0., force = 0., penetration = 0.,
             active = 0., slipping = 0.;
      if (!contact.empty())
        {
          const Coupling<3> *c = find_coupling(contact);
          if (c->active)
            {
              f_prox =
                proximal.empty() ? 0. : c->normal_force(get_system(), proximal);
              f_dist =
                distal.empty() ? 0. : c->normal_force(get_system(), distal);
              std::vector<std::pair<std::string, double>> values;
              c->add_results(get_system(), values);
              for (const auto &v : values)
                {
                  if (v.first == "normal_force")
                    force = v.second;
                  else if (v.first == "max_penetration")
                    penetration = v.second;
                  else if (v.first == "active_nodes")
                    active = v.second;
                  else if (v.first == "slipping_nodes")
                    slipping = v.second;
                }
            }
        }
      unsigned int constrained = 0;
      for (const auto &b : sg_bodies)
        if (r.constrained_dofs.count(b))
          constrained += r.constrained_dofs.at(b);
      const unsigned int linear = std::accumulate(r.linear_iterations.begin(),
                                                  r.linear_iterations.end(),
                                                  0u);
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) != 0)
        return;
      AtomicFile out(get_output_directory() + "/results.csv",
                     AtomicFile::append);
      out << r.stage << ',' << r.step << std::setprecision(12) << ',' << r.time
          << ',' << r.xi << ',' << get_result("oversizing", nominal_oversizing)
          << ',' << f_prox << ',' << f_dist << ',' << force << ','
          << penetration << ',' << active << ',' << slipping << ','
          << constrained << ',' << r.newton_iterations << ',' << linear << ','
          << r.wall_time << ',' << r.force_level << ',' << r.stabilisation_force
          << ',' << r.stabilisation_work << '\n';
    }

  private:
    std::string                  contact, prox_text, dist_text;
    std::vector<std::string>     sg_names;
    std::set<types::material_id> sg_bodies;
    std::set<types::boundary_id> proximal, distal;
    double                       nominal_oversizing = 0.;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    ResultsObserver,
    "results",
    "results.csv: stage, xi, oversizing, F_prox, F_dist, total normal contact force, largest "
    "penetration, active and slipping contact nodes, prescribed SG dofs, Newton and linear "
    "iterations, wall time, force level f_e and the automatic stabilisation's force and work of every "
    "converged step (METHOD section 6).")
} // namespace evar
