#pragma once

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /** Points with values read from a CSV file, see read_point_csv(). */
  struct PointCsv
  {
    std::vector<Point<3>> points;
    std::vector<std::vector<double>>
      values; ///< values[i]: the columns after x,y,z of point i
    std::vector<unsigned int>
      line_numbers; ///< line_numbers[i]: the file line of point i (from 1)
  };

  /**
   * The one reader of point files (centrelines, control curves, Hounsfield
   * and other field samples): lines "x,y,z,v_1,...,v_n" (mm, then the
   * values in their units) with n in [@p min_values, @p max_values] and the
   * same n on every line.
   * - Fields are separated by commas, semicolons or white space (any mix,
   *   any spacing); an empty field (two separators in a row, or a trailing
   *   comma or semicolon) is an error.
   * - Blank lines and lines whose first non-blank character is '#' are
   *   skipped.
   * - The first remaining line is a header (skipped) if none of its fields
   *   is a number; any later line, or a first line with some numeric fields,
   *   must be all numbers.
   * - Every number must be finite: 'nan' and 'inf' are rejected.
   * Every error (a missing file, a malformed number, a wrong column count, a
   * file without data) throws with the file name, and the line number where
   * there is one.
   */
  PointCsv
  read_point_csv(const std::string &filename,
                 const unsigned int min_values,
                 const unsigned int max_values);

  /** The prefix "CSV file '<filename>', line <line>" of read_point_csv()'s
   * messages, for callers' checks. */
  std::string
  csv_location(const std::string &filename, const unsigned int line);
} // namespace evar
