// compare_results: checks named quantities of a case's CSV output against a
// reference file (the regression check of every evar_add_case, see
// tests/README.md). Plain C++17, no deal.II, no python.
//
//   compare_results <reference file> [<output directory>]
//
// Paths in the reference file are relative to <output directory> (default:
// the current directory, which for a case is build/tests/cases/<case>).
//
// Reference file format
// ---------------------
// One comparison per line; empty lines and lines whose first non-blank
// character is '#' are ignored. A comparison is a list of fields separated
// by '|', each a keyword followed by its argument:
//
//   file output/default/history.csv | row step=3 | column max_displacement
//     | value 6.37163012923 | relative 1e-7 | why Newton increments to 1e-9
//
// (one line in the file; wrapped here). Fields, in any order:
//
//   file <path>         CSV file: a header line of column names, then one
//                       row per line, fields separated by ','.
//   row <selector>      which row, or which reduction over rows:
//                         first, last      the first / last row
//                         <n>              the n-th row (1 = the first row
//                                          after the header)
//                         max, min         largest / smallest value of the
//                                          column
//                         count            number of rows (takes no column)
//                         k=v[, k2=v2...]  the one row whose column k holds
//                                          v (and k2 holds v2, ...); none or
//                                          several such rows is an error
//                       The first five may be followed by such conditions
//                       and then act on the matching rows only ("last
//                       stage=inflate", "count stage=prestress hold").
//                       A value v matches a cell numerically when both are
//                       numbers (t=0.5 matches 0.50 and 5e-1), otherwise as
//                       text (blanks at the ends ignored).
//   column <name>       the column, by its header name.
//   value <number>      the expected value.
//   relative <r>        tolerance r |value|,
//   absolute <a>        tolerance a; given both, the larger one applies;
//   exact               tolerance 0 (counts, DOF numbers).
//                       Exactly one of exact / {relative, absolute} is
//                       required.
//   why <text>          why the tolerance has its size (required: the rest of
//                       the line, '|' not allowed in it).
//   name <text>         optional name printed for the comparison; default
//                       <file name>[<row>].<column>.
//
// A comparison passes if |got - value| <= tolerance (NaN never passes). The
// tool prints one line per comparison (ok/FAIL, name, expected, got, error,
// tolerance) and exits with
//   0  every comparison passed,
//   1  a comparison failed or could not be evaluated (missing file, column
//      or row, a cell that is not a number),
//   2  the reference file is missing, malformed or has no comparison.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
  std::string
  trim(const std::string &s)
  {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos)
      return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
  }

  std::vector<std::string>
  split(const std::string &s, const char sep)
  {
    std::vector<std::string> parts;
    std::string              part;
    std::istringstream       in(s);
    while (std::getline(in, part, sep))
      parts.push_back(trim(part));
    if (!s.empty() && s.back() == sep)
      parts.emplace_back();
    return parts;
  }

  /** The number in @p s if all of it (up to blanks) is one. */
  std::optional<double>
  parse_number(const std::string &s)
  {
    const std::string t = trim(s);
    if (t.empty())
      return std::nullopt;
    errno            = 0;
    char        *end = nullptr;
    const double v   = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size() || errno == ERANGE)
      return std::nullopt;
    return v;
  }

  std::string
  format(const double v, const int digits = 12)
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
  }

  /** Thrown for an error in the reference file itself (exit 2). */
  struct ReferenceError : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  /** Thrown when a comparison cannot be evaluated (counts as a failure). */
  struct EvaluationError : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  struct Csv
  {
    std::vector<std::string>              header;
    std::vector<std::vector<std::string>> rows;
    std::vector<unsigned int>             line_numbers;

    unsigned int
    column(const std::string &name, const std::string &file) const
    {
      const auto it = std::find(header.begin(), header.end(), name);
      if (it == header.end())
        {
          std::string list;
          for (const auto &h : header)
            list += (list.empty() ? "" : ", ") + h;
          throw EvaluationError("no column '" + name + "' in " + file +
                                " (columns: " + list + ")");
        }
      return it - header.begin();
    }
  };

  Csv
  read_csv(const std::string &path)
  {
    std::ifstream in(path);
    if (!in)
      throw EvaluationError("cannot open " + path +
                            " (the case did not write it?)");
    Csv          csv;
    std::string  line;
    unsigned int n = 0;
    while (std::getline(in, line))
      {
        ++n;
        if (trim(line).empty())
          continue;
        auto fields = split(line, ',');
        if (csv.header.empty())
          {
            csv.header = fields;
            continue;
          }
        if (fields.size() != csv.header.size())
          throw EvaluationError(path + ":" + std::to_string(n) + ": " +
                                std::to_string(fields.size()) +
                                " fields, the header has " +
                                std::to_string(csv.header.size()));
        csv.rows.push_back(std::move(fields));
        csv.line_numbers.push_back(n);
      }
    if (csv.header.empty())
      throw EvaluationError(path + " is empty (no header line)");
    return csv;
  }

  struct Condition
  {
    std::string key, value;
  };

  struct RowSelector
  {
    enum Kind
    {
      first,
      last,
      index,
      match,
      max,
      min,
      count
    } kind                   = first;
    unsigned int           n = 0;
    std::vector<Condition> conditions;
  };

  std::vector<Condition>
  parse_conditions(const std::string &s, const std::string &where)
  {
    std::vector<Condition> c;
    if (trim(s).empty())
      return c;
    for (const auto &part : split(s, ','))
      {
        const auto eq = part.find('=');
        if (eq == std::string::npos || trim(part.substr(0, eq)).empty())
          throw ReferenceError(where + ": row condition '" + part +
                               "' is not <column>=<value>");
        c.push_back({trim(part.substr(0, eq)), trim(part.substr(eq + 1))});
      }
    return c;
  }

  RowSelector
  parse_row(const std::string &s, const std::string &where)
  {
    RowSelector       r;
    const std::string word = s.substr(0, s.find(' '));
    const std::string rest =
      word.size() < s.size() ? trim(s.substr(word.size())) : "";
    const bool is_index =
      !word.empty() && word.size() <= 9 &&
      word.find_first_not_of("0123456789") == std::string::npos;
    if (word == "first" || word == "last" || word == "max" || word == "min" ||
        word == "count" || is_index)
      {
        r.kind       = word == "first" ? RowSelector::first :
                       word == "last"  ? RowSelector::last :
                       word == "max"   ? RowSelector::max :
                       word == "min"   ? RowSelector::min :
                       word == "count" ? RowSelector::count :
                                         RowSelector::index;
        r.n          = is_index ? std::stoul(word) : 0;
        r.conditions = parse_conditions(rest, where);
        if (is_index && r.n == 0)
          throw ReferenceError(where + ": row 0: data rows count from 1");
      }
    else if (s.find('=') != std::string::npos)
      {
        r.kind       = RowSelector::match;
        r.conditions = parse_conditions(s, where);
      }
    else
      throw ReferenceError(
        where + ": row '" + s +
        "' is none of first, last, <n>, max, min, count (each optionally followed by "
        "<column>=<value>[, ...]) or <column>=<value>[, ...]");
    return r;
  }

  struct Comparison
  {
    std::string where; // reference file:line
    std::string file, row_text, column, name, why;
    RowSelector row;
    double      value    = 0.;
    double      relative = 0., absolute = 0.;
    bool        exact = false;

    double
    tolerance() const
    {
      return std::max(absolute, relative * std::abs(value));
    }

    std::string
    tolerance_text() const
    {
      if (exact)
        return "exact";
      std::string t;
      if (relative > 0. || absolute == 0.)
        t = "relative " + format(relative, 3);
      if (absolute > 0.)
        t += (t.empty() ? "" : ", ") + std::string("absolute ") +
             format(absolute, 3);
      return t;
    }
  };

  Comparison
  parse_comparison(const std::string &line, const std::string &where)
  {
    Comparison c;
    c.where = where;
    std::map<std::string, std::string> fields;
    for (const auto &field : split(line, '|'))
      {
        const std::string key = field.substr(0, field.find(' '));
        const std::string arg =
          key.size() < field.size() ? trim(field.substr(key.size())) : "";
        static const std::vector<std::string> keys = {"file",
                                                      "row",
                                                      "column",
                                                      "value",
                                                      "relative",
                                                      "absolute",
                                                      "exact",
                                                      "why",
                                                      "name"};
        if (key.empty())
          throw ReferenceError(
            where +
            ": empty field (two '|' in a row, or '|' at an end of the line)");
        if (std::find(keys.begin(), keys.end(), key) == keys.end())
          throw ReferenceError(
            where + ": unknown field '" + key +
            "' (fields: file, row, column, value, relative, absolute, exact, why, name)");
        if (fields.count(key))
          throw ReferenceError(where + ": field '" + key + "' given twice");
        if (key == "exact" ? !arg.empty() : arg.empty())
          throw ReferenceError(
            where + ": field '" + key + "' " +
            (key == "exact" ? "takes no argument" : "needs an argument"));
        fields[key] = arg;
      }
    for (const std::string required : {"file", "row", "value", "why"})
      if (!fields.count(required))
        throw ReferenceError(where + ": no '" + required + "' field" +
                             (required == std::string("why") ?
                                " (say why the tolerance has its size)" :
                                ""));
    c.file     = fields["file"];
    c.row_text = fields["row"];
    c.row      = parse_row(c.row_text, where);
    c.why      = fields["why"];
    if (c.row.kind == RowSelector::count)
      {
        if (fields.count("column"))
          throw ReferenceError(where +
                               ": 'row count' counts rows and takes no column");
      }
    else if (!fields.count("column"))
      throw ReferenceError(where + ": no 'column' field");
    else
      c.column = fields["column"];

    const auto number = [&](const std::string &key) {
      const auto v = parse_number(fields[key]);
      if (!v || !std::isfinite(*v))
        throw ReferenceError(where + ": " + key + " '" + fields[key] +
                             "' is not a finite number");
      return *v;
    };
    c.value = number("value");
    c.exact = fields.count("exact") > 0;
    if (c.exact && (fields.count("relative") || fields.count("absolute")))
      throw ReferenceError(
        where +
        ": 'exact' and a relative/absolute tolerance exclude each other");
    if (!c.exact && !fields.count("relative") && !fields.count("absolute"))
      throw ReferenceError(
        where + ": no tolerance (exact, relative <r> or absolute <a>)");
    if (fields.count("relative"))
      c.relative = number("relative");
    if (fields.count("absolute"))
      c.absolute = number("absolute");
    if (c.relative < 0. || c.absolute < 0.)
      throw ReferenceError(where + ": negative tolerance");

    const std::string base = c.file.substr(c.file.find_last_of('/') + 1);
    c.name                 = fields.count("name") ? fields["name"] :
                                                    base + "[" + c.row_text + "]" +
                                      (c.column.empty() ? "" : "." + c.column);
    return c;
  }

  bool
  matches(const std::string &cell, const std::string &wanted)
  {
    const auto a = parse_number(cell), b = parse_number(wanted);
    if (a && b)
      return *a == *b;
    return trim(cell) == wanted;
  }

  double
  cell_number(const Csv         &csv,
              const std::string &file,
              const unsigned int row,
              const unsigned int col)
  {
    const auto v = parse_number(csv.rows[row][col]);
    if (!v)
      throw EvaluationError(file + ":" + std::to_string(csv.line_numbers[row]) +
                            ": column '" + csv.header[col] + "' holds '" +
                            csv.rows[row][col] + "', not a number");
    return *v;
  }

  /** The quantity a comparison names, read from @p csv. */
  double
  evaluate(const Comparison &c, const Csv &csv, const std::string &file)
  {
    const auto               &r = c.row;
    std::vector<unsigned int> rows;
    {
      std::vector<std::pair<unsigned int, unsigned int>>
        conditions; // column, index into r.conditions
      for (unsigned int k = 0; k < r.conditions.size(); ++k)
        conditions.emplace_back(csv.column(r.conditions[k].key, file), k);
      for (unsigned int i = 0; i < csv.rows.size(); ++i)
        if (std::all_of(conditions.begin(),
                        conditions.end(),
                        [&](const auto &cond) {
                          return matches(csv.rows[i][cond.first],
                                         r.conditions[cond.second].value);
                        }))
          rows.push_back(i);
    }
    if (r.kind == RowSelector::count)
      return rows.size();

    const unsigned int col = csv.column(c.column, file);
    if (rows.empty())
      throw EvaluationError(
        "no row " +
        (r.conditions.empty() ? std::string("at all") : "with " + c.row_text) +
        " in " + file + " (" + std::to_string(csv.rows.size()) + " rows)");
    switch (r.kind)
      {
        case RowSelector::first:
          return cell_number(csv, file, rows.front(), col);
        case RowSelector::last:
          return cell_number(csv, file, rows.back(), col);
        case RowSelector::index:
          if (r.n > rows.size())
            throw EvaluationError("no row " + std::to_string(r.n) + " in " +
                                  file + " (" + std::to_string(rows.size()) +
                                  " rows)");
          return cell_number(csv, file, rows[r.n - 1], col);
        case RowSelector::match:
          if (rows.size() > 1)
            throw EvaluationError(std::to_string(rows.size()) + " rows with " +
                                  c.row_text + " in " + file + " (lines " +
                                  std::to_string(csv.line_numbers[rows[0]]) +
                                  ", " +
                                  std::to_string(csv.line_numbers[rows[1]]) +
                                  (rows.size() > 2 ? ", ..." : "") +
                                  "); the condition must select one");
          return cell_number(csv, file, rows.front(), col);
        case RowSelector::max:
        case RowSelector::min:
          {
            double e = cell_number(csv, file, rows.front(), col);
            for (const unsigned int i : rows)
              {
                const double v = cell_number(csv, file, i, col);
                if (std::isnan(v))
                  return v;
                e =
                  r.kind == RowSelector::max ? std::max(e, v) : std::min(e, v);
              }
            return e;
          }
        default:
          break;
      }
    throw std::logic_error("unhandled row selector");
  }
} // namespace

int
main(int argc, char **argv)
{
  if (argc < 2 || argc > 3 || std::string(argv[1]) == "--help")
    {
      std::cerr
        << "usage: compare_results <reference file> [<output directory>]\n"
           "Compares named quantities of CSV files with the values of a reference file; the "
           "format is documented at the top of tests/tools/compare_results.cc.\n";
      return 2;
    }
  const std::string reference = argv[1];
  const std::string base = argc == 3 ? std::string(argv[2]) : std::string(".");

  std::vector<Comparison> comparisons;
  try
    {
      std::ifstream in(reference);
      if (!in)
        throw ReferenceError("cannot open the reference file " + reference);
      std::string  line;
      unsigned int n = 0;
      while (std::getline(in, line))
        {
          ++n;
          const std::string t = trim(line);
          if (t.empty() || t[0] == '#')
            continue;
          comparisons.push_back(
            parse_comparison(t, reference + ":" + std::to_string(n)));
        }
      if (comparisons.empty())
        throw ReferenceError(reference +
                             " has no comparison: it would check nothing");
    }
  catch (const ReferenceError &e)
    {
      std::cout << "compare_results: ERROR in the reference: " << e.what()
                << std::endl;
      return 2;
    }

  std::cout << "compare_results: " << comparisons.size() << " comparisons of "
            << reference << "\n"
            << "                 output in " << base << "\n";
  std::map<std::string, Csv>         files;
  std::map<std::string, std::string> file_errors;
  std::vector<std::string>           failed;
  for (const auto &c : comparisons)
    {
      const std::string path = base + "/" + c.file;
      std::string       line;
      bool              ok = false;
      try
        {
          if (file_errors.count(path))
            throw EvaluationError(file_errors[path]);
          if (!files.count(path))
            try
              {
                files[path] = read_csv(path);
              }
            catch (const EvaluationError &e)
              {
                file_errors[path] = e.what();
                throw;
              }
          const double got   = evaluate(c, files[path], c.file);
          const double error = std::abs(got - c.value);
          ok                 = error <= c.tolerance(); // false for NaN
          line = "expected " + format(c.value) + ", got " + format(got) +
                 ", error " + format(error, 3) +
                 (c.value != 0. ?
                    " (relative " + format(error / std::abs(c.value), 3) + ")" :
                    "") +
                 ", tolerance " + format(c.tolerance(), 3) + " (" +
                 c.tolerance_text() + ")";
        }
      catch (const EvaluationError &e)
        {
          line = std::string("cannot evaluate: ") + e.what();
        }
      std::cout << (ok ? "  ok    " : "  FAIL  ") << c.name << ": " << line
                << "\n";
      if (!ok)
        std::cout << "        (" << c.where << "; tolerance: " << c.why
                  << ")\n";
      if (!ok)
        failed.push_back(c.name);
    }
  if (failed.empty())
    {
      std::cout << "compare_results: all " << comparisons.size()
                << " comparisons passed" << std::endl;
      return 0;
    }
  std::cout << "compare_results: " << failed.size() << " of "
            << comparisons.size() << " comparisons FAILED:";
  for (const auto &f : failed)
    std::cout << "\n  " << f;
  std::cout << std::endl;
  return 1;
}
