#include <deal.II/base/exceptions.h>

#include <morphing/control_curve.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace evar
{
  ControlCurve::ControlCurve(std::vector<Point<3>> points)
    : curve_(std::move(points), "Control curve")
  {}



  namespace
  {
    // Splits a data line at commas, semicolons and white space.
    std::vector<std::string>
    split_fields(const std::string &line)
    {
      std::string s = line;
      std::replace(s.begin(), s.end(), ',', ' ');
      std::replace(s.begin(), s.end(), ';', ' ');
      std::replace(s.begin(), s.end(), '\t', ' ');
      std::istringstream       in(s);
      std::vector<std::string> fields;
      std::string              f;
      while (in >> f)
        fields.push_back(f);
      return fields;
    }

    bool
    parse_double(const std::string &field, double &value)
    {
      try
        {
          std::size_t pos = 0;
          value           = std::stod(field, &pos);
          return pos == field.size() && std::isfinite(value);
        }
      catch (...)
        {
          return false;
        }
    }
  } // namespace



  ControlCurve
  ControlCurve::read_csv(const std::string &filename,
                         const unsigned int n_points)
  {
    std::ifstream in(filename);
    AssertThrow(in,
                ExcMessage("Control curve file <" + filename +
                           "> cannot be opened (missing or not readable). "
                           "Check the file name in the parameter file."));
    std::vector<Point<3>> points;
    std::string           line;
    unsigned int          line_number   = 0;
    bool                  seen_anything = false;
    while (std::getline(in, line))
      {
        ++line_number;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#')
          continue;
        const auto fields = split_fields(line);
        double     x[3];
        const bool numeric =
          fields.size() == 3 && parse_double(fields[0], x[0]) &&
          parse_double(fields[1], x[1]) && parse_double(fields[2], x[2]);
        if (!numeric && !seen_anything)
          {
            // A header line: allowed once, as the first non-comment line,
            // and only if none of its fields is a number.
            double dummy;
            bool   any_number = false;
            for (const auto &f : fields)
              any_number = any_number || parse_double(f, dummy);
            AssertThrow(!any_number,
                        ExcMessage("Control curve file <" + filename +
                                   ">, line " + std::to_string(line_number) +
                                   ": expected three numbers x, y, z (mm), "
                                   "got <" +
                                   line + ">."));
            seen_anything = true;
            continue;
          }
        seen_anything = true;
        AssertThrow(numeric,
                    ExcMessage("Control curve file <" + filename + ">, line " +
                               std::to_string(line_number) +
                               ": expected three numbers x, y, z (mm), got <" +
                               line + ">."));
        const Point<3> p(x[0], x[1], x[2]);
        AssertThrow(points.empty() || p.distance(points.back()) > 0.,
                    ExcMessage("Control curve file <" + filename + ">, line " +
                               std::to_string(line_number) +
                               ": point identical to the previous one; the "
                               "tangent is undefined there. Remove the "
                               "duplicate."));
        points.push_back(p);
      }
    AssertThrow(points.size() >= 2,
                ExcMessage("Control curve file <" + filename + "> holds " +
                           std::to_string(points.size()) +
                           " point(s); a curve needs at least two."));
    return ControlCurve(points).resample(n_points);
  }



  Point<3>
  ControlCurve::value(const double s) const
  {
    const double L   = length();
    const double tol = 1e-12 * std::max(1., L);
    AssertThrow(s >= -tol && s <= L + tol,
                ExcMessage("Arc length " + std::to_string(s) +
                           " mm outside the control curve [0, " +
                           std::to_string(L) + "] mm."));
    return curve_.point_at(s);
  }



  ControlCurve
  ControlCurve::resample(const unsigned int n_points) const
  {
    return sub_curve(0., length(), n_points);
  }



  ControlCurve
  ControlCurve::sub_curve(const double       start,
                          const double       sub_length,
                          const unsigned int n_points) const
  {
    return ControlCurve(curve_.equidistant_points(start, sub_length, n_points));
  }



  ControlCurve
  interpolate(const ControlCurve &initial,
              const ControlCurve &target,
              const double        s)
  {
    AssertThrow(initial.n_points() == target.n_points(),
                ExcMessage("Initial and target control curves need the same "
                           "number of points (correspondence by index, E10); "
                           "got " +
                           std::to_string(initial.n_points()) + " and " +
                           std::to_string(target.n_points()) + "."));
    std::vector<Point<3>> p(initial.n_points());
    for (unsigned int j = 0; j < p.size(); ++j)
      {
        p[j] = Point<3>((1. - s) * initial.point(j) + s * target.point(j));
        AssertThrow(j == 0 || p[j].distance(p[j - 1]) > 0.,
                    ExcMessage(
                      "Path interpolation (E10) at s = " + std::to_string(s) +
                      ": points " + std::to_string(j - 1) + " and " +
                      std::to_string(j) +
                      " coincide, the initial and target curves "
                      "run against each other there. Orient C_T so "
                      "that its tangents do not oppose those of "
                      "C_I."));
      }
    return ControlCurve(p);
  }
} // namespace evar
