#include <deal.II/base/exceptions.h>

#include <modules/core/point_csv.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace evar
{
  namespace
  {
    /** @p field parsed completely as a number (finite or not). */
    bool
    parse_number(const std::string &field, double &value)
    {
      if (field.empty())
        return false;
      char *end = nullptr;
      value     = std::strtod(field.c_str(), &end);
      return end == field.c_str() + field.size();
    }

    std::string
    expected_columns(const unsigned int min_values,
                     const unsigned int max_values)
    {
      return "x,y,z followed by " + std::to_string(min_values) +
             (max_values > min_values ? "-" + std::to_string(max_values) : "") +
             " value(s)";
    }

    /**
     * The fields of @p line, separated by commas, semicolons or white space;
     * throws at an empty field.
     */
    std::vector<std::string>
    split_fields(const std::string &line, const std::string &where)
    {
      std::vector<std::string> fields;
      std::string              current;
      bool                     field_since_separator =
        true; // nothing to complain about at the start
      bool       at_start       = true;
      char       last_separator = 0;
      const auto finish_field   = [&]() {
        if (!current.empty())
          {
            fields.push_back(current);
            current.clear();
            field_since_separator = true;
            at_start              = false;
          }
      };
      for (const char c : line)
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' ||
            c == '\f')
          finish_field();
        else if (c == ',' || c == ';')
          {
            finish_field();
            AssertThrow(
              field_since_separator && !at_start,
              ExcMessage(
                where + ": empty field before '" + std::string(1, c) +
                "' (two separators in a row or a separator at the start)."));
            field_since_separator = false;
            last_separator        = c;
          }
        else
          current += c;
      finish_field();
      AssertThrow(field_since_separator,
                  ExcMessage(where + ": trailing " +
                             (last_separator == ',' ? "comma" : "semicolon") +
                             " (empty last column)."));
      return fields;
    }
  } // namespace

  std::string
  csv_location(const std::string &filename, const unsigned int line)
  {
    return "CSV file '" + filename + "', line " + std::to_string(line);
  }

  PointCsv
  read_point_csv(const std::string &filename,
                 const unsigned int min_values,
                 const unsigned int max_values)
  {
    std::ifstream in(filename);
    AssertThrow(
      in,
      ExcMessage(
        "Cannot open the CSV file '" + filename +
        "': it is missing or cannot be "
        "opened for reading (" +
        std::strerror(errno) +
        "). Check the file name in the parameter file (relative names are "
        "relative to the working directory)."));
    PointCsv     out;
    std::string  line;
    unsigned int line_no = 0, n_columns = 0, first_data_line = 0;
    bool         first = true;
    while (std::getline(in, line))
      {
        ++line_no;
        const auto begin = line.find_first_not_of(" \t\r");
        if (begin == std::string::npos || line[begin] == '#')
          continue;
        const std::string              where  = csv_location(filename, line_no);
        const std::vector<std::string> fields = split_fields(line, where);
        std::vector<double>            row(fields.size());
        bool                           any_number = false;
        for (unsigned int i = 0; i < fields.size(); ++i)
          any_number = parse_number(fields[i], row[i]) || any_number;
        if (first && !any_number)
          {
            first = false; // a header line
            continue;
          }
        first = false;
        for (unsigned int i = 0; i < fields.size(); ++i)
          AssertThrow(parse_number(fields[i], row[i]) && std::isfinite(row[i]),
                      ExcMessage(where + ": '" + fields[i] +
                                 "' is not a number (finite numbers " +
                                 "only). Expected " +
                                 expected_columns(min_values, max_values) +
                                 "."));
        AssertThrow(row.size() >= 3 + min_values &&
                      row.size() <= 3 + max_values,
                    ExcMessage(where + ": " + std::to_string(row.size()) +
                               " columns, expected " +
                               expected_columns(min_values, max_values) + "."));
        if (n_columns == 0)
          {
            n_columns       = row.size();
            first_data_line = line_no;
          }
        AssertThrow(row.size() == n_columns,
                    ExcMessage(where + ": " + std::to_string(row.size()) +
                               " columns, but the first data line (line " +
                               std::to_string(first_data_line) + ") has " +
                               std::to_string(n_columns) + "."));
        out.points.emplace_back(row[0], row[1], row[2]);
        out.values.emplace_back(row.begin() + 3, row.end());
        out.line_numbers.push_back(line_no);
      }
    AssertThrow(!out.points.empty(),
                ExcMessage("CSV file '" + filename + "' holds no data lines (" +
                           expected_columns(min_values, max_values) + ")."));
    return out;
  }
} // namespace evar
