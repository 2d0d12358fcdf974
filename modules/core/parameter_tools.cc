#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <modules/core/parameter_tools.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace evar
{
  namespace
  {
    /** What the parser said, without deal.II's file, line and stack trace. */
    std::string
    parser_message(const std::exception &e)
    {
      if (const auto *d = dynamic_cast<const ExceptionBase *>(&e))
        {
          std::ostringstream info;
          d->print_info(info);
          return Utilities::trim(info.str());
        }
      return e.what();
    }
  } // namespace

  std::shared_ptr<FunctionParser<1>>
  make_time_function(const std::string &expression,
                     const std::string &parameter_name)
  {
    auto   f     = std::make_shared<FunctionParser<1>>(1);
    double value = 0.;
    try
      {
        f->initialize("t", expression, std::map<std::string, double>(), false);
        value = f->value(Point<1>(0.));
      }
    catch (const std::exception &e)
      {
        AssertThrow(false,
                    ExcMessage("Parameter '" + parameter_name +
                               "': cannot parse the expression '" + expression +
                               "' as a function of t (" + parser_message(e) +
                               ")."));
      }
    AssertThrow(std::isfinite(value),
                ExcMessage("Parameter '" + parameter_name +
                           "': the expression '" + expression +
                           "' is not finite at t = 0 (" +
                           std::to_string(value) + ")."));
    return f;
  }

  std::shared_ptr<FunctionParser<3>>
  make_space_time_function(const std::string &expression,
                           const unsigned int n_components,
                           const std::string &parameter_name)
  {
    auto           f = std::make_shared<FunctionParser<3>>(n_components);
    Vector<double> v(n_components), w(n_components);
    // Where a value is checked: at the origin and at a point off every axis
    // and plane (an expression may be singular at the origin, e.g. x /
    // sqrt(x^2 + z^2) on a tube around the y axis, and be fine on the mesh);
    // refused only if not finite at both (e.g. '0/0').
    const Point<3> off_axis(1.7, 2.3, 3.1);
    try
      {
        f->initialize("x,y,z,t",
                      expression,
                      std::map<std::string, double>(),
                      true);
        f->vector_value(Point<3>(), v);
        f->vector_value(off_axis, w);
      }
    catch (const std::exception &e)
      {
        AssertThrow(false,
                    ExcMessage("Parameter '" + parameter_name +
                               "': cannot parse '" + expression + "' as " +
                               std::to_string(n_components) +
                               " ';'-separated functions of x,y,z,t (" +
                               parser_message(e) + ")."));
      }
    for (unsigned int c = 0; c < n_components; ++c)
      AssertThrow(std::isfinite(v[c]) || std::isfinite(w[c]),
                  ExcMessage(
                    "Parameter '" + parameter_name + "': component " +
                    std::to_string(c) + " of '" + expression +
                    "' is not finite at t = 0, neither at x = y = z = 0 (" +
                    std::to_string(v[c]) + ") nor at (1.7, 2.3, 3.1) (" +
                    std::to_string(w[c]) + ")."));
    return f;
  }

  std::vector<std::string>
  get_names(ParameterHandler &prm, const std::string &entry)
  {
    return Utilities::split_string_list(prm.get(entry));
  }

  namespace
  {
    void
    check_readable(const std::string &filename)
    {
      std::ifstream in(filename);
      AssertThrow(
        in.good(),
        ExcMessage(
          "Cannot open the parameter file '" + filename +
          "': check the path (relative paths start at the current directory)."));
    }
  } // namespace

  std::string
  read_parameter_file(const std::string &filename)
  {
    check_readable(filename);
    std::ifstream     in(filename);
    const std::string directory = std::filesystem::path(filename).parent_path();
    std::ostringstream text;
    std::string        line;
    while (std::getline(in, line))
      {
        const auto first = line.find_first_not_of(" \t");
        if (first != std::string::npos &&
            line.compare(first, 8, "include ") == 0)
          {
            std::string file = line.substr(first + 8);
            file             = file.substr(0, file.find('#'));
            file             = Utilities::trim(file);
            if (!file.empty() && file[0] != '/' && !directory.empty() &&
                !std::ifstream(file).good())
              line =
                line.substr(0, first) + "include " + directory + "/" + file;
          }
        text << line << '\n';
      }
    return text.str();
  }

  void
  parse_input_file(ParameterHandler  &prm,
                   const std::string &filename,
                   const bool         skip_undefined)
  {
    const auto extension = std::filesystem::path(filename).extension();
    if (extension == ".json" || extension == ".xml")
      {
        prm.parse_input(filename, "", skip_undefined, false);
        return;
      }
    std::istringstream in(read_parameter_file(filename));
    prm.parse_input(in, filename, "", skip_undefined);
  }

  void
  parse_parameter_file(ParameterHandler &prm, const std::string &filename)
  {
    check_readable(filename);
    try
      {
        parse_input_file(prm, filename, false);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream msg;
        e.print_info(msg);
        AssertThrow(false,
                    ExcMessage(
                      "Invalid parameter file '" + filename + "':\n" +
                      msg.str() +
                      "Run with --print-parameters to see every entry, its "
                      "default and its documentation."));
      }
  }

  void
  parse_parameter_file_partially(
    const std::string                             &filename,
    const std::function<void(ParameterHandler &)> &declare,
    const std::function<void(ParameterHandler &)> &read)
  {
    check_readable(filename);
    ParameterHandler prm;
    declare(prm);
    try
      {
        parse_input_file(prm, filename, true);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream msg;
        e.print_info(msg);
        AssertThrow(false,
                    ExcMessage("Invalid parameter file '" + filename + "':\n" +
                               msg.str()));
      }
    read(prm);
  }
} // namespace evar
