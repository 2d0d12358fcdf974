// The one point-CSV reader (modules/core/point_csv.h): separators, comments,
// the optional header, the column count and the error messages with file
// and line.
#include <gtest/gtest.h>
#include <modules/core/point_csv.h>

#include <cctype>
#include <cstdio>
#include <fstream>

using namespace dealii;
using namespace evar;

namespace
{
  std::string
  write_file(const std::string &name, const std::string &text)
  {
    std::ofstream out(name);
    out << text;
    return name;
  }

  /** The message of the exception @p f throws, white space collapsed (deal.II wraps lines). */
  template <typename F>
  std::string
  message_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        std::string m;
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            m += c;
          else if (!m.empty() && m.back() != ' ')
            m += ' ';
        return m;
      }
    return "no exception";
  }
} // namespace

TEST(PointCsv, SeparatorsCommentsAndHeader)
{
  const auto     path = write_file("point_csv_mixed.csv",
                               "# comment\n"
                                   "\n"
                                   "x; y; z; hu\n"
                                   "0, 0, 0, 10\n"
                                   "  # indented comment\n"
                                   "1;2;3;-4.5e1\n"
                                   "5 6\t7  8\n"
                                   "9 , 10 ;11,12\r\n");
  const PointCsv csv  = read_point_csv(path, 1, 1);
  ASSERT_EQ(csv.points.size(), 4u);
  // Values are parsed, never computed: exact.
  EXPECT_EQ(csv.points[1], Point<3>(1., 2., 3.));
  EXPECT_EQ(csv.values[1][0], -45.);
  EXPECT_EQ(csv.points[2], Point<3>(5., 6., 7.));
  EXPECT_EQ(csv.points[3], Point<3>(9., 10., 11.));
  EXPECT_EQ(csv.values[3][0], 12.);
  EXPECT_EQ(csv.line_numbers, (std::vector<unsigned int>{4, 6, 7, 8}));
  std::remove(path.c_str());
}

TEST(PointCsv, ErrorsNameFileAndLine)
{
  const auto expect_error = [](const std::string &content,
                               const unsigned int min_values,
                               const unsigned int max_values,
                               const std::string &needle) {
    const std::string path = write_file("point_csv_bad.csv", content);
    const std::string msg =
      message_of([&] { read_point_csv(path, min_values, max_values); });
    EXPECT_NE(msg.find(needle), std::string::npos)
      << "content: " << content << "\nmessage: " << msg;
    std::remove(path.c_str());
  };
  const std::string file = "CSV file 'point_csv_bad.csv', line ";
  expect_error("0,0,0\n1,0\n", 0, 0, file + "2: 2 columns");
  expect_error("0,0,0\n1,0,0,4\n",
               0,
               1,
               file + "2: 4 columns, but the first data line (line 1) has 3");
  expect_error("x,y,z\n0,0,inf\n", 0, 0, file + "2: 'inf' is not a number");
  expect_error("0,0,0\n0,NaN,0\n", 0, 0, file + "2: 'NaN' is not a number");
  expect_error("x,y,z\nx,y,z\n",
               0,
               0,
               file + "2: 'x' is not a number"); // one header only
  expect_error("x,1,z\n",
               0,
               0,
               file + "1: 'x' is not a number"); // numbers: not a header
  expect_error("0,,0\n", 0, 0, file + "1: empty field");
  expect_error("0;0;0;\n", 0, 0, file + "1: trailing semicolon");
  expect_error("x,y,z\n# only a header\n", 0, 0, "holds no data lines");
  EXPECT_NE(message_of([] {
              read_point_csv("point_csv_no_such_file.csv", 0, 0);
            }).find("Cannot open the CSV file 'point_csv_no_such_file.csv'"),
            std::string::npos);
}
