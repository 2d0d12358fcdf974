#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A triangulated surface (mm), e.g. the lumen or the outer wall of a
   * vessel segmented from CT. Vertices are shared between triangles
   * (read_stl() merges the corners of the STL triangle soup that have
   * identical coordinates, as every STL writer repeats them exactly).
   * Triangle orientation is not used.
   */
  struct TriangleSurface
  {
    std::vector<Point<3>>                    vertices;
    std::vector<std::array<unsigned int, 3>> triangles;
  };

  /**
   * Read an STL file, ASCII ("solid ... facet normal ... vertex ...") or
   * binary (80-byte header, triangle count, 50 bytes per triangle,
   * little-endian float32); the format is recognised from the file size and
   * content, the stored normals are ignored. STL is what 3D Slicer
   * (Segmentations: export to models), VMTK (vmtksurfacewriter) and most
   * segmentation tools write. Throws, naming @p filename and @p parameter
   * (the parameter that gave the file), if the file is missing, truncated,
   * malformed or has no triangle.
   */
  TriangleSurface
  read_stl(const std::string &filename, const std::string &parameter);

  /** Write @p surface as binary (default) or ASCII STL; normals from the vertex order. */
  void
  write_stl(const TriangleSurface &surface,
            const std::string     &filename,
            const bool             binary = true);

  /** Edge counts of a surface: how far it is from closed, and its boundary
   * loops. */
  struct SurfaceTopology
  {
    /** Edges used by one triangle only (the rims of holes and open ends). */
    unsigned int n_boundary_edges = 0;
    /** Edges used by more than two triangles. */
    unsigned int n_non_manifold_edges = 0;
    /** Connected chains of boundary edges (holes and open ends), with a
     * centroid each. */
    std::vector<Point<3>> boundary_loop_centroids;
  };

  SurfaceTopology
  surface_topology(const TriangleSurface &surface);

  /**
   * Ray casting and closest-point queries on a surface with a bounding volume
   * hierarchy (axis-aligned boxes, median split, a few triangles per leaf):
   * O(log n) per query, so clinical surfaces of 10^5-10^6 triangles are fine.
   */
  class SurfaceRayCaster
  {
  public:
    explicit SurfaceRayCaster(const TriangleSurface &surface);

    /**
     * Distances t in (0, t_max] (mm) of the crossings of the ray
     * origin + t direction (|direction| = 1) with the surface, sorted.
     * Crossings on a shared edge or vertex (closer than 1e-7 mm + 1e-9 t)
     * count once; triangles parallel to the ray are not hit.
     */
    std::vector<double>
    intersections(const Point<3>     &origin,
                  const Tensor<1, 3> &direction,
                  const double        t_max) const;

    /**
     * The point of the surface (a triangle's interior, edge or corner)
     * closest to @p p; its distance from @p p is the unsigned distance field
     * of the surface at @p p.
     */
    Point<3>
    closest_point(const Point<3> &p) const;

    const TriangleSurface &
    surface() const
    {
      return surf;
    }

  private:
    struct Node
    {
      Point<3>     lower, upper;
      unsigned int first = 0,
                   count = 0; ///< leaf: triangles order[first, first+count)
      unsigned int left = 0, right = 0; ///< inner node (count == 0): children
    };
    TriangleSurface           surf;
    std::vector<unsigned int> order;
    std::vector<Node>         nodes;

    unsigned int
    build(const unsigned int first, const unsigned int count);
  };
} // namespace evar
