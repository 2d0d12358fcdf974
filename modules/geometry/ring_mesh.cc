#include <deal.II/base/exceptions.h>

#include <modules/core/geometry_ids.h>
#include <modules/geometry/input_files.h>
#include <modules/geometry/ring_mesh.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace evar
{
  namespace
  {} // namespace

  void
  offset_wall_layers(const std::vector<std::vector<Point<3>>>     &w_pos,
                     const std::vector<std::vector<Tensor<1, 3>>> &w_dir,
                     const double                                  thickness,
                     const unsigned int                            wall_layers,
                     const std::function<std::string(unsigned int)> &inclined,
                     std::vector<VesselRing>                        &rings)
  {
    const unsigned int n_s = w_pos.size() - 1;
    const unsigned int n_t = w_pos[0].size();
    rings.resize(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      {
        VesselRing &r = rings[k];
        r.wall.assign(wall_layers + 1, std::vector<Point<3>>(n_t));
        for (unsigned int j = 0; j < n_t; ++j)
          {
            const Tensor<1, 3> dir = w_dir[k][j];
            const Point<3>     w   = w_pos[k][j];
            const Tensor<1, 3> m =
              w_pos[std::min(k + 1, n_s)][j] - w_pos[k == 0 ? 0 : k - 1][j];
            const Tensor<1, 3> ct =
              w_pos[k][(j + 1) % n_t] - w_pos[k][(j + n_t - 1) % n_t];
            Tensor<1, 3> nu = cross_product_3d(ct, m);
            nu /= nu.norm();
            if (nu * dir < 0.)
              nu = -nu;
            AssertThrow(nu * dir > 0.3, ExcMessage(inclined(k)));
            for (unsigned int l = 0; l <= wall_layers; ++l)
              r.wall[l][j] = w + (thickness * l / wall_layers) * nu;
          }
      }
  }

  CoarseMesh
  build_ring_mesh(const std::vector<VesselRing> &rings,
                  const unsigned int             wall_layers,
                  const unsigned int             ilt_layers,
                  const Centreline              &centreline,
                  const std::string             &context,
                  const double                   arc_length_offset)
  {
    AssertThrow(rings.size() >= 2 && centreline.size() == rings.size(),
                ExcMessage(
                  context +
                  ": a ring mesh needs at least two rings and one centreline "
                  "point per ring."));
    const unsigned int n_s = rings.size() - 1;
    const unsigned int n_t = rings[0].wall[0].size();
    AssertThrow(
      !rings[0].has_ilt && !rings[n_s].has_ilt,
      ExcMessage(
        context + ": the ILT reaches the " +
        (rings[0].has_ilt ?
           "inlet (s = " + fmt(arc_length_offset) + " mm)" :
           "outlet (s = " + fmt(centreline.length() + arc_length_offset) +
             " mm)") +
        "; the vessel must end in healthy (ILT-free) vessel on both sides."));

    CoarseMesh                             mesh;
    std::vector<std::vector<unsigned int>> wall_node(n_s + 1),
      ilt_node(n_s + 1);
    for (unsigned int k = 0; k <= n_s; ++k)
      {
        const VesselRing &q = rings[k];
        AssertDimension(q.wall.size(), wall_layers + 1);
        wall_node[k].resize((wall_layers + 1) * n_t);
        if (q.has_ilt)
          ilt_node[k].resize(ilt_layers * n_t);
        for (unsigned int j = 0; j < n_t; ++j)
          {
            for (unsigned int l = 0; l <= wall_layers; ++l)
              wall_node[k][l * n_t + j] = mesh.add_vertex(q.wall[l][j]);
            if (q.has_ilt)
              for (unsigned int i = 0; i < ilt_layers; ++i)
                ilt_node[k][i * n_t + j] =
                  mesh.add_vertex(q.lumen[j] + (double(i) / ilt_layers) *
                                                 (q.wall[0][j] - q.lumen[j]));
          }
      }
    const auto A = [&](unsigned int k, unsigned int l, unsigned int j) {
      return wall_node[k][l * n_t + (j % n_t)];
    };
    const auto B = [&](unsigned int k, unsigned int i, unsigned int j) {
      return i == ilt_layers ? A(k, 0, j) : ilt_node[k][i * n_t + (j % n_t)];
    };

    for (unsigned int k = 0; k < n_s; ++k)
      {
        const bool ilt_slab = rings[k].has_ilt && rings[k + 1].has_ilt;
        for (unsigned int j = 0; j < n_t; ++j)
          {
            for (unsigned int l = 0; l < wall_layers; ++l)
              mesh.add_hex({{A(k, l, j),
                             A(k, l, j + 1),
                             A(k, l + 1, j),
                             A(k, l + 1, j + 1),
                             A(k + 1, l, j),
                             A(k + 1, l, j + 1),
                             A(k + 1, l + 1, j),
                             A(k + 1, l + 1, j + 1)}},
                           BodyIds::wall);
            mesh.add_boundary_face({{A(k, wall_layers, j),
                                     A(k, wall_layers, j + 1),
                                     A(k + 1, wall_layers, j),
                                     A(k + 1, wall_layers, j + 1)}},
                                   BoundaryIds::abluminal);
            if (!ilt_slab)
              {
                mesh.add_boundary_face({{A(k, 0, j),
                                         A(k, 0, j + 1),
                                         A(k + 1, 0, j),
                                         A(k + 1, 0, j + 1)}},
                                       BoundaryIds::lumen);
                continue;
              }
            for (unsigned int i = 0; i < ilt_layers; ++i)
              mesh.add_hex({{B(k, i, j),
                             B(k, i, j + 1),
                             B(k, i + 1, j),
                             B(k, i + 1, j + 1),
                             B(k + 1, i, j),
                             B(k + 1, i, j + 1),
                             B(k + 1, i + 1, j),
                             B(k + 1, i + 1, j + 1)}},
                           BodyIds::ilt);
            mesh.add_boundary_face({{B(k, 0, j),
                                     B(k, 0, j + 1),
                                     B(k + 1, 0, j),
                                     B(k + 1, 0, j + 1)}},
                                   BoundaryIds::lumen);
            // ILT end faces (the small lumen step at the ILT ends).
            for (const unsigned int kk : {k, k + 1})
              {
                const bool end = (kk == k) ?
                                   (k == 0 || !rings[k - 1].has_ilt) :
                                   (k + 2 > n_s || !rings[k + 2].has_ilt);
                if (end)
                  for (unsigned int i = 0; i < ilt_layers; ++i)
                    mesh.add_boundary_face({{B(kk, i, j),
                                             B(kk, i, j + 1),
                                             B(kk, i + 1, j),
                                             B(kk, i + 1, j + 1)}},
                                           BoundaryIds::lumen);
              }
          }
      }
    for (unsigned int j = 0; j < n_t; ++j)
      for (unsigned int l = 0; l < wall_layers; ++l)
        {
          mesh.add_boundary_face(
            {{A(0, l, j), A(0, l, j + 1), A(0, l + 1, j), A(0, l + 1, j + 1)}},
            BoundaryIds::inlet);
          mesh.add_boundary_face({{A(n_s, l, j),
                                   A(n_s, l, j + 1),
                                   A(n_s, l + 1, j),
                                   A(n_s, l + 1, j + 1)}},
                                 BoundaryIds::outlet);
        }
    // Inverted cells: a cell of ring segment k is named by the arc length of
    // ring k.
    std::vector<double> cell_s;
    for (unsigned int k = 0; k < n_s; ++k)
      {
        const unsigned int n_cells =
          n_t * (wall_layers +
                 ((rings[k].has_ilt && rings[k + 1].has_ilt) ? ilt_layers : 0));
        cell_s.insert(cell_s.end(),
                      n_cells,
                      centreline.arc_length(k) + arc_length_offset);
      }
    for (unsigned int c = 0; c < mesh.cells.size(); ++c)
      {
        std::array<Point<3>, 8> v;
        for (unsigned int i = 0; i < 8; ++i)
          v[i] = mesh.vertices[mesh.cells[c].vertices[i]];
        AssertThrow(scaled_jacobian(v) > 0.,
                    ExcMessage(context + ": an inverted " +
                               body_name(mesh.cells[c].material_id) +
                               " cell between s = " + fmt(cell_s[c]) +
                               " mm and the next ring."));
      }
    return mesh;
  }

  RingIltDepth::RingIltDepth(const Centreline              &centreline,
                             const std::vector<VesselRing> &rings)
    : centreline(centreline)
    , segments(rings.size())
    , has_ilt(rings.size())
  {
    for (unsigned int k = 0; k < rings.size(); ++k)
      {
        has_ilt[k] = rings[k].has_ilt;
        if (!has_ilt[k])
          continue;
        const Point<3> &c = centreline.get_points()[k];
        for (unsigned int j = 0; j < rings[k].lumen.size(); ++j)
          {
            const Tensor<1, 3> l = rings[k].lumen[j] - c,
                               w = rings[k].wall[0][j] - c;
            segments[k].push_back({{l * centreline.normal(k),
                                    l * centreline.binormal(k),
                                    w * centreline.normal(k),
                                    w * centreline.binormal(k)}});
          }
      }
  }

  double
  blend_between_ring_planes(
    const Centreline &centreline,
    const Point<3>   &X,
    const std::function<double(const Point<3> &, const unsigned int)>
      &value_in_ring)
  {
    const auto signed_distance = [&](const unsigned int k) {
      return (X - centreline.get_points()[k]) * centreline.tangent(k);
    };
    const unsigned int n = centreline.size();
    unsigned int k = std::min(centreline.polyline().project(X).segment, n - 2);
    for (unsigned int it = 0; it < n; ++it)
      if (k > 0 && signed_distance(k) < 0.)
        --k;
      else if (k + 2 < n && signed_distance(k + 1) >= 0.)
        ++k;
      else
        break;
    const double d0 = signed_distance(k), d1 = signed_distance(k + 1);
    const double f = (d0 - d1) > 0. ? std::clamp(d0 / (d0 - d1), 0., 1.) : 0.;
    return (1. - f) * value_in_ring(X, k) + f * value_in_ring(X, k + 1);
  }

  double
  RingIltDepth::depth_in_ring(const Point<3> &X, const unsigned int k) const
  {
    if (!has_ilt[k])
      return 0.;
    const Tensor<1, 3> y   = X - centreline.get_points()[k];
    const double       y_n = y * centreline.normal(k),
                 y_b       = y * centreline.binormal(k);
    const unsigned int n_t = segments[k].size();
    double             a   = std::atan2(y_b, y_n) / (2. * M_PI);
    if (a < 0.)
      a += 1.;
    const double       x  = a * n_t;
    const unsigned int j0 = std::min(static_cast<unsigned int>(x), n_t - 1),
                       j1 = (j0 + 1) % n_t;
    const double f        = x - j0;
    const auto  &p = segments[k][j0], &q = segments[k][j1];
    const double l_n = (1. - f) * p[0] + f * q[0],
                 l_b = (1. - f) * p[1] + f * q[1];
    const double w_n = (1. - f) * p[2] + f * q[2],
                 w_b = (1. - f) * p[3] + f * q[3];
    const double d_n = w_n - l_n, d_b = w_b - l_b, dd = d_n * d_n + d_b * d_b;
    return dd > 0. ? ((y_n - l_n) * d_n + (y_b - l_b) * d_b) / dd : 0.;
  }

  double
  RingIltDepth::value(const Point<3> &X, const unsigned int) const
  {
    return std::clamp(blend_between_ring_planes(centreline,
                                                X,
                                                [this](const Point<3>    &Y,
                                                       const unsigned int k) {
                                                  return depth_in_ring(Y, k);
                                                }),
                      0.,
                      1.);
  }
} // namespace evar
