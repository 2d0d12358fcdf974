// Issue 7: every graft cell of the stent-graft generator (demo and paper
// presets) has a clear thickness direction for the solid-shell kernel, and
// it is the radial one (the graft is one hexahedron through its thickness).
#include <gtest/gtest.h>
#include <modules/core/geometry_ids.h>
#include <modules/elements/solid_shell_kernel.h>

#include <cmath>
#include <iostream>

#include "mesh_test_utilities.h"

using namespace dealii;
using namespace evar;

class SolidShellGraftMesh : public ::testing::TestWithParam<std::string>
{};

TEST_P(SolidShellGraftMesh, GraftCellsHaveRadialThicknessDirection)
{
  const auto geometry =
    mesh_testing::make_builder(mesh_testing::preset(GetParam()),
                               {{"Geometry/Vessel source", "none"}})
      .build();
  ASSERT_TRUE(geometry.has_stent_graft);
  const CoarseMesh &mesh      = geometry.stent_graft.mesh;
  unsigned int      n_graft   = 0;
  double            max_ratio = 0.;
  for (const auto &cell : mesh.cells)
    if (cell.material_id == BodyIds::graft)
      {
        ++n_graft;
        std::array<Point<3>, 8> X;
        for (unsigned int v = 0; v < 8; ++v)
          X[v] = mesh.vertices[cell.vertices[v]];
        max_ratio = std::max(max_ratio, solid_shell_thickness_ratio(X));
        const unsigned int t =
          solid_shell_thickness_axis(X); // throws if undecidable
        // The thickness edges are radial: along the axis t the vertices
        // move away from the z axis by about the graft thickness, not around.
        for (unsigned int v = 0; v < 8; ++v)
          if (((v >> t) & 1u) == 0)
            {
              const Point<3> &a = X[v], &b = X[v + (1u << t)];
              const double dr = std::hypot(b[0], b[1]) - std::hypot(a[0], a[1]);
              EXPECT_GT(std::abs(dr), 0.99 * a.distance(b))
                << "cell edge not radial";
            }
      }
  std::cout << GetParam() << ": " << n_graft
            << " graft cells, largest thickness / next edge length ratio "
            << max_ratio << " (solid-shell limit 0.7)\n";
  EXPECT_GT(n_graft, 0u);
  EXPECT_LT(max_ratio, 0.7);
}

INSTANTIATE_TEST_SUITE_P(Presets,
                         SolidShellGraftMesh,
                         ::testing::Values("demo", "paper"));
