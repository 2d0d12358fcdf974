#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>

#include <modules/core/parameter_tools.h>

#include <fstream>

namespace evar
{
  std::shared_ptr<FunctionParser<1>>
  make_time_function(const std::string &expression, const std::string &parameter_name)
  {
    auto f = std::make_shared<FunctionParser<1>>(1);
    try
      {
        f->initialize("t", expression, std::map<std::string, double>(), false);
        (void)f->value(Point<1>(0.));
      }
    catch (const std::exception &e)
      {
        AssertThrow(false,
                    ExcMessage("Parameter '" + parameter_name + "': cannot parse the expression '" +
                               expression + "' as a function of t (" + e.what() + ")."));
      }
    return f;
  }

  std::shared_ptr<FunctionParser<3>>
  make_space_time_function(const std::string &expression,
                           const unsigned int n_components,
                           const std::string &parameter_name)
  {
    auto f = std::make_shared<FunctionParser<3>>(n_components);
    try
      {
        f->initialize("x,y,z,t", expression, std::map<std::string, double>(), true);
        Vector<double> v(n_components);
        f->vector_value(Point<3>(), v);
      }
    catch (const std::exception &e)
      {
        AssertThrow(false,
                    ExcMessage("Parameter '" + parameter_name + "': cannot parse '" + expression +
                               "' as " + std::to_string(n_components) +
                               " ';'-separated functions of x,y,z,t (" + e.what() + ")."));
      }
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
      AssertThrow(in.good(),
                  ExcMessage("Cannot open the parameter file '" + filename +
                             "': check the path (relative paths start at the current directory)."));
    }
  } // namespace

  void
  parse_parameter_file(ParameterHandler &prm, const std::string &filename)
  {
    check_readable(filename);
    try
      {
        prm.parse_input(filename, "", false, false);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream msg;
        e.print_info(msg);
        AssertThrow(false,
                    ExcMessage("Invalid parameter file '" + filename + "':\n" + msg.str() +
                               "Run with --print-parameters to see every entry, its "
                               "default and its documentation."));
      }
  }

  void
  parse_parameter_file_partially(const std::string &                            filename,
                                 const std::function<void(ParameterHandler &)> &declare,
                                 const std::function<void(ParameterHandler &)> &read)
  {
    check_readable(filename);
    ParameterHandler prm;
    declare(prm);
    try
      {
        prm.parse_input(filename, "", true, false);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream msg;
        e.print_info(msg);
        AssertThrow(false, ExcMessage("Invalid parameter file '" + filename + "':\n" + msg.str()));
      }
    read(prm);
  }
} // namespace evar
