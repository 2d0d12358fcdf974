#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Synthetic Hounsfield field h(x) (HU) of spherical calcification spots
   * (METHOD (E21), section 5): h = h_b + (h_p - h_b) max_i q(|x - c_i| / r),
   * q(xi) = cos^2(pi xi / 2) for xi < 1, else 0. Smooth (C1), equal to the
   * background h_b away from the spots and to the peak h_p at the centres.
   * Positions in mm.
   */
  class SpotHounsfieldField : public Function<3>
  {
  public:
    SpotHounsfieldField(const std::vector<Point<3>> &centres,
                        const double                 support_radius,
                        const double                 background,
                        const double                 peak);

    double
    value(const Point<3> &p, const unsigned int component = 0) const override;

    const std::vector<Point<3>> &
    get_centres() const
    {
      return centres;
    }

    /** Radius (mm) of the region where h differs from the background. */
    double
    get_support_radius() const
    {
      return support_radius;
    }

  private:
    std::vector<Point<3>> centres;
    double                support_radius, background, peak;
  };

  /**
   * Hounsfield field sampled at scattered points read from a CSV file
   * (read_point_csv(), modules/core/point_csv.h: lines "x,y,z,hu", mm and
   * HU; an optional header line), e.g. resampled from CT. value() returns
   * the value of the nearest sample (bucket search). Throws naming the file
   * (and line) if it is missing, malformed or empty.
   */
  class CsvHounsfieldField : public Function<3>
  {
  public:
    explicit CsvHounsfieldField(const std::string &filename);

    double
    value(const Point<3> &p, const unsigned int component = 0) const override;

    unsigned int
    n_samples() const
    {
      return points.size();
    }

  private:
    std::vector<Point<3>>              points;
    std::vector<double>                values;
    Point<3>                           lower;
    double                             h = 1.;
    std::array<unsigned int, 3>        n_buckets{{1, 1, 1}};
    std::vector<std::vector<unsigned>> buckets;

    unsigned int
    bucket_index(const std::array<int, 3> &b) const;
  };
} // namespace evar
