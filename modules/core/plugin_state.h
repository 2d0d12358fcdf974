#pragma once

#include <any>

namespace evar
{
  class CheckpointOut;
  class CheckpointIn;

  /**
   * The interface of a plugin (cell kernel, coupling, stage, step observer)
   * whose state outlives a step: its state on disk, for a checkpoint
   * (doc/architecture.md, "Checkpoint and restart"). save_checkpoint()
   * writes it with @p out (values every rank holds alike with write(),
   * per-cell values with write_cell_map(), values at owned dofs with
   * write_dof_map()/write_vector()); load_checkpoint() reads it back in the
   * same order. A restart replays the start of the stage it restarts in, so
   * only what changes after that start needs saving. Default: nothing.
   */
  class Checkpointable
  {
  public:
    virtual ~Checkpointable() = default;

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

  /**
   * A Checkpointable whose state a failed Newton step must not leave behind:
   * save_state() returns a copy before a step (and at every accepted Newton
   * iterate, for the step-length control), restore_state() takes it back
   * after a cutback. Default: no state.
   */
  class RestorableState : public Checkpointable
  {
  public:
    virtual std::any
    save_state() const
    {
      return {};
    }

    virtual void
    restore_state(const std::any &state)
    {
      (void)state;
    }
  };
} // namespace evar
