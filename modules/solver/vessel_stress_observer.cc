// Step observer "vessel stress": von Mises stress and largest principal
// Green-Lagrange strain of the vessel, largest value and percentile per region.
#include <deal.II/base/mpi.h>

#include <deal.II/fe/fe_values.h>

#include <modules/core/atomic_file.h>
#include <modules/core/distributed_quantile.h>
#include <modules/core/output_writer.h>
#include <modules/core/parameter_tools.h>
#include <modules/core/solid_system.h>
#include <modules/core/tensor_utilities.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/step_observer.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace evar
{
  /**
   * vessel_stress.csv in the output directory, one row per converged step
   * (METHOD section 6): stage, step, t, xi and per region R (default
   * proximal_landing, neck, sac, distal_landing) the columns
   *   R_von_mises_max, R_von_mises_pNN   von Mises Cauchy stress (MPa),
   *   R_E_max, R_E_pNN                   largest principal Green-Lagrange
   * strain of the total F = F_u F_p (1), R_Eu_max, R_Eu_pNN                 the
   * same of F_u alone (1), R_cells                            vessel cells in R
   * (all ranks), the largest value and the NN-th weighted percentile over the
   * cells of R (NN = 'Percentile').
   *
   * Values are cell averages over the quadrature points, the same as the
   * field output (CellResults). Which configuration the strain is measured
   * from, given MULF (METHOD 4.1): the vessel mesh is the imaged,
   * pressurised geometry, and after the prestress stage its reference
   * configuration X_ref is that MULF-updated geometry with the prestress
   * deformation gradient F_p at every quadrature point. E (columns R_E_*) is
   * that of the total F = F_u F_p, i.e. measured from the (virtual,
   * incompatible) stress-free state MULF implies; it is what the field
   * output 'max_principal_green_lagrange' shows. Eu (columns R_Eu_*) is that
   * of F_u = I + Grad_X u alone, measured from the MULF-updated reference
   * X_ref, i.e. the strain since the imaged state (zero after the prestress
   * stage; for F-bar bodies without the F-bar modification).
   *
   * Regions: a cell belongs to region R if the arc length s of its centre
   * (mesh position) on the vessel centreline lies in R's range; s is that of
   * the closest cross-section (Centreline::closest_section, within one outer
   * diameter) plus the projection on its tangent. Default ranges from the
   * model geometry (CentrelineRegions): proximal_landing and distal_landing
   * are the landing zones; neck from the end of the proximal landing zone to
   * the start of the straight sac axis (the neck bend of the synthetic AAA);
   * sac from there to the start of the distal landing zone. A region whose
   * range is unknown (e.g. the neck of a straight tube) has no cells and
   * NaN values.
   *
   * Percentile: the smallest cell value q whose cells at or below q carry
   * at least NN % of the region's weight; weights are the cells' reference
   * volumes ('Weighting = volume', default) or 1 per cell ('cells'). Computed
   * in parallel by bisection on the value with one reduction per iteration
   * (weighted_quantiles(), modules/core/distributed_quantile.h); no values
   * are gathered. Every number with 12 significant digits.
   */
  class VesselStressObserver : public StepObserver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry("Vessel bodies",
                        "wall, ilt",
                        Patterns::List(Patterns::Anything()),
                        "Bodies of the vessel (those of them that exist).");
      prm.declare_entry(
        "Regions",
        "",
        Patterns::Anything(),
        "Regions as 'name: s_begin, s_end; ...' in arc length (mm) along the vessel "
        "centreline; empty: proximal_landing, neck, sac, distal_landing from the model geometry.");
      prm.declare_entry(
        "Percentile",
        "95",
        Patterns::Double(0., 100.),
        "The percentile NN of the columns R_*_pNN (in (0, 100]).");
      prm.declare_entry(
        "Weighting",
        "volume",
        Patterns::Selection("volume|cells"),
        "Weights of the percentile: the cells' reference volumes, or one per cell.");
      prm.declare_entry(
        "File name",
        "vessel_stress.csv",
        Patterns::Anything(),
        "CSV file in the output directory. Columns: stage, step, t, xi, and per region R: "
        "R_von_mises_max, R_von_mises_pNN (MPa), R_E_max, R_E_pNN (largest principal "
        "Green-Lagrange strain of F = F_u F_p, from the MULF stress-free state), R_Eu_max, "
        "R_Eu_pNN (of F_u, from the MULF-updated reference), R_cells.");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      body_names   = get_names(prm, "Vessel bodies");
      regions_text = Utilities::trim(prm.get("Regions"));
      percentile   = prm.get_double("Percentile");
      AssertThrow(percentile > 0.,
                  ExcMessage(
                    "Step observer vessel stress/Percentile must be > 0."));
      by_volume = prm.get("Weighting") == "volume";
      file_name = Utilities::trim(prm.get("File name"));
    }

    void
    initialize() override
    {
      const auto geo = get_model_geometry();
      AssertThrow(
        geo && geo->has_vessel,
        ExcMessage(
          "Step observer vessel stress needs the EVAR model with a vessel (its centreline)."));
      const auto &centreline = geo->vessel.centreline;
      regions.clear();
      if (regions_text.empty())
        {
          const auto &g         = geo->vessel.regions;
          using Range           = CentrelineRegions::Range;
          const double neck_end = g.sac_straight.valid() ?
                                    g.sac_straight.begin :
                                    std::numeric_limits<double>::quiet_NaN();
          regions.emplace_back("proximal_landing", g.proximal_landing);
          regions.emplace_back("neck",
                               g.proximal_landing.valid() &&
                                   g.sac_straight.valid() ?
                                 Range{g.proximal_landing.end, neck_end} :
                                 Range{});
          const double sac_begin =
            g.sac_straight.valid() ? neck_end : g.proximal_landing.end;
          regions.emplace_back("sac",
                               g.proximal_landing.valid() &&
                                   g.distal_landing.valid() &&
                                   sac_begin < g.distal_landing.begin ?
                                 Range{sac_begin, g.distal_landing.begin} :
                                 Range{});
          regions.emplace_back("distal_landing", g.distal_landing);
        }
      else
        for (const auto &item : Utilities::split_string_list(regions_text, ';'))
          {
            const auto parts = Utilities::split_string_list(item, ':');
            AssertThrow(parts.size() == 2,
                        ExcMessage("Step observer vessel stress/Regions: '" +
                                   item + "' is not 'name: s_begin, s_end'."));
            const auto range = Utilities::split_string_list(parts[1], ',');
            AssertThrow(range.size() == 2,
                        ExcMessage("Step observer vessel stress/Regions: '" +
                                   item + "' needs two arc lengths."));
            CentrelineRegions::Range r;
            r.begin = Utilities::string_to_double(range[0]);
            r.end   = Utilities::string_to_double(range[1]);
            regions.emplace_back(parts[0], r);
          }

      double radius = 4. * geo->vessel.reference_diameter;
      if (!geo->vessel.outer_diameters.empty())
        radius = *std::max_element(geo->vessel.outer_diameters.begin(),
                                   geo->vessel.outer_diameters.end());
      AssertThrow(
        radius > 0.,
        ExcMessage(
          "Step observer vessel stress: the vessel's diameter is unknown."));

      std::set<types::material_id> bodies;
      const auto                  &names = get_body_names();
      for (const auto &b : body_names)
        if (std::find(names.begin(), names.end(), b) != names.end())
          bodies.insert(get_body_id(b));
      // The regions of every locally owned vessel cell, fixed for the run.
      cell_regions.clear();
      for (const auto &cell : get_system().dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() && bodies.count(cell->material_id()))
          {
            const Point<3>     p = cell->center();
            const unsigned int j = centreline.closest_section(p, radius);
            if (j == numbers::invalid_unsigned_int)
              continue;
            const double s =
              centreline.arc_length(j) +
              (p - centreline.get_points()[j]) * centreline.tangent(j);
            std::vector<unsigned int> in;
            for (unsigned int r = 0; r < regions.size(); ++r)
              if (regions[r].second.valid() && regions[r].second.contains(s))
                in.push_back(r);
            if (!in.empty())
              cell_regions.emplace_back(cell, in);
          }

      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) != 0)
        return;
      std::ostringstream nn;
      nn << percentile;
      std::string tag = nn.str();
      std::replace(tag.begin(), tag.end(), '.', '_');
      AtomicFile out(get_output_directory() + "/" + file_name);
      out << "stage,step,t,xi";
      for (const auto &r : regions)
        for (const std::string q : {"von_mises", "E", "Eu"})
          out << ',' << r.first << '_' << q << "_max," << r.first << '_' << q
              << "_p" << tag;
      for (const auto &r : regions)
        out << ',' << r.first << "_cells";
      out << '\n';
    }

    void
    after_step(const StepRecord &rec) override
    {
      const auto        &system = get_system();
      const MPI_Comm     comm   = get_mpi_communicator();
      const unsigned int n_r = regions.size(), n_q = 3;
      // Samples per (region, quantity): (value, weight).
      std::vector<std::vector<std::pair<double, double>>> samples(n_r * n_q);
      std::vector<double>                                 largest(n_r * n_q,
                                  -std::numeric_limits<double>::max()),
        count(n_r, 0.);
      CellResults                      cell_results(system);
      FEValues<3>                      fe_values(system.reference_mapping(),
                            system.fe,
                            system.quadrature,
                            update_gradients | update_JxW_values);
      const FEValuesExtractors::Vector u(0);
      std::vector<Tensor<2, 3>>        grad_u(system.quadrature.size());
      for (const auto &entry : cell_regions)
        {
          const auto           &cell = entry.first;
          SymmetricTensor<2, 3> sigma, E;
          double                J = 0.;
          cell_results.average(cell, sigma, E, J);
          fe_values.reinit(cell);
          fe_values[u].get_function_gradients(system.solution, grad_u);
          SymmetricTensor<2, 3> Eu;
          double                volume = 0.;
          for (unsigned int q = 0; q < grad_u.size(); ++q)
            {
              Tensor<2, 3> F = grad_u[q];
              for (unsigned int d = 0; d < 3; ++d)
                F[d][d] += 1.;
              Eu +=
                0.5 *
                (symmetrize(transpose(F) * F) - unit_symmetric_tensor<3>()) /
                double(grad_u.size());
              volume += fe_values.JxW(q);
            }
          const double values[3] = {von_mises(sigma),
                                    eigenvalues(E)[0],
                                    eigenvalues(Eu)[0]};
          const double w         = by_volume ? volume : 1.;
          for (const unsigned int r : entry.second)
            {
              count[r] += 1.;
              for (unsigned int k = 0; k < n_q; ++k)
                {
                  samples[n_q * r + k].emplace_back(values[k], w);
                  largest[n_q * r + k] =
                    std::max(largest[n_q * r + k], values[k]);
                }
            }
        }
      const auto quantiles =
        weighted_quantiles(samples, percentile / 100., comm);
      std::vector<double> global_largest(largest.size()),
        global_count(count.size());
      Utilities::MPI::max(largest, comm, global_largest);
      Utilities::MPI::sum(count, comm, global_count);
      if (Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      AtomicFile out(get_output_directory() + "/" + file_name,
                     AtomicFile::append);
      out << rec.stage << ',' << rec.step << std::setprecision(12) << ','
          << rec.time << ',' << rec.xi;
      for (unsigned int r = 0; r < n_r; ++r)
        for (unsigned int k = 0; k < n_q; ++k)
          {
            const bool empty = global_count[r] == 0.;
            out << ','
                << (empty ? std::numeric_limits<double>::quiet_NaN() :
                            global_largest[n_q * r + k])
                << ',' << quantiles[n_q * r + k];
          }
      for (unsigned int r = 0; r < n_r; ++r)
        out << ',' << global_count[r];
      out << '\n';
    }

  private:
    std::vector<std::string> body_names;
    std::string              regions_text, file_name;
    double                   percentile = 95.;
    bool                     by_volume  = true;
    std::vector<std::pair<std::string, CentrelineRegions::Range>> regions;
    std::vector<
      std::pair<DoFHandler<3>::active_cell_iterator, std::vector<unsigned int>>>
      cell_regions;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    VesselStressObserver,
    "vessel stress",
    "vessel_stress.csv: per converged step and vessel region (proximal and distal landing "
    "zones, neck, sac) the largest value and a volume-weighted percentile of the von "
    "Mises Cauchy stress and of the largest principal Green-Lagrange strain (METHOD "
    "section 6).")
} // namespace evar
