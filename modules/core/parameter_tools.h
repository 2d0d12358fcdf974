#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A scalar function of the pseudo-time t from a muparser expression, with
   * a message naming the parameter if the expression does not parse.
   */
  std::shared_ptr<FunctionParser<1>>
  make_time_function(const std::string &expression,
                     const std::string &parameter_name);

  /**
   * A vector function of (x, y, z, t) from ';'-separated muparser
   * expressions, one per component.
   */
  std::shared_ptr<FunctionParser<3>>
  make_space_time_function(const std::string &expression,
                           const unsigned int n_components,
                           const std::string &parameter_name);

  /** Comma-separated names of a list entry, trimmed. */
  std::vector<std::string>
  get_names(ParameterHandler &prm, const std::string &entry);

  /**
   * Parse @p filename into @p prm strictly: an unknown or misspelled entry,
   * a value outside its pattern or a missing file stops with the file, the
   * line and what was expected (deal.II's messages, rethrown readable).
   * Its 'include' lines are read with read_parameter_file().
   */
  void
  parse_parameter_file(ParameterHandler &prm, const std::string &filename);

  /**
   * The text of the parameter file @p filename with each relative path of
   * an 'include' line resolved against the file's own directory (as the
   * file names inside a case are), unless it names a file relative to the
   * current directory (deal.II's own rule, kept for older cases). The lines
   * stay where they are, so deal.II's messages give the file's line
   * numbers. An included file's own includes follow deal.II's rule.
   */
  std::string
  read_parameter_file(const std::string &filename);

  /** Parse @p filename (read_parameter_file()) into @p prm; deal.II's
   * exceptions pass through. */
  void
  parse_input_file(ParameterHandler  &prm,
                   const std::string &filename,
                   const bool         skip_undefined);

  /**
   * Read only the entries @p declare declares (for lists that decide what
   * else to declare, e.g. the body and stage names), skipping everything else.
   */
  void
  parse_parameter_file_partially(
    const std::string                             &filename,
    const std::function<void(ParameterHandler &)> &declare,
    const std::function<void(ParameterHandler &)> &read);
} // namespace evar
