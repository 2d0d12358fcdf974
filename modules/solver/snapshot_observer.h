#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/core/checkpoint.h>
#include <modules/solver/step_observer.h>

#include <string>

namespace evar
{
  /**
   * A step observer that writes numbered snapshots (0, 1, ...): the initial
   * state, the end of every stage (unless its last converged step was just
   * written) and every 'Every steps' converged steps of a stage; MULF hold
   * steps are never written. A derived observer declares the entry with
   * declare_every_steps(), reads it with parse_every_steps(), calls
   * start_snapshots() at the end of its initialize() and writes one snapshot
   * in write_snapshot(). Which snapshot comes next survives a restart
   * (save_checkpoint/load_checkpoint; a derived observer that overrides them
   * calls these first).
   */
  class SnapshotObserver : public StepObserver
  {
  public:
    static void
    declare_every_steps(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Every steps",
        "0",
        Patterns::Integer(0),
        "Also write every this many converged steps of a stage (0: only the initial state and "
        "the end of every stage). MULF hold steps are never written.");
    }

    void
    after_step(const StepRecord &r) override
    {
      written_last = false;
      if (!r.hold && every > 0 && r.step % every == 0)
        snapshot(r.stage, r.step);
      last_stage = r.stage;
      last_step  = r.step;
    }

    void
    stage_start(const Stage &) override
    {
      written_last = true; // nothing new until a step converges
    }

    void
    stage_end(const Stage &) override
    {
      if (!written_last)
        snapshot(last_stage, last_step);
    }

    void
    save_checkpoint(CheckpointOut &out) const override
    {
      out.write(n_written);
      out.write(written_last);
      out.write(last_stage);
      out.write(last_step);
    }

    void
    load_checkpoint(CheckpointIn &in) override
    {
      in.read(n_written);
      in.read(written_last);
      in.read(last_stage);
      in.read(last_step);
    }

  protected:
    void
    parse_every_steps(ParameterHandler &prm)
    {
      every = prm.get_integer("Every steps");
    }

    /** Snapshot 0, of the initial state. */
    void
    start_snapshots()
    {
      n_written = 0;
      snapshot("initial", 0);
    }

    /** Write snapshot number @p index, after step @p step of stage @p stage ("initial", 0 at the start). Collective. */
    virtual void
    write_snapshot(const unsigned int index,
                   const std::string &stage,
                   const unsigned int step) = 0;

  private:
    void
    snapshot(const std::string &stage, const unsigned int step)
    {
      written_last = true;
      write_snapshot(n_written++, stage, step);
    }

    unsigned int every        = 0;
    unsigned int n_written    = 0;
    bool         written_last = true;
    std::string  last_stage;
    unsigned int last_step = 0;
  };
} // namespace evar
