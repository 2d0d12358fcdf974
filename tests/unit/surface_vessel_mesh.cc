// Vessel source "surfaces" (modules/geometry/surface_vessel.h, issue 16):
// the synthetic AAA rebuilt from its own lumen and outer surfaces (STL), its
// centreline (CSV) and its Hounsfield field (VTK volume) matches the
// synthetic model; noisy surfaces still mesh well; bad inputs stop with a
// message naming them.
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>
#include <modules/core/geometry_ids.h>
#include <modules/geometry/image_hounsfield_field.h>
#include <modules/geometry/triangle_surface.h>
#include <modules/geometry/vessel_surface_export.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mesh_test_utilities.h"

using namespace evar;

namespace
{
  // The demo vessel (prm/demo.prm: METHOD 5 geometry, 2.5 mm rings, 32
  // elements around, 2 wall and 2 ILT layers) without the SG; the rebuild uses
  // the same resolution, so the rings coincide and any difference comes from
  // the surface intersection, the wall offset and the sampled volume.
  const std::map<std::string, std::string> synthetic_overrides = {
    {"Geometry/Stent-graft", "false"}};

  std::map<std::string, std::string>
  surface_overrides(const std::string &dir)
  {
    return {{"Geometry/Stent-graft", "false"},
            {"Geometry/Vessel source", "surfaces"},
            {"Surface vessel/Lumen surface file", dir + "/lumen.stl"},
            {"Surface vessel/Outer surface file", dir + "/outer.stl"},
            {"Surface vessel/Centreline file", dir + "/centreline.csv"},
            {"Surface vessel/Hounsfield volume file", dir + "/hounsfield.vtk"},
            {"Surface vessel/Axial element size", "2.5"},
            {"Surface vessel/Circumferential elements", "32"},
            {"Surface vessel/Wall layers", "2"},
            {"Surface vessel/ILT layers", "2"},
            {"Surface vessel/Wall thickness", "1.5"},
            // The synthetic model's landing zones (inlet 10 mm, landing zones
            // 20 mm, sac 62.5 mm).
            {"Surface vessel/Proximal landing zone", "10, 30"},
            {"Surface vessel/Distal landing zone", "92.5, 112.5"}};
  }

  std::string
  export_dir(const std::string &name)
  {
    return (std::filesystem::current_path() / ("surface_vessel_mesh_" + name))
      .string();
  }

  /** Files of the demo synthetic vessel, written once per directory name. */
  const std::string &
  exported(const std::string &name, const VesselExportOptions &options)
  {
    static std::map<std::string, std::string> done;
    if (done.count(name) == 0)
      {
        const auto builder =
          mesh_testing::make_builder(mesh_testing::preset("demo"),
                                     synthetic_overrides);
        write_synthetic_vessel_files(builder.synthetic,
                                     export_dir(name),
                                     options);
        done[name] = export_dir(name);
      }
    return done[name];
  }

  /** Volumes of wall, ILT and calcified wall+ILT (h >= threshold), Q1 geometry,
   * Gauss 4^3. */
  struct Volumes
  {
    double wall = 0., ilt = 0., calcified = 0.;
  };

  Volumes
  volumes(const ModelGeometry &geo, const double threshold)
  {
    Triangulation<3> tria;
    geo.create_triangulation(tria);
    const FE_Q<3> fe(1);
    QGauss<3>     quad(4);
    FEValues<3>   fev(fe, quad, update_JxW_values | update_quadrature_points);
    Volumes       v;
    for (const auto &cell : tria.active_cell_iterators())
      {
        fev.reinit(cell);
        for (unsigned int q = 0; q < quad.size(); ++q)
          {
            const double w = fev.JxW(q);
            (cell->material_id() == BodyIds::wall ? v.wall : v.ilt) += w;
            if (geo.vessel.hounsfield->value(fev.quadrature_point(q)) >=
                threshold)
              v.calcified += w;
          }
      }
    return v;
  }

  double
  min_scaled_jacobian(const CoarseMesh &mesh)
  {
    double q = 1.;
    for (const auto &c : mesh.cells)
      {
        std::array<Point<3>, 8> v;
        for (unsigned int i = 0; i < 8; ++i)
          v[i] = mesh.vertices[c.vertices[i]];
        q = std::min(q, scaled_jacobian(v));
      }
    return q;
  }

  double
  rel(const double rebuilt, const double synthetic)
  {
    return std::abs(rebuilt - synthetic) / std::abs(synthetic);
  }

  /** The message of the exception @p f throws ("" if none). */
  template <typename F>
  std::string
  message_of(F f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        // deal.II wraps long messages: compare with single spaces.
        std::istringstream in(e.what());
        std::string        word, msg;
        while (in >> word)
          msg += (msg.empty() ? "" : " ") + word;
        return msg;
      }
    return "";
  }
} // namespace

TEST(SurfaceVessel, RoundTripMatchesTheSyntheticModel)
{
  const std::string dir = exported("plain", VesselExportOptions());
  const auto        synthetic =
    mesh_testing::build_and_measure(mesh_testing::preset("demo"),
                                    synthetic_overrides);
  const auto rebuilt =
    mesh_testing::build_and_measure(mesh_testing::preset("demo"),
                                    surface_overrides(dir));
  // Independent of both generators: the METHOD 5 values the synthetic model is
  // built to.
  EXPECT_NEAR(rebuilt.stats.get("lumen_diameter_neck_mm"), 22.5, 0.02 * 22.5);
  EXPECT_NEAR(rebuilt.stats.get("outer_diameter_max_mm"), 48., 0.02 * 48.);
  EXPECT_NEAR(rebuilt.stats.get("wall_thickness_mm"), 1.5, 0.02 * 1.5);
  EXPECT_NEAR(rebuilt.geometry.vessel.reference_diameter, 22.5, 0.02 * 22.5);
  // Synthetic vs rebuilt, 2 % (geometry) and 5 % (calcified volume: the
  // spot field sampled on 1 mm voxels, trilinear).
  std::cout << "quantity,synthetic,rebuilt,difference_percent\n";
  for (const std::string row : {"lumen_diameter_neck_mm",
                                "lumen_diameter_iliac_mm",
                                "lumen_diameter_sac_min_mm",
                                "outer_diameter_max_mm",
                                "wall_thickness_mm",
                                "wall_thickness_max_mm",
                                "ilt_thickness_max_mm"})
    {
      const double a = synthetic.stats.get(row), b = rebuilt.stats.get(row);
      std::cout << row << ',' << a << ',' << b << ',' << 100. * rel(b, a)
                << '\n';
      EXPECT_LT(rel(b, a), 0.02)
        << row << ": synthetic " << a << ", rebuilt " << b;
    }
  {
    // The thinnest spot (the inner side of the neck bend, where the wall is
    // inclined and curved): both walls are offsets along the normal (the
    // synthetic one outward from its luminal surface, the rebuilt one inward
    // from the outer surface, by closest points), measured the same way.
    const double a = synthetic.stats.get("wall_thickness_min_mm"),
                 b = rebuilt.stats.get("wall_thickness_min_mm");
    std::cout << "wall_thickness_min_mm," << a << ',' << b << ','
              << 100. * rel(b, a) << '\n';
    EXPECT_LT(rel(b, a), 0.02);
  }
  {
    const double a = synthetic.stats.get("calc_volume_fraction"),
                 b = rebuilt.stats.get("calc_volume_fraction");
    std::cout << "calc_volume_fraction," << a << ',' << b << ','
              << 100. * rel(b, a) << '\n';
    EXPECT_LT(rel(b, a), 0.05);
  }
  const Volumes va = volumes(synthetic.geometry, 130.),
                vb = volumes(rebuilt.geometry, 130.);
  for (const auto &[name, a, b, tol] :
       {std::make_tuple("wall_volume_mm3", va.wall, vb.wall, 0.02),
        std::make_tuple("ilt_volume_mm3", va.ilt, vb.ilt, 0.02),
        std::make_tuple(
          "calcified_volume_mm3", va.calcified, vb.calcified, 0.05)})
    {
      std::cout << name << ',' << a << ',' << b << ',' << 100. * rel(b, a)
                << '\n';
      EXPECT_LT(rel(b, a), tol)
        << name << ": synthetic " << a << ", rebuilt " << b;
    }
  // The calcified volume is what the synthetic model calibrates (5 % of
  // wall+ILT).
  EXPECT_NEAR(va.calcified / (va.wall + va.ilt), 0.05, 0.005);
  // Outer diameters ring by ring (same number of rings). The synthetic value
  // is the nominal 2 (r_wall_inner + t), the rebuilt one the circle through
  // the abluminal nodes W + t nu, about 2 (r_wall_inner + t cos(alpha))
  // where the wall is inclined by alpha (up to about 30 deg in the demo's
  // transitions), plus the offset error of the bend: 3 %.
  const auto &da = synthetic.geometry.vessel.outer_diameters,
             &db = rebuilt.geometry.vessel.outer_diameters;
  ASSERT_EQ(da.size(), db.size());
  double worst = 0.;
  for (unsigned int k = 0; k < da.size(); ++k)
    worst = std::max(worst, rel(db[k], da[k]));
  std::cout << "outer_diameters_worst_ring_percent,," << 100. * worst << '\n';
  EXPECT_LT(worst, 0.03);
  // Same topology and ids: equal counts of cells per body and of faces per
  // boundary id.
  std::map<int, unsigned int> ca, cb, fa, fb;
  for (const auto &c : synthetic.geometry.vessel.mesh.cells)
    ++ca[c.material_id];
  for (const auto &c : rebuilt.geometry.vessel.mesh.cells)
    ++cb[c.material_id];
  for (const auto &f : synthetic.geometry.vessel.mesh.boundary_faces)
    ++fa[f.boundary_id];
  for (const auto &f : rebuilt.geometry.vessel.mesh.boundary_faces)
    ++fb[f.boundary_id];
  EXPECT_EQ(ca.at(BodyIds::wall), cb.at(BodyIds::wall));
  EXPECT_NEAR(double(cb.at(BodyIds::ilt)),
              double(ca.at(BodyIds::ilt)),
              0.1 * ca.at(BodyIds::ilt));
  for (const auto id :
       {BoundaryIds::abluminal, BoundaryIds::inlet, BoundaryIds::outlet})
    EXPECT_EQ(fa.at(id), fb.at(id)) << boundary_name(id);
  EXPECT_GT(fb.at(BoundaryIds::lumen), 0u);
  // ILT depth (E20) at the synthetic ILT cell centres, both models' functions.
  double       depth_err = 0.;
  unsigned int n_depth   = 0;
  for (const auto &c : synthetic.geometry.vessel.mesh.cells)
    if (c.material_id == BodyIds::ilt)
      {
        Point<3> x;
        for (const unsigned int v : c.vertices)
          x += synthetic.geometry.vessel.mesh.vertices[v] / 8.;
        const double a = synthetic.geometry.vessel.ilt_relative_depth->value(x);
        const double b = rebuilt.geometry.vessel.ilt_relative_depth->value(x);
        if (a > 0.1 && a < 0.9)
          {
            depth_err = std::max(depth_err, std::abs(a - b));
            ++n_depth;
          }
      }
  std::cout << "ilt_depth_max_abs_difference,," << depth_err << '\n';
  EXPECT_GT(n_depth, 100u);
  // The synthetic depth inverts its circles exactly; RingIltDepth is linear
  // between the 32 rays and the ILT rings differ at the ILT ends: 0.15.
  EXPECT_LT(depth_err, 0.15);
}

TEST(SurfaceVessel, AsciiFilesGiveTheSameMesh)
{
  VesselExportOptions ascii;
  ascii.binary         = false;
  const std::string da = exported("ascii", ascii);
  const std::string db = exported("plain", VesselExportOptions());
  const auto        a = mesh_testing::make_builder(mesh_testing::preset("demo"),
                                            surface_overrides(da))
                   .build();
  const auto b = mesh_testing::make_builder(mesh_testing::preset("demo"),
                                            surface_overrides(db))
                   .build();
  ASSERT_EQ(a.vessel.mesh.vertices.size(), b.vessel.mesh.vertices.size());
  double d = 0.;
  for (unsigned int i = 0; i < a.vessel.mesh.vertices.size(); ++i)
    d = std::max(d,
                 a.vessel.mesh.vertices[i].distance(b.vessel.mesh.vertices[i]));
  // Binary STL stores float32: about 1e-7 relative of 100 mm coordinates.
  EXPECT_LT(d, 1e-3);
  const Point<3> p(5., 2., -40.);
  EXPECT_NEAR(a.vessel.hounsfield->value(p),
              b.vessel.hounsfield->value(p),
              1e-3);
}

TEST(SurfaceVessel, NoisySurfacesStillMeshWell)
{
  // Noise of a tenth of the wall thickness (1.5 mm) on every surface vertex.
  VesselExportOptions noisy;
  noisy.noise                 = 0.15;
  noisy.seed                  = 7;
  const std::string dir       = exported("noisy", noisy);
  auto              overrides = surface_overrides(dir);
  overrides["Surface vessel/Minimum scaled Jacobian"] =
    "0.01"; // measure here, not refuse
  // The noise moves the open rims axially too (a clipped clinical surface has
  // a planar rim): the end rings keep more than the noise away from them.
  overrides["Surface vessel/End inset"] = "0.5";
  const auto geo =
    mesh_testing::make_builder(mesh_testing::preset("demo"), overrides).build();
  const double q = min_scaled_jacobian(geo.vessel.mesh);
  std::cout << "min_scaled_jacobian_noisy," << q << '\n';
  EXPECT_GT(q, 0.2);
  // The noise is really there: the surfaces differ from the clean ones.
  const auto clean =
    read_stl(exported("plain", VesselExportOptions()) + "/outer.stl", "clean");
  const auto rough = read_stl(dir + "/outer.stl", "noisy");
  ASSERT_EQ(clean.vertices.size(), rough.vertices.size());
  double dmax = 0.;
  for (unsigned int i = 0; i < clean.vertices.size(); ++i)
    dmax = std::max(dmax, clean.vertices[i].distance(rough.vertices[i]));
  EXPECT_GT(dmax, 0.1);
  EXPECT_LE(dmax, 0.15 + 1e-5);
}

TEST(SurfaceVessel, SurfaceThatIsNotClosed)
{
  const std::string dir = exported("plain", VesselExportOptions());
  const std::string bad = export_dir("open");
  std::filesystem::create_directories(bad);
  TriangleSurface s = read_stl(dir + "/lumen.stl", "lumen");
  // A hole in the middle of the lumen: two triangles removed.
  s.triangles.erase(s.triangles.begin() + s.triangles.size() / 2,
                    s.triangles.begin() + s.triangles.size() / 2 + 2);
  write_stl(s, bad + "/lumen.stl");
  auto overrides                                 = surface_overrides(dir);
  overrides["Surface vessel/Lumen surface file"] = bad + "/lumen.stl";
  const std::string msg                          = message_of([&] {
    mesh_testing::make_builder(mesh_testing::preset("demo"), overrides).build();
  });
  EXPECT_NE(msg.find("is not closed"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad + "/lumen.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Lumen surface file"), std::string::npos) << msg;
}

TEST(SurfaceVessel, CentrelineOutsideTheLumen)
{
  const std::string dir = exported("plain", VesselExportOptions());
  const std::string bad = export_dir("outside");
  std::filesystem::create_directories(bad);
  const Centreline      c = Centreline::read_csv(dir + "/centreline.csv");
  std::vector<Point<3>> p = c.get_points();
  // Points from the middle on moved by 15 mm (> the neck's outer radius 12.75
  // mm).
  for (unsigned int i = p.size() / 2; i < p.size(); ++i)
    p[i] += Tensor<1, 3>({0., 15., 0.});
  Centreline(p).write_csv(bad + "/centreline.csv");
  auto overrides                              = surface_overrides(dir);
  overrides["Surface vessel/Centreline file"] = bad + "/centreline.csv";
  const std::string msg                       = message_of([&] {
    mesh_testing::make_builder(mesh_testing::preset("demo"), overrides).build();
  });
  EXPECT_NE(msg.find("the centreline lies outside the lumen surface"),
            std::string::npos)
    << msg;
  EXPECT_NE(msg.find(bad + "/centreline.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" at s = "), std::string::npos) << msg;
}

TEST(SurfaceVessel, VolumeThatDoesNotCoverTheVessel)
{
  const std::string dir = exported("plain", VesselExportOptions());
  const std::string bad = export_dir("cropped");
  std::filesystem::create_directories(bad);
  ScalarImage img = read_vtk_structured_points(dir + "/hounsfield.vtk", "test");
  // Keep the upper half in z (the proximal part): the distal vessel is not
  // covered.
  ScalarImage crop = img;
  crop.n[2]        = img.n[2] / 2;
  crop.origin[2]   = img.origin[2] + (img.n[2] - crop.n[2]) * img.spacing[2];
  crop.values.assign(img.values.end() -
                       std::size_t(crop.n[0]) * crop.n[1] * crop.n[2],
                     img.values.end());
  write_vtk_structured_points(crop, bad + "/hounsfield.vtk");
  auto overrides                                     = surface_overrides(dir);
  overrides["Surface vessel/Hounsfield volume file"] = bad + "/hounsfield.vtk";
  const std::string msg                              = message_of([&] {
    mesh_testing::make_builder(mesh_testing::preset("demo"), overrides).build();
  });
  EXPECT_NE(msg.find("does not cover the vessel"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad + "/hounsfield.vtk"), std::string::npos) << msg;
  // The cropped copy itself reads back what was written (the reader is not the
  // cause).
  const ImageHounsfieldField f(bad + "/hounsfield.vtk", "test");
  EXPECT_EQ(f.image().n[2], crop.n[2]);
  EXPECT_NEAR(f.image().origin[2], crop.origin[2], 1e-9);
}

TEST(SurfaceVessel, VolumeIsTrilinear)
{
  // h = 3 + 2x - y + 0.5z is reproduced exactly by trilinear interpolation.
  ScalarImage img;
  img.origin  = Point<3>(-1., 2., 0.5);
  img.spacing = {{0.5, 1.0, 2.0}};
  img.n       = {{5, 4, 3}};
  for (unsigned int c = 0; c < 3; ++c)
    for (unsigned int b = 0; b < 4; ++b)
      for (unsigned int a = 0; a < 5; ++a)
        {
          const Point<3> x =
            img.origin + Tensor<1, 3>({0.5 * a, 1.0 * b, 2.0 * c});
          img.values.push_back(3. + 2. * x[0] - x[1] + 0.5 * x[2]);
        }
  const std::string dir = export_dir("image");
  std::filesystem::create_directories(dir);
  for (const bool binary : {true, false})
    {
      write_vtk_structured_points(img, dir + "/linear.vtk", "h", binary);
      const ImageHounsfieldField f(dir + "/linear.vtk", "test");
      const Point<3>             x(0.3, 3.7, 2.9);
      EXPECT_NEAR(f.value(x), 3. + 2. * x[0] - x[1] + 0.5 * x[2], 1e-5)
        << binary;
      EXPECT_TRUE(f.covers(x));
      EXPECT_FALSE(f.covers(Point<3>(1.1, 3., 1.)));
    }
}

namespace
{
  /** @p surface with every vertex scaled by @p f about the origin. */
  void
  write_scaled_stl(const std::string &from,
                   const std::string &to,
                   const double       f)
  {
    TriangleSurface s = read_stl(from, "test");
    for (Point<3> &v : s.vertices)
      v *= f;
    write_stl(s, to);
  }

  /** The message of building the demo vessel from @p overrides. */
  std::string
  build_message(const std::map<std::string, std::string> &overrides)
  {
    return message_of([&] {
      mesh_testing::make_builder(mesh_testing::preset("demo"), overrides)
        .build();
    });
  }
} // namespace

TEST(SurfaceVessel, SurfacesInMetres)
{
  // A vessel 22.5 mm wide written in metres (0.0225) against a centreline in
  // mm: refused before any ray is cast, naming the file and the unit.
  const std::string dir = exported("plain", VesselExportOptions());
  const std::string bad = export_dir("metres");
  std::filesystem::create_directories(bad);
  write_scaled_stl(dir + "/lumen.stl", bad + "/lumen.stl", 1e-3);
  write_scaled_stl(dir + "/outer.stl", bad + "/outer.stl", 1e-3);
  auto overrides                                 = surface_overrides(dir);
  overrides["Surface vessel/Lumen surface file"] = bad + "/lumen.stl";
  overrides["Surface vessel/Outer surface file"] = bad + "/outer.stl";
  const std::string msg                          = build_message(overrides);
  EXPECT_NE(msg.find("mismatched units"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad + "/lumen.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Lumen surface file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("in metres"), std::string::npos) << msg;
}

TEST(SurfaceVessel, CentrelineInOtherUnits)
{
  // The surfaces in mm, the centreline in metres or centimetres.
  const std::string dir = exported("plain", VesselExportOptions());
  const std::string bad = export_dir("centreline_units");
  std::filesystem::create_directories(bad);
  const Centreline c = Centreline::read_csv(dir + "/centreline.csv");
  for (const auto &[f, unit] :
       {std::make_pair(1e-3, "metres"), std::make_pair(0.1, "centimetres")})
    {
      std::vector<Point<3>> p = c.get_points();
      for (Point<3> &x : p)
        x *= f;
      const std::string file = bad + "/centreline_" + unit + ".csv";
      Centreline(p).write_csv(file);
      auto overrides                              = surface_overrides(dir);
      overrides["Surface vessel/Centreline file"] = file;
      const std::string msg                       = build_message(overrides);
      EXPECT_NE(msg.find("mismatched units"), std::string::npos) << msg;
      EXPECT_NE(msg.find(file), std::string::npos) << msg;
      EXPECT_NE(msg.find(std::string("centreline looks like it is in ") + unit),
                std::string::npos)
        << msg;
    }
  // The surfaces in centimetres (2.25 wide: a plausible width on its own),
  // the centreline in mm: the surfaces are named.
  write_scaled_stl(dir + "/lumen.stl", bad + "/lumen.stl", 0.1);
  write_scaled_stl(dir + "/outer.stl", bad + "/outer.stl", 0.1);
  auto overrides                                 = surface_overrides(dir);
  overrides["Surface vessel/Lumen surface file"] = bad + "/lumen.stl";
  overrides["Surface vessel/Outer surface file"] = bad + "/outer.stl";
  const std::string msg                          = build_message(overrides);
  EXPECT_NE(msg.find("mismatched units"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad + "/outer.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("surfaces look like they are in centimetres"),
            std::string::npos)
    << msg;
}

TEST(SurfaceVessel, VolumeInMetres)
{
  const std::string dir = exported("plain", VesselExportOptions());
  const std::string bad = export_dir("volume_metres");
  std::filesystem::create_directories(bad);
  ScalarImage img = read_vtk_structured_points(dir + "/hounsfield.vtk", "test");
  for (unsigned int d = 0; d < 3; ++d)
    {
      img.origin[d] *= 1e-3;
      img.spacing[d] *= 1e-3;
    }
  write_vtk_structured_points(img, bad + "/hounsfield.vtk");
  auto overrides                                     = surface_overrides(dir);
  overrides["Surface vessel/Hounsfield volume file"] = bad + "/hounsfield.vtk";
  const std::string msg                              = build_message(overrides);
  EXPECT_NE(msg.find("does not cover the vessel"), std::string::npos) << msg;
  EXPECT_NE(msg.find(bad + "/hounsfield.vtk"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Mismatched units"), std::string::npos) << msg;
  EXPECT_NE(msg.find("in metres"), std::string::npos) << msg;
}

TEST(SurfaceVessel, VolumeInAnotherFormat)
{
  // VTK XML image data (it may carry a Direction the legacy format cannot):
  // refused with what to do, not read as something else.
  const std::string dir = export_dir("image");
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir + "/volume.vti");
    out
      << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\">\n"
         "<ImageData WholeExtent=\"0 1 0 1 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\" "
         "Direction=\"0 -1 0 1 0 0 0 0 1\">\n</ImageData>\n</VTKFile>\n";
  }
  const std::string msg = message_of([&] {
    ImageHounsfieldField f(dir + "/volume.vti", "Hounsfield volume file");
  });
  EXPECT_NE(msg.find(dir + "/volume.vti"), std::string::npos) << msg;
  EXPECT_NE(msg.find("VTK XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("axis-aligned"), std::string::npos) << msg;
}
