// The plugin registry (architecture issue): a stage type and a step observer
// added from files under tests/plugins/ (one registration line each) run from
// a parameter file; a duplicate name is refused naming it; every plugin's
// description appears in the printed parameters.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <modules/core/material_field_provider.h>
#include <modules/solver/simulation.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../plugins/plugin_log.h"

using namespace dealii;
using namespace evar;

namespace
{
  const std::string case_text =
    "set Bodies = block\nset Stages = pull, rest\nset Step observers = history, test top displacement\n"
    "set Output interval = 0\nset Verbose = false\nset Output directory = plugin_registry_out\n"
    "subsection Mesh\n set Type = block\n set Block cells = 2, 2, 2\nend\n"
    "subsection Body block\n subsection neo-Hooke\n  set c = 0.5\n  set beta = 1\n end\nend\n"
    "subsection Dirichlet boundary conditions\n set Fixed components = 0: x, 2: y, 4: z\nend\n"
    "subsection Linear solver\n set Type = direct\nend\n"
    "subsection Stage pull\n set Type = test stretch\n set Stretch = 0.2\n set Number of steps = 4\nend\n"
    "subsection Stage rest\n set Type = equilibrium\n set End time = 2\nend\n"
    "subsection Step observer test top displacement\n set File name = top.csv\nend\n";

  /** Whitespace collapsed, comment marks removed: text as it reads, not as it
   * is wrapped. */
  std::string
  collapse(const std::string &text)
  {
    std::string out;
    for (const char c : text)
      {
        if (c == '#')
          continue;
        const bool space = std::isspace(static_cast<unsigned char>(c));
        if (space && (out.empty() || out.back() == ' '))
          continue;
        out += space ? ' ' : c;
      }
    return out;
  }
  /** Rows (stage, xi, max u_z) of the 'test top displacement' observer's file; @p header gets its first line. */
  std::vector<std::tuple<std::string, double, double>>
  read_top_displacement(const std::string &file, std::string &header)
  {
    std::ifstream in(file);
    EXPECT_TRUE(in.good()) << "cannot open " << file;
    std::getline(in, header);
    std::vector<std::tuple<std::string, double, double>> rows;
    std::string                                          line;
    while (std::getline(in, line))
      {
        std::istringstream ls(line);
        std::string        stage, step, xi, uz;
        std::getline(ls, stage, ',');
        std::getline(ls, step, ',');
        std::getline(ls, xi, ',');
        std::getline(ls, uz, ',');
        rows.emplace_back(stage, std::stod(xi), std::stod(uz));
      }
    return rows;
  }
} // namespace

TEST(PluginRegistry, StageAndObserverFromTestsRunFromAParameterFile)
{
  test_plugins::log().clear();
  Simulation sim(MPI_COMM_SELF, case_text, true);
  sim.run();

  std::string header;
  const auto  rows =
    read_top_displacement("plugin_registry_out/top.csv", header);
  EXPECT_EQ(header, "stage,step,xi,max_uz");
  ASSERT_EQ(rows.size(), 5u);
  // The stage's parameter and its constraints act: u_z(top) = xi x 0.2 mm
  // exactly (prescribed), and its own pseudo-time runs 0.25 .. 1.
  for (unsigned int k = 0; k < 4; ++k)
    {
      EXPECT_EQ(std::get<0>(rows[k]), "pull");
      EXPECT_NEAR(std::get<1>(rows[k]), 0.25 * (k + 1), 1e-14);
      EXPECT_NEAR(std::get<2>(rows[k]), 0.2 * 0.25 * (k + 1), 1e-12);
    }
  // The next stage no longer holds the face: the block springs back.
  EXPECT_EQ(std::get<0>(rows[4]), "rest");
  EXPECT_LT(std::abs(std::get<2>(rows[4])), 1e-10);

  // Hooks in order: observer set-up, stage start, per step
  // before/after/observer, stage end.
  const std::vector<std::string> expected = {"observer initialize",
                                             "start pull",
                                             "before 0.250000",
                                             "after 0.250000",
                                             "observer step 1",
                                             "before 0.500000",
                                             "after 0.500000",
                                             "observer step 2",
                                             "before 0.750000",
                                             "after 0.750000",
                                             "observer step 3",
                                             "before 1.000000",
                                             "after 1.000000",
                                             "observer step 4",
                                             "end pull",
                                             "observer step 1"};
  EXPECT_EQ(test_plugins::log(), expected);
}

TEST(PluginRegistry, DuplicateNamesAreRefusedWithTheName)
{
  const auto message = [](const auto &registration) {
    try
      {
        registration();
      }
    catch (const std::exception &e)
      {
        return collapse(e.what());
      }
    return std::string("no exception");
  };
  const auto  none = [](ParameterHandler &) {};
  std::string m    = message(
    [&]() { StageList::register_plugin("equilibrium", "again", none, {}); });
  EXPECT_NE(m.find("'equilibrium'"), std::string::npos) << m;
  EXPECT_NE(m.find("stage"), std::string::npos) << m;
  m = message([&]() {
    StepObserverList::register_plugin("test top displacement",
                                      "again",
                                      none,
                                      {});
  });
  EXPECT_NE(m.find("'test top displacement'"), std::string::npos) << m;
  m = message(
    [&]() { CellKernelList::register_plugin("EAS", "again", none, {}); });
  EXPECT_NE(m.find("'EAS'"), std::string::npos) << m;
  m = message([&]() {
    MaterialLawList::register_plugin("neo-Hooke", "again", none, {});
  });
  EXPECT_NE(m.find("'neo-Hooke'"), std::string::npos) << m;
  m = message([&]() {
    CouplingList::register_plugin("mortar contact", "again", none, {});
  });
  EXPECT_NE(m.find("'mortar contact'"), std::string::npos) << m;
  m = message([&]() {
    MaterialFieldProviderList::register_plugin("csv", "again", none, {});
  });
  EXPECT_NE(m.find("'csv'"), std::string::npos) << m;
  // The registries are unchanged and still sorted.
  const auto names = StageList::names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(StageList::get("equilibrium").description.find("again"),
            std::string::npos);
}

TEST(PluginRegistry, PrintedParametersShowEveryDescription)
{
  ParameterHandler prm;
  Simulation::declare_parameters(prm, ParameterLists::examples());
  std::ostringstream out;
  prm.print_parameters(out, ParameterHandler::PRM);
  const std::string text  = collapse(out.str());
  unsigned int      n     = 0;
  const auto        check = [&](const auto &names, const auto &get) {
    for (const auto &name : names)
      {
        EXPECT_NE(text.find(collapse(get(name))), std::string::npos) << name;
        ++n;
      }
  };
  check(StageList::names(),
        [](const std::string &s) { return StageList::get(s).description; });
  check(StepObserverList::names(), [](const std::string &s) {
    return StepObserverList::get(s).description;
  });
  check(CouplingList::names(),
        [](const std::string &s) { return CouplingList::get(s).description; });
  check(CellKernelList::names(), [](const std::string &s) {
    return CellKernelList::get(s).description;
  });
  check(MaterialLawList::names(), [](const std::string &s) {
    return MaterialLawList::get(s).description;
  });
  check(MaterialFieldProviderList::names(), [](const std::string &s) {
    return MaterialFieldProviderList::get(s).description;
  });
  // equilibrium, prestress, the test stage, history, solution, the test
  // observer, two couplings, four kernels, seven laws, two providers.
  EXPECT_GE(n, 21u);
}

// The stage hooks for released constraints (reactions_needed, set_reactions,
// add_nodal_forces; the release ramp of DeploymentStage): the top face pulled
// to u_z = 0.002 mm (strain 2e-3), then its constraint dropped and its
// reaction applied as a dead force (1 - xi) R. If R is the force the
// constraint carried, the release starts in equilibrium and the top goes back
// linearly: u_z = (1 - xi) 0.002 mm up to the geometric nonlinearity (of the
// order of the strain), and to zero at xi = 1 (no force, no constraint).
TEST(PluginRegistry, ReleasedReactionsRampDownAsDeadForces)
{
  std::string text = case_text;
  text.replace(text.find("set Stretch = 0.2"), 17, "set Stretch = 0.002");
  text.replace(text.find("set Type = equilibrium"),
               22,
               "set Type = test release\n set Number of steps = 4");
  Simulation sim(MPI_COMM_SELF, text, true);
  sim.run();
  std::string header;
  std::vector<std::pair<double, double>>
    rest; // (xi, max u_z) of the release stage
  for (const auto &r :
       read_top_displacement("plugin_registry_out/top.csv", header))
    if (std::get<0>(r) == "rest")
      rest.emplace_back(std::get<1>(r), std::get<2>(r));
  ASSERT_EQ(rest.size(), 4u);
  for (const auto &r : rest)
    EXPECT_NEAR(r.second, (1. - r.first) * 0.002, 0.002 * 0.01)
      << "xi = " << r.first;
  EXPECT_NEAR(rest.back().second, 0., 1e-12);
  // The first release step started in equilibrium: its Newton iterations are
  // those of a load increment of a quarter of the force, not of a jump.
  const auto &h = sim.history();
  EXPECT_LE(h[h.size() - 4].newton_iterations, 4u);
}
