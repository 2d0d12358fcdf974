#include <deal.II/base/exceptions.h>

#include <modules/geometry/triangle_surface.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <numeric>
#include <sstream>

namespace evar
{
  namespace
  {
    /** Merges corners with identical coordinates into shared vertices. */
    class VertexWelder
    {
    public:
      explicit VertexWelder(TriangleSurface &surface)
        : surface(surface)
      {}

      unsigned int
      add(const Point<3> &p)
      {
        const auto [it, inserted] =
          index.emplace(std::array<double, 3>{{p[0], p[1], p[2]}},
                        surface.vertices.size());
        if (inserted)
          surface.vertices.push_back(p);
        return it->second;
      }

    private:
      TriangleSurface                              &surface;
      std::map<std::array<double, 3>, unsigned int> index;
    };

    void
    add_triangle(TriangleSurface               &s,
                 VertexWelder                  &w,
                 const std::array<Point<3>, 3> &p)
    {
      const std::array<unsigned int, 3> t{
        {w.add(p[0]), w.add(p[1]), w.add(p[2])}};
      // Degenerate triangles (two equal corners) carry no surface.
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        s.triangles.push_back(t);
    }
  } // namespace

  TriangleSurface
  read_stl(const std::string &filename, const std::string &parameter)
  {
    const std::string where =
      "STL file '" + filename + "' (parameter '" + parameter + "')";
    std::ifstream in(filename, std::ios::binary);
    AssertThrow(
      !filename.empty() && in,
      ExcMessage(where + " does not exist or cannot be read. Check the path."));
    const std::string bytes((std::istreambuf_iterator<char>(in)),
                            std::istreambuf_iterator<char>());
    TriangleSurface   s;
    VertexWelder      welder(s);

    bool binary = false;
    if (bytes.size() >= 84)
      {
        std::uint32_t n = 0;
        std::memcpy(&n, bytes.data() + 80, 4);
        binary = bytes.size() == 84 + 50 * std::uint64_t(n);
      }
    if (binary)
      {
        std::uint32_t n = 0;
        std::memcpy(&n, bytes.data() + 80, 4);
        for (std::uint32_t i = 0; i < n; ++i)
          {
            const char *rec = bytes.data() + 84 + 50 * std::size_t(i) + 12;
            std::array<Point<3>, 3> p;
            for (unsigned int v = 0; v < 3; ++v)
              for (unsigned int d = 0; d < 3; ++d)
                {
                  float x;
                  std::memcpy(&x, rec + 12 * v + 4 * d, 4);
                  AssertThrow(
                    std::isfinite(x),
                    ExcMessage(
                      where + ": triangle " + std::to_string(i + 1) +
                      " has a coordinate that is not a finite number."));
                  p[v][d] = x;
                }
            add_triangle(s, welder, p);
          }
      }
    else
      {
        std::istringstream text(bytes);
        std::string        word;
        AssertThrow(text >> word && word == "solid",
                    ExcMessage(
                      where +
                      " is neither binary STL (its size is not 84 + 50 x the "
                      "triangle count of its header) nor ASCII STL (it does "
                      "not start with 'solid')."));
        std::array<Point<3>, 3> p;
        unsigned int            n_corners = 0, line = 1;
        std::string             l;
        std::getline(text, l);
        while (std::getline(text, l))
          {
            ++line;
            std::istringstream ls(l);
            if (!(ls >> word) || word != "vertex")
              continue;
            double x, y, z;
            AssertThrow(
              ls >> x >> y >> z && std::isfinite(x) && std::isfinite(y) &&
                std::isfinite(z),
              ExcMessage(
                where + ", line " + std::to_string(line) +
                ": 'vertex' must be followed by three finite numbers."));
            p[n_corners++] = Point<3>(x, y, z);
            if (n_corners == 3)
              {
                add_triangle(s, welder, p);
                n_corners = 0;
              }
          }
        AssertThrow(n_corners == 0,
                    ExcMessage(where + ": the last facet has " +
                               std::to_string(n_corners) +
                               " vertices instead of 3 (truncated file?)."));
      }
    AssertThrow(!s.triangles.empty(),
                ExcMessage(where + " contains no triangle."));
    return s;
  }

  void
  write_stl(const TriangleSurface &surface,
            const std::string     &filename,
            const bool             binary)
  {
    std::ofstream out(filename, std::ios::binary);
    AssertThrow(out,
                ExcMessage("Cannot write the STL file '" + filename + "'."));
    const auto normal = [&](const std::array<unsigned int, 3> &t) {
      const auto  &p = surface.vertices;
      Tensor<1, 3> n = cross_product_3d(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
      return n.norm() > 0. ? Tensor<1, 3>(n / n.norm()) : n;
    };
    if (binary)
      {
        char header[80] = {};
        std::strncpy(header, "evar binary STL, units mm", 79);
        out.write(header, 80);
        const std::uint32_t n = surface.triangles.size();
        out.write(reinterpret_cast<const char *>(&n), 4);
        for (const auto &t : surface.triangles)
          {
            float              rec[12];
            const Tensor<1, 3> nn = normal(t);
            for (unsigned int d = 0; d < 3; ++d)
              rec[d] = nn[d];
            for (unsigned int v = 0; v < 3; ++v)
              for (unsigned int d = 0; d < 3; ++d)
                rec[3 + 3 * v + d] = surface.vertices[t[v]][d];
            out.write(reinterpret_cast<const char *>(rec), 48);
            const std::uint16_t attribute = 0;
            out.write(reinterpret_cast<const char *>(&attribute), 2);
          }
      }
    else
      {
        out << "solid evar\n" << std::setprecision(17);
        for (const auto &t : surface.triangles)
          {
            const Tensor<1, 3> nn = normal(t);
            out << " facet normal " << nn[0] << ' ' << nn[1] << ' ' << nn[2]
                << "\n  outer loop\n";
            for (unsigned int v = 0; v < 3; ++v)
              out << "   vertex " << surface.vertices[t[v]][0] << ' '
                  << surface.vertices[t[v]][1] << ' '
                  << surface.vertices[t[v]][2] << '\n';
            out << "  endloop\n endfacet\n";
          }
        out << "endsolid evar\n";
      }
    AssertThrow(out,
                ExcMessage("Writing the STL file '" + filename + "' failed."));
  }

  SurfaceTopology
  surface_topology(const TriangleSurface &surface)
  {
    std::map<std::pair<unsigned int, unsigned int>, unsigned int> edges;
    for (const auto &t : surface.triangles)
      for (unsigned int e = 0; e < 3; ++e)
        ++edges[std::minmax(t[e], t[(e + 1) % 3])];
    SurfaceTopology           topo;
    std::vector<unsigned int> parent(surface.vertices.size());
    std::iota(parent.begin(), parent.end(), 0u);
    const auto find = [&](unsigned int v) {
      while (parent[v] != v)
        v = parent[v] = parent[parent[v]];
      return v;
    };
    std::vector<bool> on_boundary(surface.vertices.size(), false);
    for (const auto &[e, n] : edges)
      if (n == 1)
        {
          ++topo.n_boundary_edges;
          on_boundary[e.first] = on_boundary[e.second] = true;
          parent[find(e.first)]                        = find(e.second);
        }
      else if (n > 2)
        ++topo.n_non_manifold_edges;
    std::map<unsigned int, std::pair<Point<3>, unsigned int>> loops;
    for (unsigned int v = 0; v < surface.vertices.size(); ++v)
      if (on_boundary[v])
        {
          auto &l = loops[find(v)];
          l.first += surface.vertices[v];
          ++l.second;
        }
    for (const auto &[root, l] : loops)
      topo.boundary_loop_centroids.push_back(l.first / l.second);
    return topo;
  }

  SurfaceRayCaster::SurfaceRayCaster(const TriangleSurface &surface)
    : surf(surface)
    , order(surface.triangles.size())
  {
    std::iota(order.begin(), order.end(), 0u);
    nodes.reserve(2 * order.size() / 2 + 1);
    if (!order.empty())
      build(0, order.size());
  }

  unsigned int
  SurfaceRayCaster::build(const unsigned int first, const unsigned int count)
  {
    const unsigned int me = nodes.size();
    nodes.emplace_back();
    Point<3> lo, hi, clo, chi;
    for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = clo[d] = std::numeric_limits<double>::max();
        hi[d] = chi[d] = -std::numeric_limits<double>::max();
      }
    const auto centre = [&](const unsigned int t) {
      const auto &v = surf.triangles[t];
      return Point<3>(
        (surf.vertices[v[0]] + surf.vertices[v[1]] + surf.vertices[v[2]]) / 3.);
    };
    for (unsigned int i = first; i < first + count; ++i)
      {
        for (const unsigned int v : surf.triangles[order[i]])
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::min(lo[d], surf.vertices[v][d]);
              hi[d] = std::max(hi[d], surf.vertices[v][d]);
            }
        const Point<3> c = centre(order[i]);
        for (unsigned int d = 0; d < 3; ++d)
          {
            clo[d] = std::min(clo[d], c[d]);
            chi[d] = std::max(chi[d], c[d]);
          }
      }
    nodes[me].lower = lo;
    nodes[me].upper = hi;
    if (count <= 4)
      {
        nodes[me].first = first;
        nodes[me].count = count;
        return me;
      }
    unsigned int axis = 0;
    for (unsigned int d = 1; d < 3; ++d)
      if (chi[d] - clo[d] > chi[axis] - clo[axis])
        axis = d;
    const unsigned int half = count / 2;
    std::nth_element(order.begin() + first,
                     order.begin() + first + half,
                     order.begin() + first + count,
                     [&](const unsigned int a, const unsigned int b) {
                       return centre(a)[axis] < centre(b)[axis];
                     });
    const unsigned int left  = build(first, half);
    const unsigned int right = build(first + half, count - half);
    nodes[me].left           = left;
    nodes[me].right          = right;
    return me;
  }

  std::vector<double>
  SurfaceRayCaster::intersections(const Point<3>     &origin,
                                  const Tensor<1, 3> &direction,
                                  const double        t_max) const
  {
    std::vector<double> hits;
    if (nodes.empty())
      return hits;
    const double              eps = 1e-9;
    std::vector<unsigned int> stack{0};
    while (!stack.empty())
      {
        const Node &node = nodes[stack.back()];
        stack.pop_back();
        // Slab test of the box (slightly enlarged against round-off).
        double t0 = 0., t1 = t_max;
        bool   miss = false;
        for (unsigned int d = 0; d < 3 && !miss; ++d)
          {
            const double pad =
              1e-7 * (1. + std::abs(node.upper[d]) + std::abs(node.lower[d]));
            const double lo = node.lower[d] - pad, hi = node.upper[d] + pad;
            if (std::abs(direction[d]) < 1e-300)
              miss = origin[d] < lo || origin[d] > hi;
            else
              {
                double a = (lo - origin[d]) / direction[d],
                       b = (hi - origin[d]) / direction[d];
                if (a > b)
                  std::swap(a, b);
                t0   = std::max(t0, a);
                t1   = std::min(t1, b);
                miss = t0 > t1;
              }
          }
        if (miss)
          continue;
        if (node.count == 0)
          {
            stack.push_back(node.left);
            stack.push_back(node.right);
            continue;
          }
        for (unsigned int i = node.first; i < node.first + node.count; ++i)
          {
            // Moeller-Trumbore, barycentric bounds inclusive up to eps.
            const auto        &t   = surf.triangles[order[i]];
            const Point<3>    &p0  = surf.vertices[t[0]];
            const Tensor<1, 3> e1  = surf.vertices[t[1]] - p0,
                               e2  = surf.vertices[t[2]] - p0;
            const Tensor<1, 3> pv  = cross_product_3d(direction, e2);
            const double       det = e1 * pv;
            if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm())
              continue;
            const Tensor<1, 3> tv = origin - p0;
            const double       u  = (tv * pv) / det;
            if (u < -eps || u > 1. + eps)
              continue;
            const Tensor<1, 3> qv = cross_product_3d(tv, e1);
            const double       v  = (direction * qv) / det;
            if (v < -eps || u + v > 1. + eps)
              continue;
            const double d = (e2 * qv) / det;
            if (d > 0. && d <= t_max)
              hits.push_back(d);
          }
      }
    std::sort(hits.begin(), hits.end());
    std::vector<double> merged;
    for (const double h : hits)
      if (merged.empty() || h - merged.back() > 1e-7 + 1e-9 * h)
        merged.push_back(h);
    return merged;
  }

  namespace
  {
    /** Closest point of the triangle (a, b, c) to p (Ericson, Real-Time
     * Collision Detection, 5.1.5: Voronoi regions of corners, edges, face). */
    Point<3>
    closest_on_triangle(const Point<3> &p,
                        const Point<3> &a,
                        const Point<3> &b,
                        const Point<3> &c)
    {
      const Tensor<1, 3> ab = b - a, ac = c - a, ap = p - a;
      const double       d1 = ab * ap, d2 = ac * ap;
      if (d1 <= 0. && d2 <= 0.)
        return a;
      const Tensor<1, 3> bp = p - b;
      const double       d3 = ab * bp, d4 = ac * bp;
      if (d3 >= 0. && d4 <= d3)
        return b;
      const double vc = d1 * d4 - d3 * d2;
      if (vc <= 0. && d1 >= 0. && d3 <= 0.)
        return a + (d1 / (d1 - d3)) * ab;
      const Tensor<1, 3> cp = p - c;
      const double       d5 = ab * cp, d6 = ac * cp;
      if (d6 >= 0. && d5 <= d6)
        return c;
      const double vb = d5 * d2 - d1 * d6;
      if (vb <= 0. && d2 >= 0. && d6 <= 0.)
        return a + (d2 / (d2 - d6)) * ac;
      const double va = d3 * d6 - d5 * d4;
      if (va <= 0. && d4 - d3 >= 0. && d5 - d6 >= 0.)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
      const double denom = 1. / (va + vb + vc);
      return a + (vb * denom) * ab + (vc * denom) * ac;
    }
  } // namespace

  Point<3>
  SurfaceRayCaster::closest_point(const Point<3> &p) const
  {
    AssertThrow(!nodes.empty(),
                ExcMessage("closest_point() on a surface without triangles."));
    const auto box_distance2 = [&](const Node &node) {
      double d2 = 0.;
      for (unsigned int d = 0; d < 3; ++d)
        {
          const double e =
            std::max({node.lower[d] - p[d], 0., p[d] - node.upper[d]});
          d2 += e * e;
        }
      return d2;
    };
    Point<3>                  best;
    double                    best2 = std::numeric_limits<double>::max();
    std::vector<unsigned int> stack{0};
    while (!stack.empty())
      {
        const Node &node = nodes[stack.back()];
        stack.pop_back();
        if (box_distance2(node) >= best2)
          continue;
        if (node.count == 0)
          {
            // Nearer child last, so it is searched first.
            const bool left_nearer = box_distance2(nodes[node.left]) <
                                     box_distance2(nodes[node.right]);
            stack.push_back(left_nearer ? node.right : node.left);
            stack.push_back(left_nearer ? node.left : node.right);
            continue;
          }
        for (unsigned int i = node.first; i < node.first + node.count; ++i)
          {
            const auto    &t  = surf.triangles[order[i]];
            const Point<3> q  = closest_on_triangle(p,
                                                   surf.vertices[t[0]],
                                                   surf.vertices[t[1]],
                                                   surf.vertices[t[2]]);
            const double   d2 = (q - p).norm_square();
            if (d2 < best2)
              {
                best2 = d2;
                best  = q;
              }
          }
      }
    return best;
  }
} // namespace evar
