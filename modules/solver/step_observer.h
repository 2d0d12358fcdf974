#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/core/plugins.h>
#include <modules/solver/simulator_access.h>
#include <modules/solver/step_record.h>

#include <string>

namespace evar
{
  class CheckpointOut;
  class CheckpointIn;
  using namespace dealii;

  class Stage;

  /**
   * Per-step output of a run (history.csv, field files, fixation forces,
   * ...): a plugin listed in `set Step observers = ...`, its parameters in
   * subsection `Step observer <name>`. A results column or file is added by
   * a new observer, without touching the core. Hooks, all collective:
   * initialize() after set-up (headers, the initial state), stage_start(),
   * after_step() after every converged step (after the stage's
   * after_step(), e.g. the MULF fold), stage_end(), finish().
   */
  class StepObserver : public SimulatorAccess
  {
  public:
    virtual ~StepObserver() = default;

    /** Name of this kind of plugin (modules/core/plugins.h). */
    static std::string
    plugin_kind()
    {
      return "step observer";
    }

    static void
    declare_parameters(ParameterHandler &prm)
    {
      (void)prm;
    }

    virtual void
    parse_parameters(ParameterHandler &prm)
    {
      (void)prm;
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

    /**
     * An observer's in-memory state for a checkpoint (e.g. the list of the
     * .pvd series written so far). Files in the output directory need
     * nothing: the checkpoint keeps every .csv and .pvd file of the output
     * directory and a restart puts them back. Default: nothing.
     */
    virtual void
    save_checkpoint(CheckpointOut &out) const
    {
      (void)out;
    }

    virtual void
    load_checkpoint(CheckpointIn &in)
    {
      (void)in;
    }
  };

  /** The registry of step observers (modules/core/plugins.h). */
  using StepObserverList = plugins::PluginList<StepObserver>;
} // namespace evar

/** Register the step observer class @p Class under @p name (bottom of its .cc). */
#define EVAR_REGISTER_STEP_OBSERVER(Class, name, description) \
  EVAR_REGISTER_PLUGIN(::evar::StepObserverList, ::evar::StepObserver, Class, name, description)
