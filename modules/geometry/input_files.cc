#include <deal.II/base/exceptions.h>

#include <modules/geometry/input_files.h>

#include <fstream>
#include <sstream>

namespace evar
{
  std::string
  fmt(const double x)
  {
    std::ostringstream s;
    s << x;
    return s.str();
  }

  std::string
  fmt(const Point<3> &p)
  {
    std::ostringstream s;
    s << '(' << p[0] << ", " << p[1] << ", " << p[2] << ')';
    return s.str();
  }

  std::string
  resolve_input_file(const std::string &file, const std::string &base)
  {
    if (file.empty() || file[0] == '/' || base.empty())
      return file;
    return base + "/" + file;
  }

  void
  require_input_file(const std::string &file,
                     const std::string &parameter,
                     const std::string &context)
  {
    std::ifstream in(file);
    AssertThrow(!file.empty() && in,
                ExcMessage(
                  context + ": the file '" + file + "' named by parameter '" +
                  parameter +
                  "' does not exist or cannot be read. Check the path."));
  }
} // namespace evar
