#include <deal.II/base/exceptions.h>

#include <modules/core/point_csv.h>
#include <modules/geometry/hounsfield_field.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evar
{
  SpotHounsfieldField::SpotHounsfieldField(const std::vector<Point<3>> &centres,
                                           const double support_radius,
                                           const double background,
                                           const double peak)
    : Function<3>(1)
    , centres(centres)
    , support_radius(support_radius)
    , background(background)
    , peak(peak)
  {
    AssertThrow(support_radius > 0.,
                ExcMessage("Calcification spot radius must be positive."));
  }

  double
  SpotHounsfieldField::value(const Point<3> &p, const unsigned int) const
  {
    double q = 0.;
    for (const auto &c : centres)
      {
        const double xi = p.distance(c) / support_radius;
        if (xi < 1.)
          {
            const double cq = std::cos(0.5 * M_PI * xi);
            q               = std::max(q, cq * cq);
          }
      }
    return background + (peak - background) * q;
  }

  CsvHounsfieldField::CsvHounsfieldField(const std::string &filename)
    : Function<3>(1)
  {
    const PointCsv csv = read_point_csv(filename, 1, 1);
    points             = csv.points;
    for (const auto &v : csv.values)
      values.push_back(v[0]);
    Point<3> upper = points[0];
    lower          = points[0];
    for (const auto &p : points)
      for (unsigned int d = 0; d < 3; ++d)
        {
          lower[d] = std::min(lower[d], p[d]);
          upper[d] = std::max(upper[d], p[d]);
        }
    // About two samples per bucket.
    double vol = 1.;
    for (unsigned int d = 0; d < 3; ++d)
      vol *= std::max(upper[d] - lower[d], 1e-3);
    h = std::max(std::cbrt(2. * vol / points.size()), 1e-3);
    for (unsigned int d = 0; d < 3; ++d)
      n_buckets[d] = static_cast<unsigned int>((upper[d] - lower[d]) / h) + 1;
    buckets.resize(n_buckets[0] * n_buckets[1] * n_buckets[2]);
    for (unsigned int i = 0; i < points.size(); ++i)
      {
        std::array<int, 3> b;
        for (unsigned int d = 0; d < 3; ++d)
          b[d] = static_cast<int>((points[i][d] - lower[d]) / h);
        buckets[bucket_index(b)].push_back(i);
      }
  }

  unsigned int
  CsvHounsfieldField::bucket_index(const std::array<int, 3> &b) const
  {
    return (b[2] * n_buckets[1] + b[1]) * n_buckets[0] + b[0];
  }

  double
  CsvHounsfieldField::value(const Point<3> &p, const unsigned int) const
  {
    std::array<int, 3> c;
    for (unsigned int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(std::floor((p[d] - lower[d]) / h)),
                        0,
                        static_cast<int>(n_buckets[d]) - 1);
    double       best   = std::numeric_limits<double>::max();
    unsigned int best_i = 0;
    // Grow the search shell until a sample is found and the shell is farther
    // than the best distance.
    for (int r = 0;; ++r)
      {
        bool any_bucket = false;
        for (int i = c[0] - r; i <= c[0] + r; ++i)
          for (int j = c[1] - r; j <= c[1] + r; ++j)
            for (int k = c[2] - r; k <= c[2] + r; ++k)
              {
                if (std::max({std::abs(i - c[0]),
                              std::abs(j - c[1]),
                              std::abs(k - c[2])}) != r)
                  continue;
                if (i < 0 || j < 0 || k < 0 || i >= int(n_buckets[0]) ||
                    j >= int(n_buckets[1]) || k >= int(n_buckets[2]))
                  continue;
                any_bucket = true;
                for (const unsigned int s : buckets[bucket_index({{i, j, k}})])
                  {
                    const double d = p.distance_square(points[s]);
                    if (d < best)
                      {
                        best   = d;
                        best_i = s;
                      }
                  }
              }
        if ((best < std::numeric_limits<double>::max() &&
             std::sqrt(best) < r * h) ||
            !any_bucket)
          break;
      }
    return values[best_i];
  }
} // namespace evar
