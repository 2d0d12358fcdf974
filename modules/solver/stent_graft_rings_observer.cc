// Step observer "stent-graft rings": diameter, ovality and the buckling
// measure of every graft ring and stent limb along the deployed SG centreline.
#include <deal.II/base/mpi.h>

#include <modules/core/atomic_file.h>
#include <modules/core/checkpoint.h>
#include <modules/core/geometry_ids.h>
#include <modules/core/ring_fit.h>
#include <modules/geometry/model_geometry.h>
#include <modules/solver/snapshot_observer.h>
#include <modules/solver/stage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <unordered_map>

namespace evar
{
  /**
   * Rings of the stent-graft in the current configuration (METHOD section 6:
   * stent diameter along the arc length of the deployed SG centreline; the
   * graft buckling measure):
   *
   * - a graft ring is the set of nodes of the 'Graft surface' (default the
   *   graft luminal surface, whose diameter is the stent diameter) with the
   *   same axial mesh coordinate z (the SG is generated straight along z,
   *   StentGraftMesh), proximal (largest z) first;
   * - a stent ring is the set of nodes of the 'Stent surface' (default the
   *   stent exterior, on the graft's luminal facets) of one stent limb (its
   *   axial extent in the mesh, ModelGeometry; needs the EVAR model).
   *
   * Each ring is fitted (fit_rings(), modules/core/ring_fit.h): graft rings
   * in the plane of least spread of their nodes, stent rings in the plane
   * normal to the mean normal of the graft rings within the limb's extent;
   * geometric least-squares circle in that plane. The deployed SG centreline
   * is the polyline of the graft ring centres; s is its arc length from the
   * most proximal graft ring (mm), a stent ring gets the s interpolated at
   * its limb's axial centre. Per ring: mean diameter d_mean = 2 mean r_i,
   * d_min = 2 min r_i, d_max = 2 max r_i (r_i the in-plane distances of the
   * nodes from the circle centre), ovality (d_max - d_min) / d_mean, the
   * fitted diameter 2R and the buckling measure max_i |r_i - R|, the largest
   * radial deviation from the best-fit circle (0 for a circle; for an
   * ellipse of semi-axes a > b sampled evenly in its parameter, R is the mean
   * radius (2/pi) a E(1 - b^2/a^2) and the measure max(a - R, R - b)).
   * Stent exterior nodes lie on the graft's planar facets, so an undeformed
   * stent ring of n facets has ovality up to 1 - cos(pi/n).
   *
   * Files (rank 0 writes; every number with 12 significant digits):
   * <prefix>_<NNNN>.csv per output (the initial state, the end of every
   * stage, and every 'Every steps' converged steps if > 0), columns
   * body, ring, z_mesh, s, mean_diameter, min_diameter, max_diameter,
   * ovality, fit_diameter, max_radial_deviation, max_out_of_plane, centre_x,
   * centre_y, centre_z, normal_x, normal_y, normal_z, n_points; and the
   * index <prefix>.csv: index, stage, step, t, file.
   * In parallel each rank contributes its locally owned nodes; only sums,
   * minima and maxima per ring are reduced (no nodes are gathered).
   */
  class StentGraftRingsObserver : public SnapshotObserver
  {
  public:
    static void
    declare_parameters(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Graft body",
        "graft",
        Patterns::Anything(),
        "Body whose rings are the graft rings; empty or not a body: no graft rings (and no stent "
        "rings, whose plane and s come from the graft rings).");
      prm.declare_entry(
        "Stent body",
        "stent",
        Patterns::Anything(),
        "Body whose limbs are the stent rings (EVAR model only); empty or not a body: none.");
      prm.declare_entry(
        "Graft surface",
        "graft luminal",
        Patterns::Anything(),
        "Surface (names or ids) whose nodes form the graft rings; 'graft luminal' gives the "
        "diameter the stent sits on, 'graft outer' the outer one.");
      prm.declare_entry(
        "Stent surface",
        "stent exterior",
        Patterns::Anything(),
        "Surface (names or ids) whose nodes form the stent rings.");
      declare_every_steps(prm);
      prm.declare_entry(
        "File prefix",
        "sg_rings",
        Patterns::Anything(),
        "Files <prefix>_<NNNN>.csv (one per output; columns body, ring, z_mesh (mm), s (mm), "
        "mean_diameter, min_diameter, max_diameter (mm), ovality (1), fit_diameter (mm), "
        "max_radial_deviation (mm, the buckling measure), max_out_of_plane (mm), centre_x/y/z "
        "(mm), normal_x/y/z, n_points) and the index <prefix>.csv (index, stage, step, t, file).");
    }

    void
    parse_parameters(ParameterHandler &prm) override
    {
      graft_name = Utilities::trim(prm.get("Graft body"));
      stent_name = Utilities::trim(prm.get("Stent body"));
      graft_ids =
        parse_surfaces(prm.get("Graft surface"),
                       "Step observer stent-graft rings/Graft surface");
      stent_ids =
        parse_surfaces(prm.get("Stent surface"),
                       "Step observer stent-graft rings/Stent surface");
      parse_every_steps(prm);
      prefix = Utilities::trim(prm.get("File prefix"));
    }

    void
    initialize() override
    {
      const auto &names = get_body_names();
      const auto  has   = [&](const std::string &n) {
        return !n.empty() &&
               std::find(names.begin(), names.end(), n) != names.end();
      };
      graft_rings.clear();
      stent_rings.clear();
      if (has(graft_name))
        {
          const auto nodes = surface_nodes(get_body_id(graft_name), graft_ids);
          // Rings by rounded mesh z; the ring set is the union over the ranks.
          std::map<long long, std::vector<unsigned int>> by_z;
          for (const unsigned int n : nodes)
            by_z[key(get_system().nodes[n].mesh_position[2])].push_back(n);
          std::vector<long long> keys;
          for (const auto &e : by_z)
            keys.push_back(e.first);
          std::set<long long> all;
          for (const auto &v :
               Utilities::MPI::all_gather(get_mpi_communicator(), keys))
            all.insert(v.begin(), v.end());
          for (auto it = all.rbegin(); it != all.rend();
               ++it) // proximal (largest z) first
            {
              Ring r;
              r.z = *it * key_resolution;
              r.nodes =
                by_z.count(*it) ? by_z[*it] : std::vector<unsigned int>();
              graft_rings.push_back(r);
            }
          const auto geo = get_model_geometry();
          if (has(stent_name) && geo && geo->has_stent_graft)
            {
              const auto snodes =
                surface_nodes(get_body_id(stent_name), stent_ids);
              for (const auto &limb : geo->stent_graft.limbs)
                {
                  Ring         r;
                  const double tol = 1e-6 * (limb.z_max - limb.z_min);
                  r.z              = 0.5 * (limb.z_min + limb.z_max);
                  r.z_min          = limb.z_min;
                  r.z_max          = limb.z_max;
                  for (const unsigned int n : snodes)
                    {
                      const double z = get_system().nodes[n].mesh_position[2];
                      if (z >= limb.z_min - tol && z <= limb.z_max + tol)
                        r.nodes.push_back(n);
                    }
                  stent_rings.push_back(r);
                }
            }
        }
      if (Utilities::MPI::this_mpi_process(get_mpi_communicator()) == 0)
        AtomicFile(get_output_directory() + "/" + prefix + ".csv")
          << "index,stage,step,t,file\n";
      start_snapshots();
    }

  private:
    struct Ring
    {
      double z = 0., z_min = 0., z_max = 0.;
      std::vector<unsigned int>
        nodes; // locally owned, indices into SolidSystem::nodes
    };

    static constexpr double key_resolution = 1e-6; // mm

    static long long
    key(const double z)
    {
      return std::llround(z / key_resolution);
    }

    /** Indices of the locally owned nodes of @p body on faces with ids @p ids (owned and ghost cells). */
    std::vector<unsigned int>
    surface_nodes(const types::material_id            body,
                  const std::set<types::boundary_id> &ids) const
    {
      const auto &s = get_system();
      std::unordered_map<types::global_dof_index, unsigned int> by_dof;
      for (unsigned int i = 0; i < s.nodes.size(); ++i)
        if (s.nodes[i].owned && s.nodes[i].body == body)
          by_dof[s.nodes[i].dofs[0]] = i;
      std::set<unsigned int> found;
      for (const auto &cell : s.dof_handler.active_cell_iterators())
        if (!cell->is_artificial() && cell->material_id() == body)
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                ids.count(cell->face(f)->boundary_id()))
              for (unsigned int v = 0; v < 4; ++v)
                {
                  const auto it =
                    by_dof.find(cell->face(f)->vertex_dof_index(v, 0));
                  if (it != by_dof.end())
                    found.insert(it->second);
                }
      return {found.begin(), found.end()};
    }

    std::vector<std::vector<Point<3>>>
    positions(const std::vector<Ring> &rings) const
    {
      std::vector<std::vector<Point<3>>> p(rings.size());
      for (unsigned int k = 0; k < rings.size(); ++k)
        for (const unsigned int n : rings[k].nodes)
          p[k].push_back(get_system().current_position(get_system().nodes[n]));
      return p;
    }

    void
    write_snapshot(const unsigned int index,
                   const std::string &stage,
                   const unsigned int step) override
    {
      const MPI_Comm comm  = get_mpi_communicator();
      auto           graft = fit_rings(positions(graft_rings), {}, comm);
      // Orient the graft normals distally, then s along the ring centres.
      const unsigned int  n_g = graft.size();
      std::vector<double> s(n_g, 0.);
      for (unsigned int k = 0; k < n_g; ++k)
        {
          if (k > 0)
            s[k] = s[k - 1] + (graft[k].centre - graft[k - 1].centre).norm();
          if (n_g > 1)
            {
              const Tensor<1, 3> along =
                graft[std::min(k + 1, n_g - 1)].centre -
                graft[k > 0 ? k - 1 : 0].centre;
              if (graft[k].normal * along < 0.)
                graft[k].normal *= -1.;
            }
        }
      std::vector<Tensor<1, 3>> stent_normals(stent_rings.size());
      std::vector<double>       stent_s(stent_rings.size(), 0.);
      for (unsigned int l = 0; l < stent_rings.size(); ++l)
        {
          unsigned int nearest = 0;
          for (unsigned int k = 0; k < n_g; ++k)
            {
              if (graft_rings[k].z >= stent_rings[l].z_min &&
                  graft_rings[k].z <= stent_rings[l].z_max)
                stent_normals[l] += graft[k].normal;
              if (std::abs(graft_rings[k].z - stent_rings[l].z) <
                  std::abs(graft_rings[nearest].z - stent_rings[l].z))
                nearest = k;
            }
          if (n_g > 0 && stent_normals[l].norm() == 0.)
            stent_normals[l] = graft[nearest].normal;
          // s at the limb centre, linear in z between the graft rings around
          // it.
          const double z = stent_rings[l].z;
          stent_s[l]     = n_g > 0 ? s[nearest] : 0.;
          for (unsigned int k = 0; k + 1 < n_g; ++k)
            if (z <= graft_rings[k].z && z >= graft_rings[k + 1].z)
              {
                const double w = (graft_rings[k].z - z) /
                                 (graft_rings[k].z - graft_rings[k + 1].z);
                stent_s[l] = (1. - w) * s[k] + w * s[k + 1];
              }
        }
      const auto stent = fit_rings(positions(stent_rings), stent_normals, comm);
      if (Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      char number[16];
      std::snprintf(number, sizeof(number), "%04u", index);
      const std::string file = prefix + "_" + number + ".csv";
      AtomicFile        out(get_output_directory() + "/" + file);
      out
        << "body,ring,z_mesh,s,mean_diameter,min_diameter,max_diameter,ovality,fit_diameter,"
           "max_radial_deviation,max_out_of_plane,centre_x,centre_y,centre_z,normal_x,normal_y,normal_z,n_points\n"
        << std::setprecision(12);
      const auto row = [&](const std::string &body,
                           const unsigned int k,
                           const double       z,
                           const double       sk,
                           const RingFit     &f) {
        out << body << ',' << k << ',' << z << ',' << sk << ','
            << f.mean_diameter() << ',' << 2. * f.min_radius << ','
            << 2. * f.max_radius << ',' << f.ovality() << ',' << 2. * f.radius
            << ',' << f.max_deviation << ',' << f.max_out_of_plane;
        for (unsigned int d = 0; d < 3; ++d)
          out << ',' << f.centre[d];
        for (unsigned int d = 0; d < 3; ++d)
          out << ',' << f.normal[d];
        out << ',' << f.n_points << '\n';
      };
      for (unsigned int k = 0; k < n_g; ++k)
        row("graft", k, graft_rings[k].z, s[k], graft[k]);
      for (unsigned int l = 0; l < stent.size(); ++l)
        row("stent", l, stent_rings[l].z, stent_s[l], stent[l]);
      AtomicFile(get_output_directory() + "/" + prefix + ".csv",
                 AtomicFile::append)
        << index << ',' << stage << ',' << step << ',' << std::setprecision(12)
        << get_time() << ',' << file << '\n';
    }

    std::string                  graft_name, stent_name, prefix;
    std::set<types::boundary_id> graft_ids, stent_ids;
    std::vector<Ring>            graft_rings, stent_rings;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    StentGraftRingsObserver,
    "stent-graft rings",
    "sg_rings_<NNNN>.csv: per graft ring and stent limb the arc length s along the "
    "deployed SG centreline, mean, smallest and largest diameter, ovality, fitted "
    "diameter and the buckling measure (largest radial deviation from the best-fit "
    "circle), at the start, at every stage end and every 'Every steps' steps.")
} // namespace evar
