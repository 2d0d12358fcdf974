// Step observer "fixation": fixation.csv, the normal fixation force and the
// contact pressure under every stent limb per converged step.
#include <deal.II/base/mpi.h>

#include <modules/core/atomic_file.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/surface_measures.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/step_observer.h>

#include <fstream>
#include <iomanip>
#include <limits>

namespace evar
{
  /**
   * fixation.csv in the output directory, one row per converged step
   * (METHOD section 6): stage, step, t, xi, then per limb k = 1 (most
   * proximal) .. n (most distal) the columns
   *   F_<k>        normal fixation force int p_n dA over the limb's surface
   * (N), p_max_<k>    largest nodal contact pressure p_j there (MPa),
   *   p_mean_<k>   F_<k> / A_<k>, the mean over the whole limb surface (MPa),
   *   A_contact_<k> area in contact (nodal mortar areas with p_j > 0, mm^2),
   *   A_<k>        current area of the limb surface (mm^2).
   * F_1 is F_prox and F_n is F_dist of results.csv. The limb surfaces are
   * those of the EVAR model (graft outer under limb k, boundary ids
   * graft_outer_limb(k - 1)) or 'Limb surfaces'. Forces and pressures are the
   * contact coupling's at its last assembly (the converged state), in the
   * current configuration; areas are those of the bilinear faces through the
   * current vertices. Every number with 12 significant digits.
   */
  class FixationObserver : public StepObserver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Contact coupling",
        "graft vessel",
        Patterns::Anything(),
        "The contact coupling (graft outer against vessel lumen) whose pressure is integrated.");
      prm.declare_entry(
        "Limb surfaces",
        "",
        Patterns::Anything(),
        "The surfaces of the columns, separated by ';', each a surface list (names or ids, "
        "e.g. 'graft outer under limb 1; graft outer under limb 2' or '6; 7'); empty: the graft "
        "outer surface under every stent limb of the EVAR model, proximal first.");
      prm.declare_entry(
        "File name",
        "fixation.csv",
        Patterns::Anything(),
        "Name of the CSV file in the output directory. Columns: stage, step, t, xi, and per limb "
        "k (1 = proximal): F_k (N), p_max_k (MPa), p_mean_k = F_k / A_k (MPa), A_contact_k "
        "(mm^2), A_k (mm^2).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      coupling  = Utilities::trim(prm.get("Contact coupling"));
      limb_text = Utilities::trim(prm.get("Limb surfaces"));
      file_name = Utilities::trim(prm.get("File name"));
    }

    void
    initialize() override
    {
      AssertThrow(find_coupling(coupling) != nullptr,
                  ExcMessage("Step observer fixation/Contact coupling: '" +
                             coupling + "' is not one of the 'Couplings'."));
      limbs.clear();
      if (!limb_text.empty())
        for (const auto &item : Utilities::split_string_list(limb_text, ';'))
          limbs.push_back(
            parse_surfaces(item, "Step observer fixation/Limb surfaces"));
      else
        {
          const auto geo = get_model_geometry();
          AssertThrow(
            geo && geo->has_stent_graft,
            ExcMessage(
              "Step observer fixation: without an EVAR model with a stent-graft, set "
              "'Limb surfaces'."));
          for (unsigned int k = 0; k < geo->stent_graft.limbs.size(); ++k)
            limbs.push_back({BoundaryIds::graft_outer_limb(k)});
        }
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) != 0)
        return;
      AtomicFile out(get_output_directory() + "/" + file_name);
      out << "stage,step,t,xi";
      for (unsigned int k = 1; k <= limbs.size(); ++k)
        out << ",F_" << k << ",p_max_" << k << ",p_mean_" << k << ",A_contact_"
            << k << ",A_" << k;
      out << '\n';
    }

    void
    after_step(const StepRecord &r) override
    {
      const Coupling<3>                 *c = find_coupling(coupling);
      std::vector<std::array<double, 5>> values;
      for (const auto &ids : limbs)
        {
          const double area = current_surface_area(get_system(), ids);
          double       f = 0., p_max = 0., a_contact = 0.;
          if (c->active)
            {
              f         = c->normal_force(get_system(), ids);
              p_max     = c->largest_normal_pressure(get_system(), ids);
              a_contact = c->contact_area(get_system(), ids);
            }
          values.push_back(
            {{f,
              p_max,
              area > 0. ? f / area : std::numeric_limits<double>::quiet_NaN(),
              a_contact,
              area}});
        }
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) != 0)
        return;
      AtomicFile out(get_output_directory() + "/" + file_name,
                     AtomicFile::append);
      out << r.stage << ',' << r.step << std::setprecision(12) << ',' << r.time
          << ',' << r.xi;
      for (const auto &v : values)
        for (const double x : v)
          out << ',' << x;
      out << '\n';
    }

  private:
    std::string                               coupling, limb_text, file_name;
    std::vector<std::set<types::boundary_id>> limbs;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    FixationObserver,
    "fixation",
    "fixation.csv: per converged step and stent limb the normal fixation force (N), the "
    "largest and the mean contact pressure (MPa), the contact area and the limb surface "
    "area (mm^2) on the graft outer surface under the limb (METHOD section 6).")
} // namespace evar
