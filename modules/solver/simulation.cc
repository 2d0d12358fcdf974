#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <modules/core/cell_kernel.h>
#include <modules/core/coupling.h>
#include <modules/core/fatal_error.h>
#include <modules/core/material_field_provider.h>
#include <modules/core/parameter_tools.h>
#include <modules/solver/check_mode.h>
#include <modules/solver/simulation.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace evar
{
  namespace
  {
    /** Throws at the first control character (other than tab and CR) of a
     * parameter file or text. */
    void
    check_characters(std::istream &in, const std::string &what)
    {
      std::string  line;
      unsigned int line_no = 0;
      while (std::getline(in, line))
        {
          ++line_no;
          for (const unsigned char c : line)
            AssertThrow(
              (c >= 0x20 && c != 0x7f) || c == '\t' || c == '\r',
              ExcMessage(
                what + ", line " + std::to_string(line_no) +
                ": control character " +
                std::to_string(static_cast<unsigned int>(c)) +
                " (a binary or damaged file?): parameter files are text."));
        }
    }

    void
    parse_text_or_file(ParameterHandler  &prm,
                       const std::string &source,
                       const bool         is_text,
                       const bool         skip_undefined)
    {
      if (is_text)
        {
          std::istringstream in(source);
          check_characters(in, "Parameter text");
        }
      else
        {
          std::ifstream in(source);
          check_characters(in, "Parameter file '" + source + "'");
        }
      if (!is_text)
        {
          if (skip_undefined)
            {
              std::ifstream in(source);
              AssertThrow(
                in.good(),
                ExcMessage(
                  "Cannot open the parameter file '" + source +
                  "': check the path (relative to the current directory)."));
              parse_input_file(prm, source, true);
            }
          else
            parse_parameter_file(prm, source);
        }
      else
        {
          try
            {
              prm.parse_input_from_string(source, "", skip_undefined);
            }
          catch (const ExceptionBase &e)
            {
              std::ostringstream msg;
              e.print_info(msg);
              AssertThrow(false,
                          ExcMessage("Invalid parameters:\n" + msg.str()));
            }
        }
    }

    void
    check_unique(const std::vector<std::string> &names,
                 const std::string              &entry)
    {
      std::set<std::string> seen;
      for (const auto &n : names)
        AssertThrow(seen.insert(n).second,
                    ExcMessage("'" + entry + "' names '" + n +
                               "' twice: names must be unique."));
    }
  } // namespace

  namespace
  {
    bool starts_observers = true;
  }

  void
  set_setup_starts_observers(const bool start)
  {
    starts_observers = start;
  }

  bool
  setup_starts_observers()
  {
    return starts_observers;
  }

  void
  ParameterLists::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Bodies",
      "body",
      Patterns::List(Patterns::Anything()),
      "Names of the bodies; each has a subsection 'Body <name>'.");
    prm.declare_entry(
      "Loads",
      "",
      Patterns::List(Patterns::Anything()),
      "Names of the boundary loads; each has a subsection 'Load <name>'.");
    prm.declare_entry(
      "Stages",
      "load",
      Patterns::List(Patterns::Anything()),
      "Names of the stages, run in this order; each has a subsection 'Stage <name>'.");
    prm.declare_entry(
      "Couplings",
      "",
      Patterns::List(Patterns::Anything()),
      "Names of the couplings between bodies (mortar tying, contact); each has a "
      "subsection 'Coupling <name>'.");
    prm.declare_entry(
      "Step observers",
      "history, solution",
      Patterns::List(Patterns::Anything()),
      StepObserverList::documentation(
        "What each converged step writes, in this order; each observer reads "
        "subsection 'Step observer <name>'. Registered:"));
  }

  ParameterLists
  ParameterLists::read(const std::string &source, const bool is_text)
  {
    ParameterLists l;
    {
      ParameterHandler first;
      declare_parameters(first);
      parse_text_or_file(first, source, is_text, true);
      l.bodies    = get_names(first, "Bodies");
      l.loads     = get_names(first, "Loads");
      l.stages    = get_names(first, "Stages");
      l.couplings = get_names(first, "Couplings");
      l.observers = get_names(first, "Step observers");
    }
    AssertThrow(!l.stages.empty(),
                ExcMessage(
                  "'Stages' is empty: name at least one stage (each has a "
                  "subsection 'Stage <name>'); nothing would be solved."));
    check_unique(l.bodies, "Bodies");
    check_unique(l.loads, "Loads");
    check_unique(l.stages, "Stages");
    check_unique(l.couplings, "Couplings");
    check_unique(l.observers, "Step observers");
    // The types decide which parameters each stage and coupling declares.
    ParameterHandler second;
    for (const auto &name : l.stages)
      {
        second.enter_subsection("Stage " + name);
        second.declare_entry("Type", "equilibrium", Patterns::Anything());
        second.leave_subsection();
      }
    for (const auto &name : l.couplings)
      {
        second.enter_subsection("Coupling " + name);
        second.declare_entry("Type", "", Patterns::Anything());
        second.leave_subsection();
      }
    parse_text_or_file(second, source, is_text, true);
    for (const auto &name : l.stages)
      {
        second.enter_subsection("Stage " + name);
        l.stage_types[name] = second.get("Type");
        second.leave_subsection();
        AssertThrow(StageList::has(l.stage_types[name]),
                    ExcMessage("Stage " + name + "/Type: unknown stage type '" +
                               l.stage_types[name] + "'. Registered: " +
                               StageList::documentation("")));
      }
    for (const auto &name : l.couplings)
      {
        second.enter_subsection("Coupling " + name);
        l.coupling_types[name] = second.get("Type");
        second.leave_subsection();
        AssertThrow(CouplingList::has(l.coupling_types[name]),
                    ExcMessage(
                      "Coupling " + name + "/Type: unknown coupling type '" +
                      l.coupling_types[name] +
                      "'. Registered: " + CouplingList::documentation("")));
      }
    return l;
  }

  ParameterLists
  ParameterLists::examples()
  {
    ParameterLists l;
    l.bodies = {"body"};
    l.loads  = {"pressure"};
    for (const auto &type : StageList::names())
      {
        l.stages.push_back(type);
        l.stage_types[type] = type;
      }
    for (const auto &type : CouplingList::names())
      {
        l.couplings.push_back(type);
        l.coupling_types[type] = type;
      }
    l.observers = StepObserverList::names();
    return l;
  }

  void
  OutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Output directory",
      "output",
      Patterns::Anything(),
      "Directory of solution.pvd, the .pvtu/.vtu files and history.csv "
      "(relative to the current directory); created if missing.");
    prm.declare_entry(
      "Output interval",
      "1",
      Patterns::Integer(0),
      "Write fields every this many converged steps (0: never; the last step of "
      "each stage is always written unless 0). Range: >= 0.");
    prm.declare_entry("Verbose",
                      "true",
                      Patterns::Bool(),
                      "Print a line per Newton iteration (rank 0).");
  }

  void
  OutputParameters::parse_parameters(ParameterHandler &prm)
  {
    directory = prm.get("Output directory");
    interval  = prm.get_integer("Output interval");
    verbose   = prm.get_bool("Verbose");
  }

  void
  StageSettings::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "End time",
      "1.0",
      Patterns::Double(),
      "Pseudo-time at the end of the stage; the stage starts where the one "
      "before ended (the first at 0). Loads are functions of this time.");
    prm.declare_entry(
      "Number of steps",
      "1",
      Patterns::Integer(1, 100000),
      "Equal pseudo-time steps of the stage (before cutbacks), or with a 'Step "
      "growth limit' above 1 the size of its first step. Range: 1..100000.");
    prm.declare_entry(
      "Step growth limit",
      "1",
      Patterns::Double(1., 1000.),
      "Adaptive steps: the largest step of the stage as a multiple of the nominal "
      "one, (End time - start) / 'Number of steps'. After two consecutive steps "
      "that converged without a cutback in at most 'Step growth iterations' Newton "
      "iterations the next one is 1.5 times larger, up to this limit (Abaqus' "
      "default increment control); a failed step is halved as always, and a step "
      "below the nominal one doubles back towards it after each converged step. "
      "With a limit above 1 the last step also takes up a rest of the stage of at "
      "most a quarter of the step. 1: every step is the nominal one (or a cutback of "
      "it). For a smooth path such as the continuation of the oversizing "
      "(doc/method.md 1.5, Cutback and adaptive steps). Dimensionless. Range: 1..1000.");
    prm.declare_entry("Step growth iterations",
                      "4",
                      Patterns::Integer(1, 1000),
                      "See 'Step growth limit'. Range: 1..1000.");
    prm.declare_entry(
      "Maximum Newton iterations",
      "0",
      Patterns::Integer(0, 1000),
      "The stage's own 'Nonlinear solver/Maximum iterations'; 0: that one. With "
      "adaptive steps a small value (10) gives up on a step that is too large "
      "early, before it has cost many factorisations. Range: 0..1000.");
    prm.declare_entry(
      "Active couplings",
      "all",
      Patterns::Anything(),
      "Names of the couplings that act in this stage ('all': every coupling; "
      "'none': no coupling). An inactive coupling adds nothing; one that is "
      "switched on starts from the state of that moment.");
    prm.declare_entry(
      "Load values",
      "",
      Patterns::Anything(),
      "'load name: expression' pairs separated by ';': the load's magnitude in this "
      "stage as a function of the stage's pseudo-time xi in [0, 1] and of t, in the "
      "load's Unit. The value at the stage end holds in the following stages until "
      "another stage sets the load; a load no stage has set follows its own 'Value'.");
    prm.declare_entry(
      "Held bodies",
      "",
      Patterns::List(Patterns::Anything()),
      "Bodies whose every displacement dof keeps, through the stage, the value it "
      "has at the stage start (e.g. the stent-graft during vessel prestressing).");
    prm.declare_entry(
      "Residual growth limit",
      "0",
      Patterns::Double(0.),
      "The stage's own 'Nonlinear solver/Residual growth limit' (the step-length "
      "control of Newton); 0: that one. A thin free body (the graft in predeformation) "
      "needs a tight one (2); contact stages converge faster with a loose one. "
      "Dimensionless. Range: 0 or >= 1.");
    prm.declare_entry(
      "Linear solver",
      "default",
      Patterns::Selection("default|AMG-GMRES|direct"),
      "The linear solver of this stage's Newton iterations: 'default' = 'Linear "
      "solver/Type', or 'AMG-GMRES' or 'direct' with the settings of subsection "
      "'Linear solver'. E.g. AMG for prestressing the vessel alone and MUMPS for "
      "the stages with the stent-graft, whose 40 GPa wires tied to a 50 MPa graft "
      "defeat the AMG (doc/method.md 1.5).");
    prm.declare_entry(
      "Tangent check",
      "false",
      Patterns::Bool(),
      "'Nonlinear solver/Tangent check' in this stage only (with 'Verbose').");
    prm.declare_entry(
      "Predictor",
      "default",
      Patterns::Selection("default|constant|linear"),
      "'Nonlinear solver/Predictor' in this stage: 'default' = that one.");
    prm.declare_entry(
      "Stabilisation factor",
      "0",
      Patterns::Double(0.),
      "Automatic stabilisation of the stage's steps (a viscous regularisation in "
      "pseudo-time, as Abaqus' automatic stabilization): every free dof of the "
      "'Stabilised bodies' carries the force (c / dxi) M_L (u - u_0), c this factor, M_L the "
      "lumped volume of its node, dxi the step's increment of the stage's xi, u_0 the "
      "displacement at the step start (a cutback halves dxi and so doubles the damping). It "
      "lets a step pass an instability (the released graft membrane wrinkling in "
      "deployment), at the price of a force that is not in equilibrium: its norm and work "
      "are in results.csv (stabilisation_force, stabilisation_work) and "
      "should stay small against the force level f_e. Choose c against the stiffness per "
      "volume of the stabilised body, E / R^2 for a tube of radius R (doc/method.md 4.5). "
      "0: off. Units: MPa/mm with 'Stabilisation scaling' = volume, none with "
      "stiffness. Range: >= 0.");
    prm.declare_entry(
      "Stabilisation scaling",
      "volume",
      Patterns::Selection("volume|stiffness"),
      "What the damping of the 'Stabilisation factor' c scales with. 'volume': "
      "(c / dxi) M_L, M_L the lumped volume of the dof's node (c in MPa/mm). "
      "'stiffness': (c / dxi) |K_ii|, K_ii the diagonal of the tangent at the step "
      "start (c dimensionless, e.g. 0.01): every stabilised dof is damped in "
      "proportion to its own stiffness, so a stiff thin body (a 40 GPa stent wire, "
      "whose nodes have a lumped volume of about 0.05 mm^3) is held as much as a "
      "soft thick one, and the damping does not depend on the units or the mesh "
      "size (pseudo-transient continuation with a diagonal scaling). The EVAR "
      "demo deploys with 'stiffness' and c = 0.01 (README).");
    prm.declare_entry(
      "Stabilised bodies",
      "",
      Patterns::List(Patterns::Anything()),
      "The bodies the 'Stabilisation factor' acts on; empty: every body.");
    prm.declare_entry(
      "Stabilisation relaxation steps",
      "0",
      Patterns::Integer(0, 1000),
      "With a 'Stabilisation factor': at the stage end, hold the loads and constraints and "
      "take up to this many more stabilised steps ('<stage> relaxation' in the output), "
      "each with half the damping of the one before (the first: half that of a nominal "
      "step), while |f_s| is above 'Stabilisation relaxation tolerance' times the largest "
      "|f_s| of the stage: the damped motion creeps towards the equilibrium that the "
      "closing step without stabilisation then finds. Range: 0..1000.");
    prm.declare_entry(
      "Stabilisation relaxation tolerance",
      "0.01",
      Patterns::Double(0., 1.),
      "See 'Stabilisation relaxation steps'. Dimensionless. Range: [0, 1].");
  }

  void
  StageSettings::parse_parameters(ParameterHandler  &prm,
                                  const std::string &stage_name)
  {
    name                        = stage_name;
    type                        = prm.get("Type");
    end_time                    = prm.get_double("End time");
    n_steps                     = prm.get_integer("Number of steps");
    const std::string couplings = Utilities::trim(prm.get("Active couplings"));
    active_couplings.reset();
    if (couplings == "none")
      active_couplings = std::set<std::string>();
    else if (couplings != "all")
      {
        const auto l     = Utilities::split_string_list(couplings);
        active_couplings = std::set<std::string>(l.begin(), l.end());
      }
    load_values.clear();
    for (const auto &pair :
         Utilities::split_string_list(prm.get("Load values"), ';'))
      {
        const auto colon = pair.find(':');
        AssertThrow(colon != std::string::npos,
                    ExcMessage(
                      "Stage " + stage_name +
                      "/Load values: expected 'load name: expression', got '" +
                      pair + "'."));
        const std::string load = Utilities::trim(pair.substr(0, colon));
        AssertThrow(load_values.count(load) == 0,
                    ExcMessage("Stage " + stage_name + "/Load values: load '" +
                               load + "' is set twice."));
        load_values[load] = Utilities::trim(pair.substr(colon + 1));
      }
    held_bodies           = get_names(prm, "Held bodies");
    stabilisation_factor  = prm.get_double("Stabilisation factor");
    stabilised_bodies     = get_names(prm, "Stabilised bodies");
    stabilisation_scaling = prm.get("Stabilisation scaling");
    stabilisation_relaxation_steps =
      prm.get_integer("Stabilisation relaxation steps");
    stabilisation_relaxation_tolerance =
      prm.get_double("Stabilisation relaxation tolerance");
    tangent_check          = prm.get_bool("Tangent check");
    predictor              = prm.get("Predictor");
    linear_solver          = prm.get("Linear solver");
    residual_growth_limit  = prm.get_double("Residual growth limit");
    max_newton_iterations  = prm.get_integer("Maximum Newton iterations");
    step_growth_limit      = prm.get_double("Step growth limit");
    step_growth_iterations = prm.get_integer("Step growth iterations");
    AssertThrow(residual_growth_limit == 0. || residual_growth_limit >= 1.,
                ExcMessage("Stage " + stage_name +
                           "/Residual growth limit: 0 or at least 1, got " +
                           prm.get("Residual growth limit") + "."));
  }

  Simulation::Simulation(const MPI_Comm     comm,
                         const std::string &source,
                         const bool         is_text)
    : mpi_communicator(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , timer(comm, pcout, TimerOutput::never, TimerOutput::wall_times)
  {
    lists = ParameterLists::read(source, is_text);
    AssertThrow(!lists.bodies.empty(),
                ExcMessage("'Bodies' is empty: name at least one body."));
    declare_parameters(prm, lists);
    parse_text_or_file(prm, source, is_text, false);

    output.parse_parameters(prm);
    checkpoint_parameters.parse_parameters(prm, output.directory);
    // Input files named in the case are relative to its directory.
    mesh.parse_parameters(
      prm,
      is_text ? std::string() :
                std::filesystem::path(source).parent_path().string());
    dirichlet.parse_parameters(prm);
    linear_solver.parse_parameters(prm);
    newton_parameters.parse_parameters(prm);

    for (const auto &name : lists.loads)
      {
        prm.enter_subsection("Load " + name);
        loads.emplace_back();
        loads.back().parse_parameters(prm, name);
        prm.leave_subsection();
      }

    for (const auto &name : lists.bodies)
      {
        prm.enter_subsection("Body " + name);
        const types::material_id id = prm.get_integer("Material id");
        prm.leave_subsection();
        for (const auto &[other, other_id] : body_ids)
          AssertThrow(other_id != id,
                      ExcMessage("Body " + name +
                                 "/Material id = " + std::to_string(id) +
                                 " is also the material id of Body " + other +
                                 ": each body needs its own id."));
        body_ids[name] = id;
      }

    stage_load_functions.resize(loads.size());
    double previous_end = 0.;
    for (const auto &name : lists.stages)
      {
        prm.enter_subsection("Stage " + name);
        StageSettings settings;
        settings.parse_parameters(prm, name);
        auto stage = StageList::create(settings.type);
        stage->set_settings(settings);
        stage->parse_parameters(prm);
        prm.leave_subsection();
        AssertThrow(
          settings.end_time > previous_end,
          ExcMessage(
            "Stage " + name + "/End time (" +
            std::to_string(settings.end_time) +
            ") must be larger than the end time of the stage before (" +
            std::to_string(previous_end) + "): pseudo-time runs forward."));
        if (settings.active_couplings)
          for (const auto &c : *settings.active_couplings)
            AssertThrow(std::find(lists.couplings.begin(),
                                  lists.couplings.end(),
                                  c) != lists.couplings.end(),
                        ExcMessage("Stage " + name + "/Active couplings: '" +
                                   c + "' is not one of the 'Couplings'."));
        for (const auto &b : settings.held_bodies)
          AssertThrow(body_ids.count(b),
                      ExcMessage("Stage " + name + "/Held bodies: '" + b +
                                 "' is not one of the 'Bodies'."));
        for (const auto &b : settings.stabilised_bodies)
          AssertThrow(body_ids.count(b),
                      ExcMessage("Stage " + name + "/Stabilised bodies: '" + b +
                                 "' is not one of the 'Bodies'."));
        for (const auto &lv : settings.load_values)
          {
            const auto it =
              std::find(lists.loads.begin(), lists.loads.end(), lv.first);
            AssertThrow(it != lists.loads.end(),
                        ExcMessage("Stage " + name + "/Load values: '" +
                                   lv.first + "' is not one of the 'Loads'."));
            auto f = std::make_shared<FunctionParser<2>>(1);
            try
              {
                f->initialize("xi,t", lv.second, {});
              }
            catch (...)
              {
                AssertThrow(false,
                            ExcMessage("Stage " + name +
                                       "/Load values: the expression '" +
                                       lv.second + "' of load '" + lv.first +
                                       "' does not parse (variables: xi, t)."));
              }
            stage_load_functions[it - lists.loads.begin()][stage_list.size()] =
              f;
          }
        previous_end = settings.end_time;
        stage_list.push_back(std::move(stage));
      }
    std::vector<const Stage *> before;
    for (const auto &s : stage_list)
      {
        s->check_prerequisites(before);
        before.push_back(s.get());
      }

    for (const auto &name : lists.observers)
      {
        auto observer = StepObserverList::create(name);
        prm.enter_subsection("Step observer " + name);
        observer->parse_parameters(prm);
        prm.leave_subsection();
        observers.push_back(std::move(observer));
      }
    held_load_values.resize(loads.size());
    current_load_values.assign(loads.size(), 0.);
  }

  Simulation::~Simulation() = default;

  void
  Simulation::declare_parameters(ParameterHandler     &prm,
                                 const ParameterLists &lists)
  {
    ParameterLists::declare_parameters(prm);
    OutputParameters::declare_parameters(prm);
    CheckpointParameters::declare_parameters(prm);
    prm.declare_entry(
      "Finite element degree",
      "1",
      Patterns::Integer(1, 3),
      "Polynomial degree of the FE_Q displacement. Range: 1..3.");
    MeshGenerator::declare_parameters(prm);
    DirichletConditions::declare_parameters(prm);
    LinearSolver::declare_parameters(prm);
    NewtonParameters::declare_parameters(prm);

    for (const auto &name : lists.couplings)
      {
        prm.enter_subsection("Coupling " + name);
        prm.declare_entry("Type",
                          lists.coupling_types.at(name),
                          Patterns::Selection(CouplingList::pattern()),
                          CouplingList::documentation(
                            "The kind of coupling. Registered:"));
        CouplingList::declare_parameters(lists.coupling_types.at(name), prm);
        prm.leave_subsection();
      }
    for (const auto &b : lists.bodies)
      {
        prm.enter_subsection("Body " + b);
        prm.declare_entry(
          "Material id",
          "0",
          Patterns::Integer(0, 254),
          "Material id of the body's cells in the mesh. Range: 0..254.");
        prm.declare_entry(
          "Material law",
          "neo-Hooke",
          Patterns::Selection(MaterialLawList::pattern()),
          MaterialLawList::documentation(
            "Constitutive law of the body (its parameters: subsection of the same name). "
            "Registered:"));
        prm.declare_entry(
          "Element technology",
          "displacement",
          Patterns::Selection(CellKernelList::pattern()),
          CellKernelList::documentation(
            "Element kernel of the body's cells (its parameters: subsection of the same "
            "name). Registered:"));
        prm.declare_entry(
          "Field providers",
          "",
          Patterns::List(Patterns::Anything()),
          MaterialFieldProviderList::documentation(
            "Material field providers applied in this order at set-up (fibres, diameter, "
            "blend weight, ILT depth, Hounsfield; METHOD section 3); each reads subsection "
            "'Field provider <name>'. Registered:"));
        MaterialFieldProviderFactory::declare_parameters(prm);
        MaterialLawFactory<3>::declare_parameters(prm);
        CellKernelFactory<3>::declare_parameters(prm);
        prm.leave_subsection();
      }
    for (const auto &l : lists.loads)
      {
        prm.enter_subsection("Load " + l);
        BoundaryLoad::declare_parameters(prm);
        prm.leave_subsection();
      }
    for (const auto &s : lists.stages)
      {
        prm.enter_subsection("Stage " + s);
        prm.declare_entry("Type",
                          lists.stage_types.at(s),
                          Patterns::Selection(StageList::pattern()),
                          StageList::documentation(
                            "The kind of stage. Registered:"));
        StageSettings::declare_parameters(prm);
        StageList::declare_parameters(lists.stage_types.at(s), prm);
        prm.leave_subsection();
      }
    for (const auto &name : StepObserverList::names())
      {
        prm.enter_subsection("Step observer " + name);
        StepObserverList::declare_parameters(name, prm);
        prm.leave_subsection();
      }
  }

  void
  Simulation::setup()
  {
    if (is_set_up)
      return;
    TimerOutput::Scope t(timer, "setup");
    const unsigned int degree = prm.get_integer("Finite element degree");
    solid = std::make_unique<SolidSystem<3>>(mpi_communicator, degree);
    solid->print_failures = output.verbose;
    {
      // The whole mesh on every rank, then each rank keeps its piece of
      // every body (SolidSystem::create_triangulation()).
      Triangulation<3> serial;
      if (mesh_builder)
        mesh_builder(serial);
      else
        mesh.create(serial);
      solid->create_triangulation(serial);
    }
    check_mesh_against_parameters();
    for (const auto &name : lists.bodies)
      {
        prm.enter_subsection("Body " + name);
        Body<3> b;
        b.name        = name;
        b.id          = prm.get_integer("Material id");
        b.law_name    = prm.get("Material law");
        b.kernel_name = prm.get("Element technology");
        b.law         = MaterialLawFactory<3>::create(b.law_name, prm);
        b.law_ad      = MaterialLawFactory<3>::create_ad(b.law_name, prm);
        b.kernel      = CellKernelFactory<3>::create(b.kernel_name, prm);
        prm.leave_subsection();
        solid->add_body(std::move(b));
      }
    // A coupling that the first stage does not use is set up when a stage
    // switches it on, with the state of that moment.
    for (const auto &name : lists.couplings)
      {
        prm.enter_subsection("Coupling " + name);
        auto coupling = CouplingList::create(lists.coupling_types.at(name));
        coupling->parse_parameters(prm);
        prm.leave_subsection();
        coupling->name    = name;
        const auto &first = stage_list.empty() ?
                              std::nullopt :
                              stage_list.front()->settings().active_couplings;
        coupling->active  = !first || first->count(name) > 0;
        solid->couplings.push_back(std::move(coupling));
      }
    solid->setup();
    for (const auto &name : lists.bodies)
      {
        prm.enter_subsection("Body " + name);
        const auto providers = get_names(prm, "Field providers");
        if (!providers.empty())
          {
            const auto provider = MaterialFieldProviderFactory::create(
              providers, prm, [this](MaterialFieldProvider<3> &p) {
                if (auto *access = dynamic_cast<SimulatorAccess *>(&p))
                  access->initialize_simulator(*this);
              });
            solid->set_material_fields(prm.get_integer("Material id"),
                                       [&](const Point<3>         &X,
                                           MaterialPointFields<3> &f) {
                                         provider->fill(X, f);
                                       });
          }
        prm.leave_subsection();
      }
    // Rank 0 creates the directory; every rank learns whether it could.
    std::string directory_error;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      try
        {
          std::filesystem::create_directories(output.directory);
        }
      catch (const std::exception &e)
        {
          directory_error = e.what();
        }
    directory_error =
      Utilities::MPI::broadcast(mpi_communicator, directory_error, 0);
    AssertThrow(directory_error.empty(),
                ExcMessage("Output directory '" + output.directory +
                           "': cannot be created (" + directory_error + ")."));
    pcout << "evar: " << solid->triangulation.n_global_active_cells()
          << " cells, " << solid->dof_handler.n_dofs() << " dofs, "
          << Utilities::MPI::n_mpi_processes(mpi_communicator) << " MPI ranks"
          << std::endl;
    for (auto &s : stage_list)
      s->initialize_simulator(*this);
    for (auto &o : observers)
      {
        o->initialize_simulator(*this);
        if (setup_starts_observers())
          o->initialize();
      }
    {
      std::vector<std::string> parts = {"assembly"};
      for (const auto &b : body_ids)
        parts.push_back("cells " + b.first);
      for (const auto &c : solid->couplings)
        {
          parts.push_back("coupling " + c->name + " prepare");
          parts.push_back("coupling " + c->name);
        }
      for (const std::string p : {"pattern",
                                  "linear setup",
                                  "linear solve",
                                  "output",
                                  "pattern rebuilds",
                                  "direct analyses",
                                  "direct factorisations",
                                  "direct reused factors"})
        parts.push_back(p);
      step_timing =
        std::make_unique<StepTiming>(mpi_communicator,
                                     output.directory + "/timing.csv",
                                     parts,
                                     !setup_starts_observers());
      // The set-up (mesh, fields, sparsity, observers) as a row of its own;
      // after a restart its time goes into the first step's row.
      if (setup_starts_observers())
        {
          StepRecord r;
          r.stage = "setup";
          step_timing->write_row("setup", r, timing_counters());
        }
      else
        step_timing->mark(timing_counters());
    }
    is_set_up = true;
  }

  StepTiming::Counters
  Simulation::timing_counters() const
  {
    StepTiming::Counters c;
    c.wall              = wall_time_offset + wall_timer.wall_time();
    const auto &a       = solid->assembly_times;
    c.parts["assembly"] = a.total;
    for (const auto &b : body_ids)
      {
        const auto it               = a.cells.find(b.second);
        c.parts["cells " + b.first] = it == a.cells.end() ? 0. : it->second;
      }
    for (const auto &t : a.couplings)
      c.parts["coupling " + t.first] = t.second;
    c.parts["pattern"]      = a.pattern;
    c.parts["linear setup"] = linear_solver.totals.setup_seconds;
    c.parts["linear solve"] = linear_solver.totals.solve_seconds;
    c.parts["output"]       = output_seconds;
    // Counts, not seconds: differenced per row like the times.
    c.parts["pattern rebuilds"]      = a.pattern_rebuilds;
    c.parts["direct analyses"]       = linear_solver.analyses;
    c.parts["direct factorisations"] = linear_solver.factorizations;
    c.parts["direct reused factors"] = linear_solver.reused_factor_solves;
    return c;
  }

  void
  Simulation::check_mesh_against_parameters() const
  {
    // Material and boundary ids of the whole mesh (every rank sees its own
    // cells).
    std::vector<unsigned int> cells(256, 0), faces(256, 0);
    for (const auto &cell : solid->triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          if (cell->material_id() < 256)
            ++cells[cell->material_id()];
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() < 256)
              ++faces[cell->face(f)->boundary_id()];
        }
    Utilities::MPI::sum(cells, mpi_communicator, cells);
    Utilities::MPI::sum(faces, mpi_communicator, faces);
    const auto present = [](const std::vector<unsigned int> &count) {
      std::string list;
      for (unsigned int i = 0; i < count.size(); ++i)
        if (count[i] > 0)
          list += (list.empty() ? "" : ", ") + std::to_string(i);
      return list.empty() ? std::string("none") : list;
    };
    for (const auto &[name, id] : body_ids)
      AssertThrow(
        cells[id] > 0,
        ExcMessage("Body " + name + "/Material id = " + std::to_string(id) +
                   ": no cell of the mesh has this material id (the mesh has " +
                   present(cells) + ")."));
    // Stages of the EVAR model relabel faces (e.g. the covered lumen): ids
    // may appear later there; any other mesh of subsection Mesh keeps its
    // ids. A mesh_builder (a test hook) builds what the parameters do not
    // describe.
    if (mesh.model_geometry() != nullptr || mesh_builder)
      return;
    const auto check_surface = [&](const types::boundary_id id,
                                   const std::string       &parameter) {
      AssertThrow(id < 256 && faces[id] > 0,
                  ExcMessage(parameter +
                             ": no boundary face of the mesh has id " +
                             std::to_string(id) +
                             " (the mesh has boundary ids " + present(faces) +
                             "): the load or "
                             "support would act nowhere."));
    };
    for (unsigned int l = 0; l < loads.size(); ++l)
      for (const auto id : loads[l].boundary_ids)
        check_surface(id, "Load " + lists.loads[l] + "/Boundary ids");
    for (const auto &[id, parameter] : dirichlet.constrained_surfaces())
      check_surface(id, parameter);
  }

  std::vector<double>
  Simulation::load_values(const Stage &, const double t, const double xi) const
  {
    std::vector<double> values(loads.size());
    for (unsigned int l = 0; l < loads.size(); ++l)
      {
        const auto it = stage_load_functions[l].find(current_stage);
        if (it != stage_load_functions[l].end())
          values[l] = loads[l].unit_factor * it->second->value(Point<2>(xi, t));
        else if (held_load_values[l])
          values[l] = *held_load_values[l];
        else
          values[l] = loads[l].value(t);
      }
    return values;
  }

  std::map<types::global_dof_index, double>
  Simulation::constraint_targets(Stage       &stage,
                                 const double t,
                                 const double xi) const
  {
    SolidSystem<3>                           &s       = *solid;
    std::map<types::global_dof_index, double> targets = held_targets;
    dirichlet.collect(t, s.reference_mapping(), s.dof_handler, targets);
    stage.add_constraints(xi, targets);
    if (constraint_provider)
      constraint_provider(t, targets);
    return targets;
  }

  bool
  Simulation::linear_predictor(const Stage &stage) const
  {
    const std::string &p = stage.settings().predictor;
    return !stage.has_own_predictor() &&
           (p == "default" ? newton_parameters.predictor : p) == "linear";
  }

  StepRecord
  Simulation::solve(Stage       &stage,
                    const double t,
                    const double xi,
                    const double dxi,
                    const bool   predict)
  {
    NewtonParameters stage_newton = newton_parameters;
    if (stage.settings().residual_growth_limit > 0.)
      stage_newton.residual_growth_limit =
        stage.settings().residual_growth_limit;
    if (stage.settings().max_newton_iterations > 0)
      stage_newton.max_iterations = stage.settings().max_newton_iterations;
    stage_newton.tangent_check =
      stage_newton.tangent_check || stage.settings().tangent_check;
    linear_solver.select(stage.settings().linear_solver);
    const NewtonSolver newton(
      stage_newton, linear_solver, timer, pcout, output.verbose);
    const auto targets = constraint_targets(stage, t, xi);
    const auto values  = load_values(stage, t, xi);
    // Reactions the stage asks for: R at the step start with this step's
    // constraints (so the dofs it releases are free rows), before any change.
    const auto needed = stage.reactions_needed(xi);
    if (Utilities::MPI::max(static_cast<unsigned int>(needed.size()),
                            mpi_communicator) > 0)
      {
        AffineConstraints<double> zero(solid->locally_relevant_dofs);
        for (const auto &c : targets)
          zero.add_line(c.first);
        zero.close();
        solid->nodal_forces.clear();
        if (!solid->assemble(loads, values, zero, zero, false))
          {
            if (!solid->print_failures)
              solid->print_last_failures();
            throw NewtonFailure(
              "an element inverted at the step start (reactions of released constraints)");
          }
        std::map<types::global_dof_index, double> reactions;
        for (const auto i : needed)
          reactions[i] = solid->residual[i];
        stage.set_reactions(reactions);
      }
    solid->nodal_forces.clear();
    stage.add_nodal_forces(xi, solid->nodal_forces);
    if (fault_injection)
      fault_injection(stage, t, false);
    // Automatic stabilisation of the step: damping (c / dxi) M_L about the step
    // start.
    if (stage.settings().stabilisation_factor > 0. && dxi > 0.)
      {
        SolidSystem<3>::Stabilisation stab;
        stab.damping = stabilisation_volume;
        stab.damping *= 1. / dxi;
        // 'Stabilisation scaling = stiffness': (c / dxi) |K_ii| of the
        // tangent at the step start instead of (c / dxi) M_L (one extra
        // assembly per step; the loads and constraints of the step, no
        // stabilisation).
        if (stage.settings().stabilisation_scaling == "stiffness")
          {
            AffineConstraints<double> zero(solid->locally_relevant_dofs);
            for (const auto &c : targets)
              zero.add_line(c.first);
            zero.close();
            solid->stabilisation.reset();
            const auto saved_forces = solid->nodal_forces;
            solid->assemble(loads, values, zero, zero, true);
            solid->nodal_forces = saved_forces;
            for (const auto i : solid->locally_owned_dofs)
              if (stab.damping[i] != 0.)
                stab.damping[i] =
                  stage.settings().stabilisation_factor / dxi *
                  std::abs(solid->system_matrix.diag_element(i));
            stab.damping.compress(VectorOperation::insert);
          }
        stab.origin.reinit(solid->locally_owned_dofs, mpi_communicator);
        stab.origin          = solid->solution;
        solid->stabilisation = std::move(stab);
      }
    // The linear predictor: u += (dxi / dxi_last) * (the current
    // configuration's motion over the last step), after the stage's
    // before_step() (a change of reference keeps the current configuration,
    // so the motion is the same whatever the stage did to the reference) and
    // after the reactions and the stabilisation's origin (the step start).
    if (predict && predictor_dxi > 0. && dxi > 0.)
      {
        TrilinosWrappers::MPI::Vector u(solid->locally_owned_dofs,
                                        mpi_communicator);
        u = solid->solution;
        u.add(dxi / predictor_dxi, predictor_motion);
        solid->solution = u;
      }
    StepRecord r;
    try
      {
        r = newton.solve(*solid, targets, loads, values, scales);
      }
    catch (...)
      {
        solid->nodal_forces.clear();
        solid->stabilisation.reset();
        throw;
      }
    solid->nodal_forces.clear();
    r.force_level = solid->internal_force_norm();
    if (solid->stabilisation)
      {
        r.stabilisation_force = solid->stabilisation_force_norm();
        r.stabilisation_work  = solid->stabilisation_work();
        solid->stabilisation.reset();
        pcout << "    stabilisation: |f_s| " << std::setprecision(4)
              << r.stabilisation_force << " N ("
              << 100. * r.stabilisation_force / std::max(r.force_level, 1e-300)
              << " % of f_e), work " << r.stabilisation_work << " N mm"
              << std::defaultfloat << std::setprecision(6) << std::endl;
      }
    if (fault_injection)
      fault_injection(stage, t, true);
    r.time              = t;
    r.xi                = xi;
    current_load_values = values;
    // Prescribed dofs per body (owned dofs, summed over ranks).
    std::map<types::material_id, unsigned int> count;
    for (const auto &id : body_ids)
      count[id.second] = 0;
    for (const auto &n : solid->nodes)
      if (n.owned)
        for (unsigned int d = 0; d < 3; ++d)
          count[n.body] += targets.count(n.dofs[d]);
    for (const auto &c : count)
      r.constrained_dofs[c.first] =
        Utilities::MPI::sum(c.second, mpi_communicator);
    return r;
  }

  StepRecord
  Simulation::solve_held_step(const std::string &label, const double dxi)
  {
    Stage     &stage = *stage_list[current_stage];
    StepRecord r     = solve(stage, current_time, 1., dxi);
    r.stage          = label;
    r.hold           = true;
    r.step           = records.empty() ? 1 : records.back().step + 1;
    converged_step(stage, r, 1.);
    return r;
  }

  void
  Simulation::converged_step(Stage &stage, StepRecord &r, const double xi)
  {
    r.wall_time        = wall_time_offset + wall_timer.wall_time();
    r.max_displacement = solid->max_displacement();
    records.push_back(r);
    solid->commit_couplings();
    for (const auto &c : solid->couplings)
      if (c->active)
        {
          const std::string line = c->report(*solid);
          if (!line.empty())
            pcout << "    " << c->name << ": " << line << std::endl;
        }
    stage.after_step(xi);
    Timer output_timer;
    for (const auto &o : observers)
      o->after_step(r);
    for (const auto &callback : step_callbacks)
      callback(r);
    output_seconds += output_timer.wall_time();
    step_timing->write_row(stage.settings().name, r, timing_counters());
  }

  void
  Simulation::run_stage(const unsigned int index)
  {
    setup();
    AssertThrow(index == next_stage,
                ExcMessage("Stages run in order, each once: stage " +
                           std::to_string(index) + " was asked for, stage " +
                           std::to_string(next_stage) + " is next."));
    FatalError::injected_failure(mpi_communicator,
                                 "the start of stage '" +
                                   stage_list[index]->settings().name + "'");
    save_stage_start(index);
    ++next_stage;
    current_stage = index;
    begin_stage(index);
    for (const auto &o : observers)
      o->stage_start(*stage_list[index]);
    run_steps(index);
    finish_stage(index);
  }

  void
  Simulation::begin_stage(const unsigned int index)
  {
    Stage               &stage = *stage_list[index];
    const StageSettings &set   = stage.settings();
    SolidSystem<3>      &s     = *solid;

    // Couplings of the stage; held bodies; the stage's own reference scales.
    for (const auto &c : s.couplings)
      s.set_coupling_active(c->name,
                            !set.active_couplings ||
                              set.active_couplings->count(c->name) > 0);
    held_targets.clear();
    for (const auto &b : set.held_bodies)
      for (const auto &node : s.nodes)
        if (node.body == body_ids.at(b))
          for (unsigned int d = 0; d < 3; ++d)
            held_targets[node.dofs[d]] = s.solution[node.dofs[d]];
    // The stage's stabilisation: c M_L on its bodies (scaled by 1 / dxi per
    // step in solve()).
    if (set.stabilisation_factor > 0.)
      {
        std::set<types::material_id> ids;
        for (const auto &b : body_ids)
          if (set.stabilised_bodies.empty() ||
              std::find(set.stabilised_bodies.begin(),
                        set.stabilised_bodies.end(),
                        b.first) != set.stabilised_bodies.end())
            ids.insert(b.second);
        stabilisation_volume = s.lumped_volume(ids);
        stabilisation_volume *= set.stabilisation_factor;
      }
    const double carried_increment =
      std::max(scales.increment, scales.previous_increment);
    scales                    = ConvergenceScales();
    scales.previous_increment = carried_increment;

    predictor_dxi    = 0.;
    progress         = StageProgress();
    progress.t_begin = current_time;
    progress.dt      = (set.end_time - progress.t_begin) / set.n_steps;
    pcout << "Stage '" << set.name << "' (" << set.type
          << "): t = " << progress.t_begin << " -> " << set.end_time << " in "
          << set.n_steps << " steps" << std::endl;
    stage.start();
  }

  void
  Simulation::run_steps(const unsigned int index)
  {
    Stage               &stage      = *stage_list[index];
    const StageSettings &set        = stage.settings();
    SolidSystem<3>      &s          = *solid;
    const double         t_begin    = progress.t_begin;
    const double         dt_nominal = (set.end_time - t_begin) / set.n_steps;
    const auto           xi_of      = [&](const double t) {
      return std::min(1., (t - t_begin) / (set.end_time - t_begin));
    };
    const double eps     = 1e-12 * std::max(1., std::abs(set.end_time));
    const bool   predict = linear_predictor(stage);
    // The current configuration X_ref + u (owned dofs; X_ref - X_mesh is the
    // reference shift) at the step start, for the predictor's motion.
    const auto current_configuration = [&s, this]() {
      TrilinosWrappers::MPI::Vector x(s.locally_owned_dofs, mpi_communicator),
        shift(s.locally_owned_dofs, mpi_communicator);
      x     = s.solution;
      shift = s.reference_shift;
      x += shift;
      return x;
    };
    TrilinosWrappers::MPI::Vector x_start;
    while (current_time < set.end_time - eps)
      {
        double t_new = std::min(current_time + progress.dt, set.end_time);
        // Adaptive steps: no sliver of a step at the stage end.
        if (set.step_growth_limit > 1. &&
            set.end_time - t_new <= 0.25 * progress.dt * (1. + 1e-9))
          t_new = set.end_time;
        const double xi_new = (t_new >= set.end_time - eps) ? 1. : xi_of(t_new);
        const double dxi    = xi_new - xi_of(current_time);
        const auto   saved  = s.snapshot();
        const auto   mine   = stage.save_state();
        if (predict)
          x_start = current_configuration();
        pcout << "  step " << progress.step + 1 << "  t = " << t_new
              << std::endl;
        try
          {
            // Not across a kink of the stage's path: the motion of the step
            // before (from xi_a to now) would point the wrong way.
            bool predict_step = predict;
            if (predict && predictor_dxi > 0.)
              {
                const double xi_a = xi_of(current_time) - predictor_dxi;
                for (const double k : stage.path_kinks())
                  if (xi_a < k - 1e-12 && k < xi_new - 1e-12)
                    predict_step = false;
              }
            stage.before_step(xi_new);
            StepRecord r = solve(stage, t_new, xi_new, dxi, predict_step);
            r.stage      = set.name;
            r.step       = ++progress.step;
            r.cutbacks   = progress.cutbacks;
            current_time = t_new;
            if (predict)
              {
                predictor_motion = current_configuration();
                predictor_motion -= x_start;
                predictor_dxi = dxi;
              }
            converged_step(stage, r, xi_new);
            // The next step: one below the nominal step (cut back) doubles
            // back towards it; with adaptive steps, after two consecutive
            // steps that converged without a cutback in at most 'Step growth
            // iterations' Newton iterations, it grows by 1.5 up to the
            // stage's limit (Abaqus' default increment control, I_G = 4).
            const auto quick = [&](const StepRecord &q) {
              return q.stage == set.name && q.cutbacks == 0 &&
                     q.newton_iterations <= set.step_growth_iterations;
            };
            if (progress.dt < dt_nominal * (1. - 1e-9))
              progress.dt = std::min(dt_nominal, 2. * progress.dt);
            else if (set.step_growth_limit > 1. && records.size() >= 2 &&
                     quick(records.back()) &&
                     quick(records[records.size() - 2]))
              progress.dt =
                std::min(set.step_growth_limit * dt_nominal, 1.5 * progress.dt);
            progress.cutbacks = 0;
          }
        catch (const NewtonFailure &failure)
          {
            s.restore(saved);
            stage.restore_state(mine);
            ++progress.cutbacks;
            // The smallest step is the nominal one halved 'Maximum cutbacks'
            // times, also across converged steps: the cutback count restarts
            // after each converged step, and near a load no step passes the
            // step would otherwise creep towards it in ever smaller steps.
            const double smallest_step =
              dt_nominal * std::ldexp(1., -int(newton_parameters.max_cutbacks));
            AssertThrow(
              progress.cutbacks <= newton_parameters.max_cutbacks &&
                0.5 * progress.dt >= smallest_step * (1. - 1e-9),
              ExcMessage(
                "Stage '" + set.name + "': the step to t = " +
                std::to_string(t_new) + " failed: " + failure.what() +
                (progress.cutbacks <= newton_parameters.max_cutbacks ?
                   ", and halving the step (" + std::to_string(progress.dt) +
                     ") would go below the smallest step, the nominal one "
                     "halved 'Maximum cutbacks' = " +
                     std::to_string(newton_parameters.max_cutbacks) +
                     " times (" + std::to_string(smallest_step) + ")" :
                   ", after " + std::to_string(newton_parameters.max_cutbacks) +
                     " cutbacks (step " + std::to_string(progress.dt) + ")") +
                ". The last converged state (t = " +
                std::to_string(current_time) + ") is in '" + output.directory +
                "'. Try more steps, a smaller load, or check the boundary conditions."));
            progress.dt *= 0.5;
            pcout << "  cutback " << progress.cutbacks << ": " << failure.what()
                  << "; step halved to " << progress.dt << std::endl;
            continue;
          }
        after_loop_step();
      }
  }

  void
  Simulation::finish_stage(const unsigned int index)
  {
    Stage               &stage = *stage_list[index];
    const StageSettings &set   = stage.settings();
    SolidSystem<3>      &s     = *solid;
    const double dt_nominal = (set.end_time - progress.t_begin) / set.n_steps;
    // A stabilised stage ends with one step without the stabilisation, at the
    // same loads and constraints: the equilibrium the stage ends in (the
    // stabilised steps carry f_s). If it fails, the stage ends in its last
    // stabilised state, whose |f_s| is in the last row of results.csv.
    if (set.stabilisation_factor > 0.)
      {
        // Relaxation: stabilised hold steps while |f_s| is large against the
        // stage's largest, each with half the damping of the one before (a
        // mode of stiffness K relaxes by K / (K + damping) per step: once the
        // damping is below the stiffness of the slowest mode, in a few steps).
        double largest = 0.;
        for (const auto &r : records)
          if (r.stage == set.name)
            largest = std::max(largest, r.stabilisation_force);
        const double dxi_nominal =
          dt_nominal / (set.end_time - progress.t_begin);
        for (unsigned int h = 0; h < set.stabilisation_relaxation_steps; ++h)
          {
            if (records.empty() ||
                records.back().stabilisation_force <=
                  set.stabilisation_relaxation_tolerance * largest)
              break;
            const auto saved = s.snapshot();
            const auto mine  = stage.save_state();
            pcout << "  relaxation step " << h + 1 << "  t = " << current_time
                  << std::endl;
            try
              {
                solve_held_step(set.name + " relaxation",
                                dxi_nominal * std::pow(2., h + 1.));
              }
            catch (const NewtonFailure &failure)
              {
                s.restore(saved);
                stage.restore_state(mine);
                pcout << "  relaxation stopped: " << failure.what()
                      << std::endl;
                break;
              }
          }
        const auto saved = s.snapshot();
        const auto mine  = stage.save_state();
        pcout << "  equilibrium step without the stabilisation  t = "
              << current_time << std::endl;
        try
          {
            solve_held_step(set.name + " equilibrium");
          }
        catch (const NewtonFailure &failure)
          {
            s.restore(saved);
            stage.restore_state(mine);
            pcout << "  warning: stage '" << set.name
                  << "' ends in its last stabilised state (the step without "
                  << "the stabilisation failed: " << failure.what()
                  << "); |f_s| = "
                  << (records.empty() ? 0. : records.back().stabilisation_force)
                  << " N" << std::endl;
          }
      }
    stage.end();
    step_timing->print_stage_summary(set.name, pcout);
    // Loads this stage set hold their final value from now on.
    for (unsigned int l = 0; l < loads.size(); ++l)
      if (stage_load_functions[l].count(index))
        held_load_values[l] = current_load_values[l];
    for (const auto &o : observers)
      o->stage_end(stage);
    held_targets.clear();
    bool written = false;
    if (checkpoint_parameters.at_stage_ends &&
        !checkpoint_parameters.directory.empty())
      {
        write_checkpoint(false);
        written = true;
      }
    stop_if_signalled(written, false);
  }

  void
  Simulation::after_loop_step()
  {
    ++steps_since_checkpoint;
    bool written = false;
    if (checkpoint_parameters.every_steps > 0 &&
        steps_since_checkpoint >= checkpoint_parameters.every_steps &&
        !checkpoint_parameters.directory.empty())
      {
        write_checkpoint(true);
        written = true;
      }
    stop_if_signalled(written, true);
  }

  void
  Simulation::stop_if_signalled(const bool written, const bool in_stage)
  {
    // Every rank takes part: a signal on any rank stops all of them here.
    const int signal =
      Utilities::MPI::max(stop_signal_received(), mpi_communicator);
    if (signal == 0)
      return;
    const std::string  name = signal == SIGTERM ? "SIGTERM" :
                              signal == SIGINT  ? "SIGINT" :
                                                  std::to_string(signal);
    std::ostringstream where;
    where << "stage '" << stage_list[current_stage]->settings().name
          << "', t = " << current_time;
    if (checkpoint_parameters.directory.empty())
      {
        pcout
          << "evar: " << name
          << " received: stopped after the converged step at " << where.str()
          << " without a checkpoint ('Checkpoint/Directory' is not set) (exit code "
          << stop_exit_code << ")" << std::endl;
        throw StopRequested("stopped by " + name + "; no checkpoint");
      }
    const std::string dir =
      written ? last_checkpoint : write_checkpoint(in_stage);
    pcout << "evar: " << name
          << " received: stopped after the converged step at " << where.str()
          << "; continue with: evar <case.prm> --restart " << dir
          << " (exit code " << stop_exit_code << ")" << std::endl;
    throw StopRequested("stopped by " + name + "; checkpoint " + dir);
  }

  void
  Simulation::run()
  {
    setup();
    install_stop_signal_handlers();
    if (resume_in_stage)
      {
        resume_in_stage = false;
        run_steps(current_stage);
        finish_stage(current_stage);
      }
    while (next_stage < stage_list.size())
      run_stage(next_stage);
    for (const auto &o : observers)
      o->finish();
    if (output.verbose)
      timer.print_wall_time_statistics(mpi_communicator);
  }

  // SimulatorAccess: the narrow view of the Simulation.

  void
  SimulatorAccess::initialize_simulator(Simulation &s)
  {
    simulation = &s;
  }

  const SolidSystem<3> &
  SimulatorAccess::get_system() const
  {
    return *simulation->solid;
  }

  MPI_Comm
  SimulatorAccess::get_mpi_communicator() const
  {
    return simulation->mpi_communicator;
  }

  const ConditionalOStream &
  SimulatorAccess::get_pcout() const
  {
    return simulation->pcout;
  }

  const std::string &
  SimulatorAccess::get_output_directory() const
  {
    return simulation->output.directory;
  }

  unsigned int
  SimulatorAccess::get_output_interval() const
  {
    return simulation->output.interval;
  }

  double
  SimulatorAccess::get_time() const
  {
    return simulation->current_time;
  }

  const std::vector<StepRecord> &
  SimulatorAccess::get_history() const
  {
    return simulation->records;
  }

  const std::vector<BoundaryLoad> &
  SimulatorAccess::get_loads() const
  {
    return simulation->loads;
  }

  double
  SimulatorAccess::get_load_value(const unsigned int index) const
  {
    return simulation->current_load_values.at(index);
  }

  types::material_id
  SimulatorAccess::get_body_id(const std::string &name) const
  {
    const auto it = simulation->body_ids.find(name);
    AssertThrow(it != simulation->body_ids.end(),
                ExcMessage("'" + name + "' is not one of the 'Bodies'."));
    return it->second;
  }

  const std::vector<std::string> &
  SimulatorAccess::get_body_names() const
  {
    return simulation->lists.bodies;
  }

  std::shared_ptr<const ModelGeometry>
  SimulatorAccess::get_model_geometry() const
  {
    return simulation->model_geometry();
  }

  std::vector<const Stage *>
  SimulatorAccess::get_stages() const
  {
    std::vector<const Stage *> s;
    for (const auto &stage : simulation->stage_list)
      s.push_back(stage.get());
    return s;
  }

  unsigned int
  SimulatorAccess::get_current_stage_index() const
  {
    return simulation->current_stage;
  }

  std::vector<const Stage *>
  SimulatorAccess::get_stages_before() const
  {
    const auto all = get_stages();
    return std::vector<const Stage *>(all.begin(),
                                      all.begin() + simulation->current_stage);
  }

  const Coupling<3> *
  SimulatorAccess::find_coupling(const std::string &name) const
  {
    return simulation->solid->find_coupling(name);
  }

  std::vector<std::string>
  SimulatorAccess::get_coupling_names() const
  {
    return simulation->lists.couplings;
  }

  double
  SimulatorAccess::get_result(const std::string &name,
                              const double       fallback) const
  {
    const auto it = simulation->published_results.find(name);
    return it == simulation->published_results.end() ? fallback : it->second;
  }

  void
  SimulatorAccess::set_result(const std::string &name, const double value) const
  {
    simulation->published_results[name] = value;
  }

  void
  SimulatorAccess::set_coupling_active(const std::string &name,
                                       const bool         active) const
  {
    simulation->solid->set_coupling_active(name, active);
  }

  void
  SimulatorAccess::relabel_boundary_faces(
    const std::function<
      types::boundary_id(const typename DoFHandler<3>::active_cell_iterator &,
                         const unsigned int,
                         const types::boundary_id)> &new_id) const
  {
    simulation->solid->relabel_boundary_faces(new_id);
  }

  void
  SimulatorAccess::change_reference_configuration(
    const types::material_id body,
    const std::function<Point<3>(const Node<3> &, const Point<3> &)>
      &new_reference) const
  {
    simulation->solid->change_reference_configuration(body, new_reference);
  }

  void
  SimulatorAccess::displace_current_configuration(
    const types::material_id body,
    const std::function<Tensor<1, 3>(const Node<3> &, const Point<3> &)>
      &displacement) const
  {
    simulation->solid->displace_current_configuration(body, displacement);
  }

  void
  SimulatorAccess::fold_prestress(const std::set<types::material_id> &bodies,
                                  const double relaxation) const
  {
    simulation->solid->fold_prestress(bodies, relaxation);
    simulation->solid
      ->commit_couplings(); // the fold moved the prestressed bodies back
  }

  StepRecord
  SimulatorAccess::solve_held_step(const std::string &label) const
  {
    return simulation->solve_held_step(label);
  }
} // namespace evar
