#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/core/plugin_state.h>
#include <modules/core/plugins.h>
#include <modules/solver/simulator_access.h>
#include <modules/solver/step_record.h>

#include <string>

namespace evar
{
  using namespace dealii;

  class Stage;

  /**
   * Per-step output of a run (history.csv, field files, fixation forces,
   * ...): a plugin listed in `set Step observers = ...`, its parameters in
   * subsection `Step observer <name>`. A results column or file is added by
   * a new observer, without touching the core. Hooks, all collective:
   * initialize() after set-up (headers, the initial state), stage_start(),
   * after_step() after every converged step (after the stage's
   * after_step(), e.g. the MULF fold), stage_end(), finish(). Its in-memory
   * state (e.g. the list of the .pvd series written so far) goes into
   * checkpoints (Checkpointable); files in the output directory need
   * nothing: a checkpoint keeps every .csv and .pvd file of the output
   * directory and a restart puts them back.
   */
  class StepObserver : public SimulatorAccess,
                       public plugins::InterfaceBase,
                       public Checkpointable
  {
  public:
    virtual ~StepObserver() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "step observer";
    }

    virtual void
    initialize()
    {}

    virtual void
    stage_start(const Stage &stage)
    {
      (void)stage;
    }

    virtual void
    after_step(const StepRecord &record)
    {
      (void)record;
    }

    virtual void
    stage_end(const Stage &stage)
    {
      (void)stage;
    }

    virtual void
    finish()
    {}
  };

  /** The registry of step observers (modules/core/plugins.h). */
  using StepObserverList = plugins::PluginList<StepObserver>;
} // namespace evar

/** Register the step observer class @p Class under @p name (bottom of its .cc). */
#define EVAR_REGISTER_STEP_OBSERVER(Class, name, description) \
  EVAR_REGISTER_PLUGIN(                                       \
    ::evar::StepObserverList, ::evar::StepObserver, Class, name, description)
