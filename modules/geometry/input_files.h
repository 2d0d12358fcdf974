#pragma once

#include <deal.II/base/point.h>

#include <string>

namespace evar
{
  using namespace dealii;

  /** @p x as the default ostream prints it (6 significant digits), for messages. */
  std::string
  fmt(const double x);

  /** "(x, y, z)" of @p p, for messages. */
  std::string
  fmt(const Point<3> &p);

  /**
   * A file name from a parameter file: as given if absolute or if
   * @p base_directory is empty, else relative to @p base_directory (the
   * parameter file's directory).
   */
  std::string
  resolve_input_file(const std::string &file,
                     const std::string &base_directory);

  /**
   * Throws, naming @p context, @p file and the @p parameter that gave it, if
   * @p file is empty or cannot be opened for reading.
   */
  void
  require_input_file(const std::string &file,
                     const std::string &parameter,
                     const std::string &context);
} // namespace evar
