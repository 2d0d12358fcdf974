#include <deal.II/base/exceptions.h>

#include <modules/core/point_csv.h>
#include <modules/geometry/centreline.h>

#include <fstream>
#include <iomanip>
#include <limits>

namespace evar
{
  Centreline::Centreline(const std::vector<Point<3>> &p, const Tensor<1, 3> &first_normal_hint)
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
  Centreline::sub_curve(const double s_begin, const double length, const unsigned int n_points) const
  {
    return Centreline(curve.equidistant_points(s_begin, length, n_points), hint);
  }

  unsigned int
  Centreline::closest_section(const Point<3> &p, const double search_radius) const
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
    AssertThrow(out, ExcMessage("Cannot write the centreline file '" + filename + "'."));
    out << "x,y,z,s\n" << std::setprecision(17);
    for (unsigned int j = 0; j < curve.n_points(); ++j)
      out << curve.point(j)[0] << ',' << curve.point(j)[1] << ',' << curve.point(j)[2] << ','
          << curve.arc_length(j) << '\n';
  }

  Centreline
  Centreline::read_csv(const std::string &filename)
  {
    const PointCsv csv = read_point_csv(filename, 0, 1);
    AssertThrow(csv.points.size() >= 2, ExcMessage("Centreline file '" + filename +
                                                   "' holds fewer than two points."));
    return Centreline(csv.points);
  }
} // namespace evar
