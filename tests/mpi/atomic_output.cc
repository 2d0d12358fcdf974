// Output files are whole or absent (AtomicFile, OutputWriter): an
// interrupted run leaves no truncated file that a reader takes for whole.
//  - AtomicFile: until commit() the visible file keeps its old, complete
//    text; append mode adds to it; a file that cannot be written throws
//    naming it and leaves the old file; no '.tmp' remains.
//  - A run on 1 and 2 ranks writing every step (solution, history, results):
//    no '.partial_*' directory or '.tmp' file remains, every .pvtu that
//    solution.pvd lists exists with every piece it names, and every CSV row
//    has as many fields as its header.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/core/atomic_file.h>
#include <modules/solver/simulation.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

using namespace dealii;
using namespace evar;

namespace
{
  bool
  root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  std::string
  read(const std::string &path)
  {
    std::ifstream      in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::string
  block_case(const std::string &out)
  {
    return "set Bodies = block\nset Loads = top\nset Stages = press\nset Step observers = history, solution\n"
           "set Output interval = 1\nset Verbose = false\nset Output directory = " +
           out +
           "\n"
           "subsection Mesh\n set Type = block\n set Block size = 2, 2, 2\n set Block cells = 2, 2, 4\nend\n"
           "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 1\n end\nend\n"
           "subsection Load top\n set Boundary ids = 5\n set Value = 0\n set Unit = MPa\nend\n"
           "subsection Dirichlet boundary conditions\n set Fixed components = 4: xyz\nend\n"
           "subsection Stage press\n set End time = 1\n set Number of steps = 3\n"
           " set Load values = top: 0.1*xi\nend\n";
  }
} // namespace

TEST(AtomicOutput, AtomicFileIsWholeOrOld)
{
  if (!root())
    return;
  const std::string dir = "atomic_output_file";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string f = dir + "/table.csv";
  AtomicFile::write(f, "a,b\n1,2\n");
  {
    AtomicFile out(f, AtomicFile::append);
    out << "3,4\n";
    EXPECT_EQ(read(f), "a,b\n1,2\n"); // not yet committed: the old, whole file
    out.commit();
  }
  EXPECT_EQ(read(f), "a,b\n1,2\n3,4\n");
  AtomicFile(f, AtomicFile::append)
    << "5," << 6 << '\n'; // committed by the destructor
  EXPECT_EQ(read(f), "a,b\n1,2\n3,4\n5,6\n");
  {
    AtomicFile out(f);
    out << "x\n";
  }
  EXPECT_EQ(read(f), "x\n");
  // A file that cannot be written: the message names it.
  try
    {
      AtomicFile::write(dir + "/no_such_directory/t.csv", "1\n");
      FAIL() << "a write into a missing directory did not throw";
    }
  catch (const std::exception &e)
    {
      EXPECT_NE(std::string(e.what()).find("no_such_directory/t.csv.tmp"),
                std::string::npos)
        << e.what();
    }
  for (const auto &e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().extension(), ".csv") << e.path();
}

TEST(AtomicOutput, RunLeavesOnlyWholeFiles)
{
  const std::string out =
    "atomic_output_run." +
    std::to_string(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD));
  if (root())
    std::filesystem::remove_all(out);
  MPI_Barrier(MPI_COMM_WORLD);
  {
    Simulation sim(MPI_COMM_WORLD, block_case(out), true);
    sim.run();
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (!root())
    return;
  for (const auto &e : std::filesystem::recursive_directory_iterator(out))
    {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.rfind(".partial_", 0), std::string::npos) << e.path();
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    }
  // Every .pvtu listed in the .pvd, with every piece it names.
  const std::string pvd = read(out + "/solution.pvd");
  const std::regex  file_attribute("file=\"([^\"]+)\"");
  unsigned int      n_pvtu = 0;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), file_attribute);
       it != std::sregex_iterator();
       ++it)
    {
      const std::string pvtu = (*it)[1];
      ASSERT_TRUE(std::filesystem::exists(out + "/" + pvtu)) << pvtu;
      ++n_pvtu;
      const std::string record = read(out + "/" + pvtu);
      const std::regex  source("Source=\"([^\"]+)\"");
      unsigned int      n_pieces = 0;
      for (auto p = std::sregex_iterator(record.begin(), record.end(), source);
           p != std::sregex_iterator();
           ++p)
        {
          const std::string piece = out + "/" + std::string((*p)[1]);
          ASSERT_TRUE(std::filesystem::exists(piece)) << piece;
          EXPECT_NE(read(piece).find("</VTKFile>"), std::string::npos)
            << piece << " is not whole";
          ++n_pieces;
        }
      EXPECT_GE(n_pieces, 1u) << pvtu;
    }
  EXPECT_EQ(n_pvtu, 4u); // the initial state and 3 steps
  // history.csv: a header and 3 rows, each with the header's field count.
  std::ifstream in(out + "/history.csv");
  std::string   line;
  std::getline(in, line);
  const auto   fields = std::count(line.begin(), line.end(), ',');
  unsigned int rows   = 0;
  while (std::getline(in, line))
    {
      EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << line;
      ++rows;
    }
  EXPECT_EQ(rows, 3u);
}
