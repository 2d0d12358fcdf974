#include <deal.II/base/exceptions.h>

#include <modules/geometry/image_hounsfield_field.h>
#include <modules/geometry/vessel_surface_export.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace evar
{
  namespace
  {
    /** Tube through rings of points (ring k, position j), two triangles per
     * quad. */
    TriangleSurface
    tube(const std::vector<std::vector<Point<3>>> &rings)
    {
      TriangleSurface    s;
      const unsigned int n_t = rings[0].size();
      for (const auto &r : rings)
        s.vertices.insert(s.vertices.end(), r.begin(), r.end());
      for (unsigned int k = 0; k + 1 < rings.size(); ++k)
        for (unsigned int j = 0; j < n_t; ++j)
          {
            const unsigned int a = k * n_t + j, b = k * n_t + (j + 1) % n_t,
                               c = a + n_t, d = b + n_t;
            s.triangles.push_back({{a, b, d}});
            s.triangles.push_back({{a, d, c}});
          }
      return s;
    }

    double
    uniform(std::mt19937_64 &gen)
    {
      return (gen() >> 11) * (1.0 / 9007199254740992.0);
    }

    void
    add_noise(TriangleSurface &s, const double amplitude, std::mt19937_64 &gen)
    {
      for (auto &v : s.vertices)
        {
          const double z   = 2. * uniform(gen) - 1.,
                       phi = 2. * M_PI * uniform(gen);
          const double r   = amplitude * uniform(gen),
                       rho = std::sqrt(1. - z * z);
          v += r * Tensor<1, 3>({rho * std::cos(phi), rho * std::sin(phi), z});
        }
    }
  } // namespace

  std::pair<TriangleSurface, TriangleSurface>
  synthetic_vessel_surfaces(const SyntheticAAA &model)
  {
    Centreline                         cl;
    const std::vector<VesselRing>      rings = model.build_rings(cl);
    std::vector<std::vector<Point<3>>> lumen, outer;
    for (const auto &r : rings)
      {
        lumen.push_back(r.has_ilt ? r.lumen : r.wall.front());
        outer.push_back(r.wall.back());
      }
    return {tube(lumen), tube(outer)};
  }

  void
  write_synthetic_vessel_files(const SyntheticAAA        &model,
                               const std::string         &directory,
                               const VesselExportOptions &options)
  {
    AssertThrow(
      options.voxel_size > 0. && options.noise >= 0.,
      ExcMessage(
        "Vessel export: the voxel size must be > 0 and the noise >= 0."));
    std::filesystem::create_directories(directory);
    auto [lumen, outer] = synthetic_vessel_surfaces(model);
    if (options.noise > 0.)
      {
        std::mt19937_64 gen(options.seed);
        add_noise(lumen, options.noise, gen);
        add_noise(outer, options.noise, gen);
      }
    write_stl(lumen, directory + "/lumen.stl", options.binary);
    write_stl(outer, directory + "/outer.stl", options.binary);

    const VesselGeometry geo = model.build();
    geo.centreline.write_csv(directory + "/centreline.csv");
    ScalarImage img;
    Point<3>    lo, hi;
    for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::numeric_limits<double>::max();
        hi[d] = -lo[d];
      }
    for (const auto &v : geo.mesh.vertices)
      for (unsigned int d = 0; d < 3; ++d)
        {
          lo[d] = std::min(lo[d], v[d]);
          hi[d] = std::max(hi[d], v[d]);
        }
    for (unsigned int d = 0; d < 3; ++d)
      {
        img.origin[d]  = lo[d] - options.margin;
        img.spacing[d] = options.voxel_size;
        img.n[d] =
          static_cast<unsigned int>(std::ceil(
            (hi[d] - lo[d] + 2. * options.margin) / options.voxel_size)) +
          1;
      }
    img.values.resize(std::size_t(img.n[0]) * img.n[1] * img.n[2]);
    std::size_t i = 0;
    for (unsigned int c = 0; c < img.n[2]; ++c)
      for (unsigned int b = 0; b < img.n[1]; ++b)
        for (unsigned int a = 0; a < img.n[0]; ++a)
          img.values[i++] = geo.hounsfield->value(
            img.origin +
            Tensor<1, 3>(
              {a * img.spacing[0], b * img.spacing[1], c * img.spacing[2]}));
    write_vtk_structured_points(img,
                                directory + "/hounsfield.vtk",
                                "hounsfield",
                                options.binary);
  }
} // namespace evar
