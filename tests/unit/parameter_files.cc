// Parameter files (modules/core/parameter_tools.h): an 'include' with a
// relative path resolves against the including file's directory, whatever
// the current directory; later entries win over included ones; deal.II's
// messages keep the file's own line numbers.
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <modules/core/parameter_tools.h>

#include <filesystem>
#include <fstream>

using namespace dealii;
using namespace evar;

namespace
{
  /** A fresh directory <tmp>/evar_parameter_files/<name> with a sub-folder
   * 'cases' holding @p files (name, text). */
  std::filesystem::path
  make_cases(const std::string                                      &name,
             const std::vector<std::pair<std::string, std::string>> &files)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     "evar_parameter_files" / name / "cases";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    for (const auto &f : files)
      std::ofstream(dir / f.first) << f.second;
    return dir;
  }

  void
  declare(ParameterHandler &prm)
  {
    prm.declare_entry("A", "0", Patterns::Integer());
    prm.declare_entry("B", "0", Patterns::Integer());
  }
} // namespace

TEST(ParameterFiles, RelativeIncludeIsFoundBesideTheIncludingFile)
{
  const auto dir =
    make_cases("relative",
               {{"base.prm", "set A = 1\nset B = 1\n"},
                {"case.prm", "# a case\ninclude base.prm\nset B = 2\n"}});
  // The current directory (build/tests) holds no base.prm.
  ASSERT_FALSE(std::filesystem::exists("base.prm"));
  ParameterHandler prm;
  declare(prm);
  parse_parameter_file(prm, (dir / "case.prm").string());
  EXPECT_EQ(prm.get_integer("A"), 1);
  EXPECT_EQ(prm.get_integer("B"), 2); // the later entry wins

  // The text keeps every line where it was.
  const std::string text = read_parameter_file((dir / "case.prm").string());
  EXPECT_EQ(text,
            "# a case\ninclude " + (dir / "base.prm").string() +
              "\nset B = 2\n");
}

TEST(ParameterFiles, AbsoluteIncludeAndMessagesWithTheFilesLineNumbers)
{
  const auto       base = make_cases("absolute", {{"base.prm", "set A = 4\n"}});
  const auto       dir  = make_cases("absolute_case",
                              {{"case.prm",
                                       "include " + (base / "base.prm").string() +
                                         "\n\nset C = 1\n"}});
  ParameterHandler prm;
  declare(prm);
  try
    {
      parse_parameter_file(prm, (dir / "case.prm").string());
      FAIL() << "an undeclared entry must stop";
    }
  catch (const std::exception &e)
    {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("case.prm"), std::string::npos) << msg;
      EXPECT_NE(msg.find("<3>"), std::string::npos) << msg; // line 3
    }
  ParameterHandler ok;
  declare(ok);
  std::ofstream(dir / "case.prm")
    << "include " + (base / "base.prm").string() + "\n";
  parse_parameter_file(ok, (dir / "case.prm").string());
  EXPECT_EQ(ok.get_integer("A"), 4);
}
