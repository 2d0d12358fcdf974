#include <deal.II/base/mpi.h>

#include <morphing/curve_frames.h>
#include <morphing/stent_graft_stage_tools.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evar
{
  namespace stent_graft
  {
    const ModelGeometry &
    model_geometry(const std::shared_ptr<const ModelGeometry> &geometry,
                   const std::string                          &stage)
    {
      AssertThrow(
        geometry && geometry->has_vessel && geometry->has_stent_graft,
        ExcMessage(
          "Stage " + stage +
          " needs the EVAR model with a vessel and a stent-graft: 'Mesh/Type = EVAR model', "
          "'Geometry/Vessel source' not 'none' and 'Geometry/Stent-graft = true'."));
      return *geometry;
    }

    ControlCurve
    initial_curve(const ModelGeometry &geometry)
    {
      return ControlCurve(geometry.stent_graft.control_curve.get_points());
    }

    double
    default_landing_position(const ModelGeometry &geometry)
    {
      AssertThrow(
        geometry.vessel.regions.proximal_landing.valid(),
        ExcMessage(
          "The vessel has no known proximal landing zone: give 'Proximal landing position'."));
      return geometry.vessel.regions.proximal_landing.begin;
    }

    ControlCurve
    target_curve(const ModelGeometry &geometry,
                 const double         s0,
                 const std::string   &parameter)
    {
      const Centreline &c_i    = geometry.stent_graft.control_curve;
      const double      length = geometry.vessel.centreline.length();
      AssertThrow(
        s0 >= 0. && s0 + c_i.length() <= length + 1e-9,
        ExcMessage(
          parameter + " = " + std::to_string(s0) +
          " mm puts the stent-graft (length " + std::to_string(c_i.length()) +
          " mm) outside the vessel: the landing span must lie within the vessel "
          "centreline, arc length 0 to " +
          std::to_string(length) + " mm."));
      return ControlCurve(
        geometry.vessel.centreline
          .sub_curve(s0, std::min(c_i.length(), length - s0), c_i.size())
          .get_points());
    }

    double
    projected_arc_length(const ControlCurve &curve, const Point<3> &p)
    {
      const auto &x    = curve.points();
      double      best = std::numeric_limits<double>::max(), s_best = 0.;
      for (unsigned int k = 0; k + 1 < x.size(); ++k)
        {
          const Tensor<1, 3> e  = x[k + 1] - x[k];
          const double       le = e.norm();
          const double       a  = ((p - x[k]) * e) / (le * le);
          const double       ac = std::clamp(a, 0., 1.);
          const double       d  = p.distance(x[k] + ac * e);
          if (d < best - 1e-12)
            {
              best = d;
              // Beyond an end point: report how far beyond (outside [0,
              // length]).
              if (k == 0 && a < 0.)
                s_best = a * le;
              else if (k + 2 == x.size() && a > 1.)
                s_best = curve.arc_length(k) + a * le;
              else
                s_best = curve.arc_length(k) + ac * le;
            }
        }
      return s_best;
    }

    unsigned int
    slab_of(const ControlCurve              &curve,
            const std::vector<Tensor<1, 3>> &t,
            const Point<3>                  &p)
    {
      const auto        &x    = curve.points();
      const unsigned int n    = x.size();
      unsigned int       best = numbers::invalid_unsigned_int;
      double             dist = std::numeric_limits<double>::max();
      for (unsigned int j = 0; j < n; ++j)
        {
          const double a       = (p - x[j]) * t[j];
          const double h_minus = j == 0 ? 0. : 0.5 * x[j].distance(x[j - 1]);
          const double h_plus = j + 1 == n ? 0. : 0.5 * x[j + 1].distance(x[j]);
          if (a >= -h_minus - 1e-12 && a <= h_plus + 1e-12 &&
              p.distance(x[j]) < dist)
            {
              dist = p.distance(x[j]);
              best = j;
            }
        }
      return best;
    }

    namespace
    {
      /** Distance of @p p from the tangent line of curve point j. */
      double
      radius_about(const ControlCurve              &curve,
                   const std::vector<Tensor<1, 3>> &t,
                   const unsigned int               j,
                   const Point<3>                  &p)
      {
        const Tensor<1, 3> q = p - curve.point(j);
        return (q - (q * t[j]) * t[j]).norm();
      }
    } // namespace

    std::vector<double>
    lumen_radius_along(const SolidSystem<3>               &system,
                       const ControlCurve                 &curve,
                       const std::set<types::boundary_id> &lumen_ids)
    {
      const unsigned int  n = curve.n_points();
      const auto          t = curve_tangents(curve.points());
      std::vector<double> r(n, std::numeric_limits<double>::infinity());
      for (const auto &cell : system.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                lumen_ids.count(cell->face(f)->boundary_id()))
              for (const unsigned int v : cell->face(f)->vertex_indices())
                {
                  Point<3> p;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      const auto dof = cell->face(f)->vertex_dof_index(v, d);
                      p[d]           = cell->face(f)->vertex(v)[d] +
                             system.reference_shift[dof] + system.solution[dof];
                    }
                  const unsigned int j = slab_of(curve, t, p);
                  if (j != numbers::invalid_unsigned_int)
                    r[j] = std::min(r[j], radius_about(curve, t, j, p));
                }
      std::vector<double> r_min(n);
      Utilities::MPI::min(r, system.mpi_communicator, r_min);
      // Slabs are thinner than the lumen's node rings: interpolate linearly
      // between the nearest slabs that hold lumen nodes.
      unsigned int last = numbers::invalid_unsigned_int;
      for (unsigned int j = 0; j < n; ++j)
        if (std::isfinite(r_min[j]))
          {
            if (last != numbers::invalid_unsigned_int)
              for (unsigned int k = last + 1; k < j; ++k)
                r_min[k] = r_min[last] + (r_min[j] - r_min[last]) *
                                           double(k - last) / double(j - last);
            last = j;
          }
      return r_min;
    }

    std::vector<double>
    diameter_profile(const SolidSystem<3>               &system,
                     const std::set<types::material_id> &bodies,
                     const ControlCurve                 &curve)
    {
      const unsigned int  n = curve.n_points();
      const auto          t = curve_tangents(curve.points());
      std::vector<double> sum(2 * n, 0.);
      for (const auto &node : system.nodes)
        if (node.owned && bodies.count(node.body))
          {
            const Point<3>     p = system.current_position(node);
            const unsigned int j = slab_of(curve, t, p);
            if (j == numbers::invalid_unsigned_int)
              continue;
            sum[j] += 2. * radius_about(curve, t, j, p);
            sum[n + j] += 1.;
          }
      std::vector<double> total(2 * n);
      Utilities::MPI::sum(sum, system.mpi_communicator, total);
      std::vector<double> d(n, std::numeric_limits<double>::quiet_NaN());
      for (unsigned int j = 0; j < n; ++j)
        if (total[n + j] > 0.)
          d[j] = total[j] / total[n + j];
      return d;
    }

    void
    declare_morpher_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Morphing");
      MorpherParameters::declare_parameters(prm);
      prm.leave_subsection();
    }

    void
    parse_morpher_parameters(ParameterHandler  &prm,
                             MorpherParameters &parameters)
    {
      prm.enter_subsection("Morphing");
      parameters.parse_parameters(prm);
      prm.leave_subsection();
    }

    std::set<types::material_id>
    body_ids(
      const std::vector<std::string>                               &names,
      const std::vector<std::string>                               &known,
      const std::function<types::material_id(const std::string &)> &id_of,
      const std::string                                            &parameter)
    {
      AssertThrow(!names.empty(),
                  ExcMessage(parameter + " is empty: name at least one body."));
      std::set<types::material_id> ids;
      for (const auto &n : names)
        {
          AssertThrow(std::find(known.begin(), known.end(), n) != known.end(),
                      ExcMessage(parameter + ": '" + n +
                                 "' is not one of the 'Bodies'."));
          ids.insert(id_of(n));
        }
      return ids;
    }
  } // namespace stent_graft
} // namespace evar
