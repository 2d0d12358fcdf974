#include <deal.II/base/exceptions.h>

#include <modules/core/point_csv.h>
#include <modules/geometry/centreline.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <limits>

namespace evar
{
  Centreline::Centreline(const std::vector<Point<3>> &p,
                         const Tensor<1, 3>          &first_normal_hint)
    : hint(first_normal_hint)
    , curve(p, "Centreline")
    , frames(curve.frames(first_normal_hint))
  {}

  Point<3>
  Centreline::point_at(const double s_query) const
  {
    return curve.point_at(s_query);
  }

  Centreline
  Centreline::sub_curve(const double       s_begin,
                        const double       length,
                        const unsigned int n_points) const
  {
    return Centreline(curve.equidistant_points(s_begin, length, n_points),
                      hint);
  }

  unsigned int
  Centreline::closest_section(const Point<3> &p,
                              const double    search_radius) const
  {
    unsigned int best  = numbers::invalid_unsigned_int;
    double       dbest = std::numeric_limits<double>::max();
    for (unsigned int j = 0; j < curve.n_points(); ++j)
      {
        const Tensor<1, 3> d = p - curve.point(j);
        if (d.norm() > search_radius)
          continue;
        const double a = std::abs(d * curve.tangent(j));
        if (a < dbest)
          {
            dbest = a;
            best  = j;
          }
      }
    return best;
  }

  void
  Centreline::write_csv(const std::string &filename) const
  {
    std::ofstream out(filename);
    AssertThrow(out,
                ExcMessage("Cannot write the centreline file '" + filename +
                           "'."));
    out << "x,y,z,s\n" << std::setprecision(17);
    for (unsigned int j = 0; j < curve.n_points(); ++j)
      out << curve.point(j)[0] << ',' << curve.point(j)[1] << ','
          << curve.point(j)[2] << ',' << curve.arc_length(j) << '\n';
  }

  Centreline
  Centreline::read_csv(const std::string &filename)
  {
    const PointCsv csv = read_point_csv(filename, 0, 1);
    AssertThrow(csv.points.size() >= 2,
                ExcMessage("Centreline file '" + filename +
                           "' holds fewer than two points."));
    const auto &x  = csv.points;
    const auto  at = [&](const unsigned int j) {
      return csv_location(filename, csv.line_numbers[j]);
    };
    double length = 0.;
    for (unsigned int j = 1; j < x.size(); ++j)
      length += x[j].distance(x[j - 1]);
    const double tol = 1e-9 * length;
    for (unsigned int j = 1; j < x.size(); ++j)
      AssertThrow(x[j].distance(x[j - 1]) > tol,
                  ExcMessage(
                    at(j) +
                    ": the centreline point repeats the one before (line " +
                    std::to_string(csv.line_numbers[j - 1]) +
                    "): remove duplicate points."));
    // A centreline runs forward: no segment turns back against the one before.
    for (unsigned int j = 1; j + 1 < x.size(); ++j)
      AssertThrow(
        (x[j] - x[j - 1]) * (x[j + 1] - x[j]) > 0.,
        ExcMessage(
          at(j) +
          ": the centreline turns back by more than 90 degrees at this point "
          "(it is not monotone along the vessel): check the order of the points."));
    // Nor does it cross itself: no two segments that do not share a point come
    // closer than tol.
    const auto segment_distance = [](const Point<3> &p0,
                                     const Point<3> &p1,
                                     const Point<3> &q0,
                                     const Point<3> &q1) {
      // Closest points of two segments (clamped parameters, a few alternations
      // suffice for a check).
      const Tensor<1, 3> u = p1 - p0, v = q1 - q0, w = p0 - q0;
      const double       a = u * u, b = u * v, c = v * v, d = u * w, e = v * w,
                   den = a * c - b * b;
      double s =
        den > 1e-14 * a * c ? std::clamp((b * e - c * d) / den, 0., 1.) : 0.;
      double t = std::clamp((e + b * s) / c, 0., 1.);
      s        = std::clamp((t * b - d) / a, 0., 1.);
      t        = std::clamp((e + b * s) / c, 0., 1.);
      return (p0 + s * u).distance(q0 + t * v);
    };
    for (unsigned int i = 1; i < x.size(); ++i)
      for (unsigned int j = i + 2; j < x.size(); ++j)
        AssertThrow(segment_distance(x[i - 1], x[i], x[j - 1], x[j]) > tol,
                    ExcMessage(
                      "Centreline file '" + filename +
                      "': the segment from line " +
                      std::to_string(csv.line_numbers[j - 1]) + " to line " +
                      std::to_string(csv.line_numbers[j]) +
                      " intersects the segment from line " +
                      std::to_string(csv.line_numbers[i - 1]) + " to line " +
                      std::to_string(csv.line_numbers[i]) +
                      ": a centreline does not cross itself."));
    return Centreline(csv.points);
  }
} // namespace evar
