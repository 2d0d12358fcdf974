#include <deal.II/base/symmetric_tensor.h>

#include <modules/core/ring_fit.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evar
{
  namespace
  {
    std::vector<double>
    summed(const std::vector<double> &local, const MPI_Comm comm)
    {
      std::vector<double> global(local.size());
      Utilities::MPI::sum(local, comm, global);
      return global;
    }

    /** A unit vector orthogonal to the unit vector @p n. */
    Tensor<1, 3>
    orthogonal_unit(const Tensor<1, 3> &n)
    {
      unsigned int smallest = 0;
      for (unsigned int d = 1; d < 3; ++d)
        if (std::abs(n[d]) < std::abs(n[smallest]))
          smallest = d;
      Tensor<1, 3> e;
      e[smallest] = 1.;
      e -= (e * n) * n;
      return e / e.norm();
    }

    /** Solve the symmetric 3x3 system A x = b (A from its entries 00, 01, 02,
     * 11, 12, 22). */
    Tensor<1, 3>
    solve3(const double *a, const Tensor<1, 3> &b, bool &ok)
    {
      Tensor<2, 3> A;
      A[0][0] = a[0];
      A[0][1] = A[1][0] = a[1];
      A[0][2] = A[2][0] = a[2];
      A[1][1]           = a[3];
      A[1][2] = A[2][1] = a[4];
      A[2][2]           = a[5];
      const double det  = determinant(A);
      const double scale =
        std::max({std::abs(a[0]), std::abs(a[3]), std::abs(a[5])});
      ok = std::isfinite(det) && std::abs(det) > 1e-300 &&
           std::abs(det) > 1e-14 * std::pow(scale, 3);
      if (!ok)
        return Tensor<1, 3>();
      return invert(A) * b;
    }
  } // namespace

  std::vector<RingFit>
  fit_rings(const std::vector<std::vector<Point<3>>> &local_points,
            const std::vector<Tensor<1, 3>>          &normals,
            const MPI_Comm                            comm)
  {
    const unsigned int n_rings = local_points.size();
    AssertThrow(normals.empty() || normals.size() == n_rings,
                ExcMessage("fit_rings: one normal per ring or none."));
    std::vector<RingFit> fits(n_rings);

    // Centroids.
    std::vector<double> buffer(4 * n_rings, 0.);
    for (unsigned int k = 0; k < n_rings; ++k)
      for (const auto &p : local_points[k])
        {
          buffer[4 * k] += 1.;
          for (unsigned int d = 0; d < 3; ++d)
            buffer[4 * k + 1 + d] += p[d];
        }
    buffer = summed(buffer, comm);
    for (unsigned int k = 0; k < n_rings; ++k)
      {
        fits[k].n_points =
          static_cast<unsigned int>(std::lround(buffer[4 * k]));
        if (fits[k].n_points > 0)
          for (unsigned int d = 0; d < 3; ++d)
            fits[k].centroid[d] = buffer[4 * k + 1 + d] / buffer[4 * k];
      }

    // Planes: the given normals or the least-spread direction of the points.
    buffer.assign(6 * n_rings, 0.);
    for (unsigned int k = 0; k < n_rings; ++k)
      for (const auto &p : local_points[k])
        {
          const Tensor<1, 3> d = p - fits[k].centroid;
          unsigned int       i = 0;
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int b = a; b < 3; ++b)
              buffer[6 * k + i++] += d[a] * d[b];
        }
    buffer = summed(buffer, comm);
    std::vector<Tensor<1, 3>> e1(n_rings), e2(n_rings);
    for (unsigned int k = 0; k < n_rings; ++k)
      {
        Tensor<1, 3> n;
        if (!normals.empty() && normals[k].norm() > 0.)
          n = normals[k] / normals[k].norm();
        else
          {
            SymmetricTensor<2, 3> C;
            unsigned int          i = 0;
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int b = a; b < 3; ++b)
                C[a][b] = buffer[6 * k + i++];
            n = (fits[k].n_points >= 3) ? eigenvectors(C)[2].second :
                                          Tensor<1, 3>({0., 0., 1.});
          }
        fits[k].normal = n;
        e1[k]          = orthogonal_unit(n);
        e2[k]          = cross_product_3d(n, e1[k]);
      }
    const auto in_plane = [&](const unsigned int k, const Point<3> &p) {
      const Tensor<1, 3> d = p - fits[k].centroid;
      return std::array<double, 2>{{d * e1[k], d * e2[k]}};
    };

    // Algebraic (Kasa) circle: min sum (w + D u + E v + F)^2, w = u^2 + v^2.
    buffer.assign(9 * n_rings, 0.);
    for (unsigned int k = 0; k < n_rings; ++k)
      for (const auto &p : local_points[k])
        {
          const auto   uv = in_plane(k, p);
          const double u = uv[0], v = uv[1], w = u * u + v * v;
          double      *s = &buffer[9 * k];
          s[0] += u * u;
          s[1] += u * v;
          s[2] += u;
          s[3] += v * v;
          s[4] += v;
          s[5] += 1.;
          s[6] += u * w;
          s[7] += v * w;
          s[8] += w;
        }
    buffer = summed(buffer, comm);
    std::vector<std::array<double, 3>> circle(
      n_rings, {{0., 0., 0.}}); // a, b, R in the plane
    std::vector<bool> fitted(n_rings, false);
    for (unsigned int k = 0; k < n_rings; ++k)
      {
        if (fits[k].n_points < 3)
          continue;
        const double *s  = &buffer[9 * k];
        bool          ok = false;
        const auto    x  = solve3(s, Tensor<1, 3>({-s[6], -s[7], -s[8]}), ok);
        if (!ok)
          continue;
        const double a = -0.5 * x[0], b = -0.5 * x[1],
                     R2 = a * a + b * b - x[2];
        if (!(R2 > 0.))
          continue;
        circle[k] = {{a, b, std::sqrt(R2)}};
        fitted[k] = true;
      }

    // Geometric circle: Gauss-Newton on f_i = |(u, v) - (a, b)| - R. Every
    // rank takes the same decisions from the same reduced sums.
    for (unsigned int iteration = 0; iteration < 50; ++iteration)
      {
        buffer.assign(9 * n_rings, 0.);
        for (unsigned int k = 0; k < n_rings; ++k)
          if (fitted[k])
            for (const auto &p : local_points[k])
              {
                const auto   uv = in_plane(k, p);
                const double du = uv[0] - circle[k][0],
                             dv = uv[1] - circle[k][1];
                const double r  = std::sqrt(du * du + dv * dv);
                if (r == 0.)
                  continue;
                const double J[3] = {-du / r, -dv / r, -1.},
                             f    = r - circle[k][2];
                double *s         = &buffer[9 * k];
                s[0] += J[0] * J[0];
                s[1] += J[0] * J[1];
                s[2] += J[0] * J[2];
                s[3] += J[1] * J[1];
                s[4] += J[1] * J[2];
                s[5] += J[2] * J[2];
                s[6] += J[0] * f;
                s[7] += J[1] * f;
                s[8] += J[2] * f;
              }
        buffer        = summed(buffer, comm);
        double change = 0.;
        for (unsigned int k = 0; k < n_rings; ++k)
          if (fitted[k])
            {
              const double *s  = &buffer[9 * k];
              bool          ok = false;
              const auto    dx =
                solve3(s, Tensor<1, 3>({-s[6], -s[7], -s[8]}), ok);
              if (!ok)
                continue;
              for (unsigned int i = 0; i < 3; ++i)
                circle[k][i] += dx[i];
              change = std::max(change, dx.norm() / circle[k][2]);
            }
        if (change < 1e-15)
          break;
      }

    // The measures of every ring.
    std::vector<double> sums(n_rings, 0.),
      mins(n_rings, std::numeric_limits<double>::max()), maxs(3 * n_rings, 0.);
    for (unsigned int k = 0; k < n_rings; ++k)
      for (const auto &p : local_points[k])
        {
          const auto   uv = in_plane(k, p);
          const double du = uv[0] - circle[k][0], dv = uv[1] - circle[k][1];
          const double r = std::sqrt(du * du + dv * dv);
          sums[k] += r;
          mins[k]     = std::min(mins[k], r);
          maxs[3 * k] = std::max(maxs[3 * k], r);
          maxs[3 * k + 1] =
            std::max(maxs[3 * k + 1], std::abs(r - circle[k][2]));
          maxs[3 * k + 2] =
            std::max(maxs[3 * k + 2],
                     std::abs((p - fits[k].centroid) * fits[k].normal));
        }
    sums = summed(sums, comm);
    std::vector<double> global_mins(n_rings), global_maxs(3 * n_rings);
    Utilities::MPI::min(mins, comm, global_mins);
    Utilities::MPI::max(maxs, comm, global_maxs);
    for (unsigned int k = 0; k < n_rings; ++k)
      {
        RingFit &f = fits[k];
        if (f.n_points == 0)
          continue;
        f.centre = f.centroid + circle[k][0] * e1[k] + circle[k][1] * e2[k];
        f.mean_radius = sums[k] / f.n_points;
        f.radius      = fitted[k] ? circle[k][2] : f.mean_radius;
        f.min_radius  = global_mins[k];
        f.max_radius  = global_maxs[3 * k];
        // Without a fitted circle the deviation is from the mean distance.
        f.max_deviation    = fitted[k] ? global_maxs[3 * k + 1] :
                                         std::max(f.max_radius - f.mean_radius,
                                               f.mean_radius - f.min_radius);
        f.max_out_of_plane = global_maxs[3 * k + 2];
      }
    return fits;
  }
} // namespace evar
