#include <deal.II/base/exceptions.h>

#include <modules/geometry/centreline.h>

#include <fstream>
#include <iomanip>
#include <sstream>

namespace evar
{
  Centreline::Centreline(const std::vector<Point<3>> &p, const Tensor<1, 3> &first_normal_hint)
    : hint(first_normal_hint)
    , points(p)
  {
    AssertThrow(points.size() >= 2, ExcMessage("A centreline needs at least two points."));
    const unsigned int m = points.size();
    s.assign(m, 0.);
    for (unsigned int j = 1; j < m; ++j)
      {
        const double ds = points[j].distance(points[j - 1]);
        AssertThrow(ds > 0., ExcMessage("Centreline points " + std::to_string(j - 1) + " and " +
                                        std::to_string(j) + " coincide."));
        s[j] = s[j - 1] + ds;
      }
    t.resize(m);
    n.resize(m);
    b.resize(m);
    for (unsigned int j = 0; j < m; ++j)
      {
        const Tensor<1, 3> d = points[std::min(j + 1, m - 1)] - points[j == 0 ? 0 : j - 1];
        t[j]                 = d / d.norm();
      }
    Tensor<1, 3> n0 = first_normal_hint - (first_normal_hint * t[0]) * t[0];
    if (n0.norm() < 1e-8)
      {
        Tensor<1, 3> e;
        e[std::abs(t[0][0]) < 0.9 ? 0 : 1] = 1.;
        n0                                  = e - (e * t[0]) * t[0];
      }
    n[0] = n0 / n0.norm();
    b[0] = cross_product_3d(t[0], n[0]);
    for (unsigned int j = 1; j < m; ++j)
      {
        const Tensor<1, 3> nj = cross_product_3d(b[j - 1], t[j]);
        n[j]                  = nj / nj.norm();
        const Tensor<1, 3> bj = cross_product_3d(t[j], n[j]);
        b[j]                  = bj / bj.norm();
      }
  }

  Point<3>
  Centreline::point_at(const double s_query) const
  {
    if (s_query <= 0.)
      return points.front();
    if (s_query >= s.back())
      return points.back();
    const unsigned int j =
      std::upper_bound(s.begin(), s.end(), s_query) - s.begin(); // s[j-1] <= s_query < s[j]
    const double f = (s_query - s[j - 1]) / (s[j] - s[j - 1]);
    return points[j - 1] + f * (points[j] - points[j - 1]);
  }

  Centreline
  Centreline::sub_curve(const double s_begin, const double length, const unsigned int n_points) const
  {
    AssertThrow(n_points >= 2, ExcMessage("sub_curve() needs at least two points."));
    AssertThrow(s_begin >= -1e-9 && s_begin + length <= s.back() + 1e-9,
                ExcMessage("The requested piece [" + std::to_string(s_begin) + ", " +
                           std::to_string(s_begin + length) + "] mm leaves the centreline of " +
                           "length " + std::to_string(s.back()) + " mm."));
    std::vector<Point<3>> p(n_points);
    for (unsigned int j = 0; j < n_points; ++j)
      p[j] = point_at(s_begin + length * j / (n_points - 1));
    return Centreline(p, hint);
  }

  unsigned int
  Centreline::closest_section(const Point<3> &p, const double search_radius) const
  {
    unsigned int best  = numbers::invalid_unsigned_int;
    double       dbest = std::numeric_limits<double>::max();
    for (unsigned int j = 0; j < points.size(); ++j)
      {
        const Tensor<1, 3> d = p - points[j];
        if (d.norm() > search_radius)
          continue;
        const double a = std::abs(d * t[j]);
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
    for (unsigned int j = 0; j < points.size(); ++j)
      out << points[j][0] << ',' << points[j][1] << ',' << points[j][2] << ',' << s[j] << '\n';
  }

  Centreline
  Centreline::read_csv(const std::string &filename)
  {
    std::ifstream in(filename);
    AssertThrow(in, ExcMessage("Centreline file '" + filename + "' not found or not readable."));
    std::vector<Point<3>> pts;
    std::string           line;
    unsigned int          line_no = 0;
    while (std::getline(in, line))
      {
        ++line_no;
        if (line.empty() || line[0] == '#')
          continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream ls(line);
        Point<3>           x;
        if (!(ls >> x[0] >> x[1] >> x[2]))
          {
            AssertThrow(pts.empty(),
                        ExcMessage("Centreline file '" + filename + "', line " +
                                   std::to_string(line_no) + ": expected x,y,z numbers."));
            continue; // header
          }
        pts.push_back(x);
      }
    AssertThrow(pts.size() >= 2, ExcMessage("Centreline file '" + filename +
                                            "' holds fewer than two points."));
    return Centreline(pts);
  }
} // namespace evar
