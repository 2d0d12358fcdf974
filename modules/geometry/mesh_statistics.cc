#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/coarse_mesh.h>
#include <modules/geometry/mesh_statistics.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <unordered_map>

namespace evar
{
  namespace
  {
    MPI_Comm
    communicator(const Triangulation<3> &tria)
    {
      return tria.get_communicator();
    }

    /** Closest-point distance from p to the bilinear quad with lexicographic
     * vertices q. */
    double
    distance_to_bilinear_face(const Point<3>                &p,
                              const std::array<Point<3>, 4> &q)
    {
      double u = 0.5, v = 0.5;
      for (unsigned int it = 0; it < 20; ++it)
        {
          const Point<3> x = (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] +
                             (1 - u) * v * q[2] + u * v * q[3];
          const Tensor<1, 3> xu = (1 - v) * (q[1] - q[0]) + v * (q[3] - q[2]);
          const Tensor<1, 3> xv = (1 - u) * (q[2] - q[0]) + u * (q[3] - q[1]);
          const Tensor<1, 3> r  = x - p;
          const double       a = xu * xu, b = xu * xv, c = xv * xv;
          const double       f = -(r * xu), g = -(r * xv);
          const double       det = a * c - b * b;
          if (det <= 0.)
            break;
          const double du = (c * f - b * g) / det, dv = (a * g - b * f) / det;
          const double un   = std::clamp(u + du, 0., 1.),
                       vn   = std::clamp(v + dv, 0., 1.);
          const double step = std::abs(un - u) + std::abs(vn - v);
          u                 = un;
          v                 = vn;
          if (step < 1e-15)
            break;
        }
      const Point<3> x = (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] +
                         (1 - u) * v * q[2] + u * v * q[3];
      return p.distance(x);
    }

    struct FaceIndex
    {
      double                                                   h;
      std::vector<std::array<Point<3>, 4>>                     faces;
      std::unordered_map<long long, std::vector<unsigned int>> buckets;

      static long long
      key(const std::array<long long, 3> &b)
      {
        return (b[0] * 1000003LL + b[1]) * 1000033LL + b[2];
      }

      std::array<long long, 3>
      cell_of(const Point<3> &p) const
      {
        return {{static_cast<long long>(std::floor(p[0] / h)),
                 static_cast<long long>(std::floor(p[1] / h)),
                 static_cast<long long>(std::floor(p[2] / h))}};
      }

      void
      add(const std::array<Point<3>, 4> &f)
      {
        Point<3> lo = f[0], hi = f[0];
        for (const auto &x : f)
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::min(lo[d], x[d]);
              hi[d] = std::max(hi[d], x[d]);
            }
        const double eps = 1e-6 * h + 1e-9;
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] -= eps;
            hi[d] += eps;
          }
        const auto a = cell_of(lo), b = cell_of(hi);
        faces.push_back(f);
        for (long long i = a[0]; i <= b[0]; ++i)
          for (long long j = a[1]; j <= b[1]; ++j)
            for (long long k = a[2]; k <= b[2]; ++k)
              buckets[key({{i, j, k}})].push_back(faces.size() - 1);
      }

      /** Distance to the closest face among those within about @p radius of p (inf if none). */
      double
      distance(const Point<3> &p, const double radius = 0.) const
      {
        const auto      c = cell_of(p);
        const long long r = static_cast<long long>(std::ceil(radius / h));
        double          d = std::numeric_limits<double>::infinity();
        for (long long i = c[0] - r; i <= c[0] + r; ++i)
          for (long long j = c[1] - r; j <= c[1] + r; ++j)
            for (long long k = c[2] - r; k <= c[2] + r; ++k)
              {
                const auto it = buckets.find(key({{i, j, k}}));
                if (it != buckets.end())
                  for (const unsigned int f : it->second)
                    d = std::min(d, distance_to_bilinear_face(p, faces[f]));
              }
        return d;
      }
    };

    /** Faces of the coarse level (present on every rank) selected by @p select(cell, face_no). */
    template <typename Select>
    FaceIndex
    coarse_face_index(const Triangulation<3> &tria,
                      const double            h,
                      const Select           &select)
    {
      FaceIndex index;
      index.h = h;
      for (const auto &cell : tria.cell_iterators_on_level(0))
        for (const unsigned int f : cell->face_indices())
          if (select(cell, f))
            {
              std::array<Point<3>, 4> q;
              for (unsigned int v = 0; v < 4; ++v)
                q[v] = cell->face(f)->vertex(v);
              index.add(q);
            }
      return index;
    }
  } // namespace

  double
  MeshStatistics::get(const std::string &name) const
  {
    for (const auto &[n, v] : rows)
      if (n == name)
        return v;
    AssertThrow(false,
                ExcMessage("mesh statistics have no quantity '" + name + "'."));
    return 0.;
  }

  bool
  MeshStatistics::has(const std::string &name) const
  {
    for (const auto &r : rows)
      if (r.first == name)
        return true;
    return false;
  }

  void
  MeshStatistics::write_csv(const std::string &filename) const
  {
    std::ofstream out(filename);
    AssertThrow(out, ExcMessage("Cannot write '" + filename + "'."));
    out << "quantity,value\n" << std::setprecision(12);
    for (const auto &[n, v] : rows)
      out << n << ',' << v << '\n';
  }

  MeshStatistics
  measure_mesh(const Triangulation<3> &tria, const MeshMeasurementInput &in)
  {
    MeshStatistics stats;
    const MPI_Comm comm = communicator(tria);
    const auto     add  = [&](const std::string &n, const double v) {
      stats.rows.emplace_back(n, v);
    };

    DoFHandler<3> dof_handler(tria);
    const FE_Q<3> fe(1);
    dof_handler.distribute_dofs(fe);
    const IndexSet &owned = dof_handler.locally_owned_dofs();
    // Owned Q1 vertex: local index in owned.
    const auto owned_index = [&](const types::global_dof_index i) -> long {
      return owned.is_element(i) ?
               static_cast<long>(owned.index_within_set(i)) :
               -1L;
    };
    const unsigned int n_owned = owned.n_elements();

    // Per-body vertex sets and surface vertex sets (owned vertices only).
    std::map<types::material_id, std::vector<bool>> body_vertices;
    for (const auto b :
         {BodyIds::wall, BodyIds::ilt, BodyIds::stent, BodyIds::graft})
      body_vertices[b].assign(n_owned, false);
    std::vector<bool> lumen(n_owned), wall_inner(n_owned), abluminal(n_owned),
      graft_lum(n_owned), graft_out(n_owned), stent_ext(n_owned);
    std::vector<Point<3>> position(n_owned);

    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        const auto body = cell->material_id();
        for (const unsigned int v : cell->vertex_indices())
          {
            const long i = owned_index(cell->vertex_dof_index(v, 0));
            if (i < 0)
              continue;
            position[i] = cell->vertex(v);
            if (body_vertices.count(body))
              body_vertices[body][i] = true;
          }
        for (const unsigned int f : cell->face_indices())
          {
            const auto         face = cell->face(f);
            std::vector<bool> *set = nullptr, *set2 = nullptr;
            if (face->at_boundary())
              {
                const auto id = face->boundary_id();
                if (id == BoundaryIds::lumen)
                  {
                    set = &lumen;
                    if (body == BodyIds::wall)
                      set2 = &wall_inner;
                  }
                else if (id == BoundaryIds::abluminal)
                  set = &abluminal;
                else if (id == BoundaryIds::graft_luminal)
                  set = &graft_lum;
                else if (BoundaryIds::is_graft_outer(id))
                  set = &graft_out;
                else if (id == BoundaryIds::stent_exterior)
                  set = &stent_ext;
              }
            else if (body == BodyIds::wall &&
                     cell->neighbor(f)->material_id() == BodyIds::ilt)
              set = &wall_inner;
            if (set == nullptr)
              continue;
            for (const unsigned int v : face->vertex_indices())
              {
                const long i = owned_index(face->vertex_dof_index(v, 0));
                if (i < 0)
                  continue;
                (*set)[i] = true;
                if (set2)
                  (*set2)[i] = true;
              }
          }
      }

    for (const auto &[body, flags] : body_vertices)
      {
        const double n = Utilities::MPI::sum<double>(
          std::count(flags.begin(), flags.end(), true), comm);
        add("dofs_" + body_name(body), 3. * n);
      }

    // Vessel cross-sections.
    if (in.vessel_centreline != nullptr)
      {
        const Centreline  &cl  = *in.vessel_centreline;
        const unsigned int m   = cl.size();
        const double       inf = std::numeric_limits<double>::infinity();
        // [set][4 extents: umin, umax, vmin, vmax] per section; minima stored
        // negated.
        std::vector<double>                          ext(3 * 4 * m, -inf);
        std::vector<double>                          centroid(4 * m, 0.);
        const std::vector<const std::vector<bool> *> sets = {&lumen,
                                                             &wall_inner,
                                                             &abluminal};
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            if (!(lumen[i] || wall_inner[i] || abluminal[i]))
              continue;
            const unsigned int j =
              cl.closest_section(position[i], in.section_search_radius);
            if (j == numbers::invalid_unsigned_int)
              continue;
            const Tensor<1, 3> d = position[i] - cl.get_points()[j];
            const double       u = d * cl.normal(j), w = d * cl.binormal(j);
            for (unsigned int s = 0; s < 3; ++s)
              if ((*sets[s])[i])
                {
                  double *e = &ext[(s * m + j) * 4];
                  e[0]      = std::max(e[0], -u);
                  e[1]      = std::max(e[1], u);
                  e[2]      = std::max(e[2], -w);
                  e[3]      = std::max(e[3], w);
                }
            if (lumen[i])
              {
                for (unsigned int k = 0; k < 3; ++k)
                  centroid[4 * j + k] += position[i][k];
                centroid[4 * j + 3] += 1.;
              }
          }
        Utilities::MPI::max(ext, comm, ext);
        Utilities::MPI::sum(centroid, comm, centroid);
        const auto extent =
          [&](unsigned int s, unsigned int j, unsigned int dir) {
            const double *e = &ext[(s * m + j) * 4];
            return dir == 0 ? e[1] + e[0] : e[3] + e[2];
          };
        const auto valid = [&](unsigned int s, unsigned int j) {
          return std::isfinite(ext[(s * m + j) * 4]) &&
                 std::isfinite(ext[(s * m + j) * 4 + 2]);
        };
        const auto mean_lumen_diameter =
          [&](const CentrelineRegions::Range &r) {
            double       sum = 0.;
            unsigned int n   = 0;
            for (unsigned int j = 0; j < m; ++j)
              if (r.contains(cl.arc_length(j)) && valid(0, j))
                {
                  sum += 0.5 * (extent(0, j, 0) + extent(0, j, 1));
                  ++n;
                }
            return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
          };
        if (in.regions.proximal_landing.valid())
          add("lumen_diameter_neck_mm",
              mean_lumen_diameter(in.regions.proximal_landing));
        if (in.regions.distal_landing.valid())
          add("lumen_diameter_iliac_mm",
              mean_lumen_diameter(in.regions.distal_landing));
        if (in.regions.proximal_landing.valid() &&
            in.regions.distal_landing.valid())
          {
            // Narrowest lumen of the sac: sections with ILT (lumen and wall
            // inner extents differ), where the SG must not touch.
            double d_min = std::numeric_limits<double>::quiet_NaN();
            for (unsigned int j = 0; j < m; ++j)
              if (valid(0, j) && valid(1, j))
                {
                  double gap = 0.;
                  for (unsigned int k = 0; k < 4; ++k)
                    gap = std::max(gap,
                                   ext[(1 * m + j) * 4 + k] -
                                     ext[(0 * m + j) * 4 + k]);
                  if (gap > 1e-6)
                    d_min =
                      std::isnan(d_min) ?
                        std::min(extent(0, j, 0), extent(0, j, 1)) :
                        std::min({d_min, extent(0, j, 0), extent(0, j, 1)});
                }
            add("lumen_diameter_sac_min_mm", d_min);
          }
        double d_out = 0., ilt_max = 0.;
        for (unsigned int j = 0; j < m; ++j)
          {
            if (valid(2, j))
              d_out = std::max({d_out, extent(2, j, 0), extent(2, j, 1)});
            if (valid(0, j) && valid(1, j))
              for (unsigned int k = 0; k < 4; ++k)
                ilt_max =
                  std::max(ilt_max,
                           ext[(1 * m + j) * 4 + k] - ext[(0 * m + j) * 4 + k]);
          }
        // Wall thickness: distance of every abluminal node from the wall's
        // luminal surface (wall faces on the lumen or on the ILT).
        const FaceIndex wall_inner_faces = coarse_face_index(
          tria, 1., [](const auto &cell, const unsigned int f) {
            if (cell->material_id() != BodyIds::wall)
              return false;
            if (cell->face(f)->at_boundary())
              return cell->face(f)->boundary_id() == BoundaryIds::lumen;
            return cell->neighbor(f)->material_id() == BodyIds::ilt;
          });
        double t_sum = 0., t_n = 0., t_min = inf, t_max = 0.;
        for (unsigned int i = 0; i < n_owned; ++i)
          if (abluminal[i])
            {
              const double t = wall_inner_faces.distance(position[i], 4.);
              t_sum += t;
              t_n += 1.;
              t_min = std::min(t_min, t);
              t_max = std::max(t_max, t);
            }
        t_sum = Utilities::MPI::sum(t_sum, comm);
        t_n   = Utilities::MPI::sum(t_n, comm);
        t_min = Utilities::MPI::min(t_min, comm);
        t_max = Utilities::MPI::max(t_max, comm);
        add("outer_diameter_max_mm", d_out);
        add("wall_thickness_mm", t_n > 0 ? t_sum / t_n : 0.);
        add("wall_thickness_min_mm", t_min);
        add("wall_thickness_max_mm", t_max);
        add("ilt_thickness_max_mm", ilt_max);
        const auto axis = [&](const CentrelineRegions::Range &r) {
          int first = -1, last = -1;
          for (unsigned int j = 0; j < m; ++j)
            if (r.contains(cl.arc_length(j)) && centroid[4 * j + 3] > 0)
              {
                if (first < 0)
                  first = j;
                last = j;
              }
          Tensor<1, 3> a;
          if (first >= 0 && last > first)
            for (unsigned int k = 0; k < 3; ++k)
              a[k] = centroid[4 * last + k] / centroid[4 * last + 3] -
                     centroid[4 * first + k] / centroid[4 * first + 3];
          return a;
        };
        const auto angle = [](const Tensor<1, 3> &a, const Tensor<1, 3> &b) {
          if (a.norm() == 0. || b.norm() == 0.)
            return std::numeric_limits<double>::quiet_NaN();
          return 180. / M_PI *
                 std::acos(std::clamp(a * b / (a.norm() * b.norm()), -1., 1.));
        };
        if (in.regions.neck_straight.valid() && in.regions.sac_straight.valid())
          add("neck_angle_deg",
              angle(axis(in.regions.neck_straight),
                    axis(in.regions.sac_straight)));
        if (in.regions.sac_straight.valid() &&
            in.regions.iliac_straight.valid())
          add("iliac_angle_deg",
              angle(axis(in.regions.sac_straight),
                    axis(in.regions.iliac_straight)));
      }

    // Calcified volume fraction.
    if (in.hounsfield != nullptr)
      {
        const QGauss<3>    quadrature(6);
        const MappingQ1<3> mapping;
        FEValues<3>        fe_values(mapping,
                              fe,
                              quadrature,
                              update_quadrature_points | update_JxW_values);
        double             v_total = 0., v_calc = 0.;
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() &&
              (cell->material_id() == BodyIds::wall ||
               cell->material_id() == BodyIds::ilt))
            {
              fe_values.reinit(cell);
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                {
                  v_total += fe_values.JxW(q);
                  if (in.hounsfield->value(fe_values.quadrature_point(q)) >=
                      in.calc_threshold)
                    v_calc += fe_values.JxW(q);
                }
            }
        v_total = Utilities::MPI::sum(v_total, comm);
        v_calc  = Utilities::MPI::sum(v_calc, comm);
        add("calc_volume_fraction", v_total > 0. ? v_calc / v_total : 0.);
      }

    // Stent-graft about its axis.
    if (in.sg_axis != nullptr)
      {
        const Point<3>     o  = in.sg_axis->get_points()[0];
        const Tensor<1, 3> ez = in.sg_axis->tangent(0),
                           ex = in.sg_axis->normal(0),
                           ey = in.sg_axis->binormal(0);
        const auto radial     = [&](const Point<3> &p) {
          const Tensor<1, 3> d = p - o;
          return (d - (d * ez) * ez).norm();
        };
        double sum_l = 0., n_l = 0., sum_o = 0., n_o = 0., zmin = 1e300,
               zmax = -1e300;
        for (unsigned int i = 0; i < n_owned; ++i)
          {
            if (graft_lum[i])
              {
                sum_l += 2. * radial(position[i]);
                n_l += 1.;
              }
            if (graft_out[i])
              {
                sum_o += 2. * radial(position[i]);
                n_o += 1.;
              }
            if (body_vertices[BodyIds::graft][i])
              {
                const double z = (position[i] - o) * ez;
                zmin           = std::min(zmin, z);
                zmax           = std::max(zmax, z);
              }
          }
        sum_l = Utilities::MPI::sum(sum_l, comm);
        n_l   = Utilities::MPI::sum(n_l, comm);
        sum_o = Utilities::MPI::sum(sum_o, comm);
        n_o   = Utilities::MPI::sum(n_o, comm);
        zmin  = Utilities::MPI::min(zmin, comm);
        zmax  = Utilities::MPI::max(zmax, comm);
        add("graft_diameter_mm", n_l > 0 ? sum_l / n_l : 0.);
        add("graft_outer_diameter_mm", n_o > 0 ? sum_o / n_o : 0.);
        add("graft_length_mm", zmax > zmin ? zmax - zmin : 0.);

        // Stent: axial occupancy, crest envelope, volume and face areas.
        const double       bin = 0.05;
        const double       z0  = zmin - 1.;
        const unsigned int n_z =
          zmax > zmin ?
            static_cast<unsigned int>((zmax - zmin + 2.) / bin) + 1 :
            1;
        std::vector<double> occupied(n_z, 0.);
        double              volume = 0., a_ext = 0., a_int = 0., a_lat = 0.;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && cell->material_id() == BodyIds::stent)
            {
              double lo = 1e300, hi = -1e300;
              for (const unsigned int v : cell->vertex_indices())
                {
                  const double z = (cell->vertex(v) - o) * ez;
                  lo             = std::min(lo, z);
                  hi             = std::max(hi, z);
                }
              const int b0 = std::max(0, int((lo - z0) / bin)),
                        b1 = std::min(int(n_z) - 1, int((hi - z0) / bin));
              for (int b = b0; b <= b1; ++b)
                occupied[b] = 1.;
              volume += cell->measure();
              for (const unsigned int f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    const auto id = cell->face(f)->boundary_id();
                    if (id == BoundaryIds::stent_exterior)
                      a_ext += cell->face(f)->measure();
                    else if (id == BoundaryIds::stent_interior)
                      a_int += cell->face(f)->measure();
                    else if (id == BoundaryIds::stent_lateral)
                      a_lat += cell->face(f)->measure();
                  }
            }
        Utilities::MPI::max(occupied, comm, occupied);
        volume = Utilities::MPI::sum(volume, comm);
        a_ext  = Utilities::MPI::sum(a_ext, comm);
        a_int  = Utilities::MPI::sum(a_int, comm);
        a_lat  = Utilities::MPI::sum(a_lat, comm);
        std::vector<std::pair<double, double>> limbs;
        for (unsigned int b = 0; b < n_z; ++b)
          if (occupied[b] > 0. && (b == 0 || occupied[b - 1] == 0.))
            {
              unsigned int e = b;
              while (e + 1 < n_z && occupied[e + 1] > 0.)
                ++e;
              limbs.emplace_back(z0 + b * bin, z0 + (e + 1) * bin);
            }
        add("stent_limbs", limbs.size());
        // Crest count: envelope of the wire's edge towards +axis over the
        // angle.
        const unsigned int  n_phi = 3600;
        std::vector<double> envelope(limbs.size() * n_phi, -1e300);
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && cell->material_id() == BodyIds::stent)
            {
              double                zc = -1e300, phi_ref = 0.;
              std::array<double, 8> phi;
              for (const unsigned int v : cell->vertex_indices())
                {
                  const Tensor<1, 3> d = cell->vertex(v) - o;
                  zc                   = std::max(zc, d * ez);
                  phi[v]               = std::atan2(d * ey, d * ex);
                  if (v == 0)
                    phi_ref = phi[0];
                  while (phi[v] - phi_ref > M_PI)
                    phi[v] -= 2 * M_PI;
                  while (phi[v] - phi_ref < -M_PI)
                    phi[v] += 2 * M_PI;
                }
              const double plo    = *std::min_element(phi.begin(), phi.end());
              const double phi_hi = *std::max_element(phi.begin(), phi.end());
              unsigned int limb   = 0;
              for (unsigned int l = 0; l < limbs.size(); ++l)
                if (zc >= limbs[l].first && zc <= limbs[l].second + bin)
                  limb = l;
              const int b0 = int(std::floor(plo / (2 * M_PI) * n_phi)),
                        b1 = int(std::floor(phi_hi / (2 * M_PI) * n_phi));
              for (int b = b0; b <= b1; ++b)
                {
                  const unsigned int bb = ((b % int(n_phi)) + n_phi) % n_phi;
                  envelope[limb * n_phi + bb] =
                    std::max(envelope[limb * n_phi + bb], zc);
                }
            }
        Utilities::MPI::max(envelope, comm, envelope);
        double p_min = limbs.empty() ? 0. : 1e300, p_max = 0.;
        for (unsigned int l = 0; l < limbs.size(); ++l)
          {
            std::vector<double> e;
            for (unsigned int b = 0; b < n_phi; ++b)
              {
                const double x = envelope[l * n_phi + b];
                if (x > -1e299 && (e.empty() || x != e.back()))
                  e.push_back(x);
              }
            while (e.size() > 1 && e.front() == e.back())
              e.pop_back();
            unsigned int crests = 0;
            for (unsigned int i = 0; i < e.size(); ++i)
              if (e[i] > e[(i + e.size() - 1) % e.size()] &&
                  e[i] > e[(i + 1) % e.size()])
                ++crests;
            p_min = std::min<double>(p_min, crests);
            p_max = std::max<double>(p_max, crests);
          }
        add("stent_periods_per_limb", p_min);
        add("stent_periods_per_limb_max", p_max);
        const double w_r =
          (a_ext + a_int) > 0. ? volume / (0.5 * (a_ext + a_int)) : 0.;
        add("stent_wire_mm", w_r);
        const double wire_length = w_r > 0. ? a_lat / (2. * w_r) : 0.;
        add("stent_wire_width_mm",
            wire_length > 0. ? 0.5 * (a_ext + a_int) / wire_length : 0.);
      }

    // Scaled Jacobian.
    {
      std::map<types::material_id, double> jmin;
      for (const auto b :
           {BodyIds::wall, BodyIds::ilt, BodyIds::stent, BodyIds::graft})
        jmin[b] = 1.;
      double all = 1.;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            std::array<Point<3>, 8> v;
            for (unsigned int i = 0; i < 8; ++i)
              v[i] = cell->vertex(i);
            const double j = scaled_jacobian(v);
            all            = std::min(all, j);
            if (jmin.count(cell->material_id()))
              jmin[cell->material_id()] =
                std::min(jmin[cell->material_id()], j);
          }
      add("min_scaled_jacobian", Utilities::MPI::min(all, comm));
      for (const auto &[b, j] : jmin)
        add("min_scaled_jacobian_" + body_name(b),
            Utilities::MPI::min(j, comm));
    }

    // Tie gap: stent exterior nodes against the graft luminal faces of the
    // coarse mesh.
    {
      const FaceIndex index =
        coarse_face_index(tria, 1., [](const auto &cell, const unsigned int f) {
          return cell->material_id() == BodyIds::graft &&
                 cell->face(f)->at_boundary() &&
                 cell->face(f)->boundary_id() == BoundaryIds::graft_luminal;
        });
      double gap   = 0.;
      double n_ext = 0.;
      if (!index.faces.empty())
        for (unsigned int i = 0; i < n_owned; ++i)
          if (stent_ext[i])
            {
              gap = std::max(gap, index.distance(position[i]));
              n_ext += 1.;
            }
      n_ext = Utilities::MPI::sum(n_ext, comm);
      gap   = Utilities::MPI::max(gap, comm);
      if (n_ext > 0)
        add("tie_gap_max_mm", gap);
    }
    return stats;
  }
} // namespace evar
