// Step observer "solution": the fields (.pvd, .pvtu, .vtu).
#include <modules/core/checkpoint.h>
#include <modules/core/output_writer.h>
#include <modules/solver/stage.h>
#include <modules/solver/step_observer.h>

#include <memory>

namespace evar
{
  /**
   * The fields of the system (OutputWriter: displacement, Cauchy and von
   * Mises stress, Green-Lagrange strain, det F, material fields, coupling
   * fields) as solution.pvd with one .pvtu per output step: the initial
   * state, every 'Output interval' steps of a stage and its final state
   * (nothing if the interval is 0); each stage's steps also as
   * solution_<stage>.pvd.
   */
  class SolutionObserver : public StepObserver
  {
  public:
    void
    initialize() override
    {
      writer = std::make_unique<OutputWriter>(get_output_directory());
      write();
    }

    void
    stage_start(const Stage &stage) override
    {
      written_last = false;
      series       = stage.settings().name;
    }

    void
    after_step(const StepRecord &r) override
    {
      written_last = false;
      if (!r.hold && get_output_interval() > 0 &&
          r.step % get_output_interval() == 0)
        write();
    }

    void
    stage_end(const Stage &) override
    {
      if (!written_last)
        write();
    }

    void
    save_checkpoint(CheckpointOut &out) const override
    {
      out.write(written_last);
      out.write(series);
      out.write(writer->records);
      out.write(writer->series_records);
    }

    void
    load_checkpoint(CheckpointIn &in) override
    {
      in.read(written_last);
      in.read(series);
      in.read(writer->records);
      in.read(writer->series_records);
    }

  private:
    void
    write()
    {
      if (get_output_interval() == 0)
        return;
      writer->write(get_system(), get_time(), series);
      written_last = true;
    }

    std::unique_ptr<OutputWriter> writer;
    bool                          written_last = false;
    std::string                   series;
  };

  EVAR_REGISTER_STEP_OBSERVER(
    SolutionObserver,
    "solution",
    "Fields as solution.pvd (.pvtu/.vtu per output step): displacement, stresses, "
    "strains, det F, material and coupling fields; the initial state, every 'Output "
    "interval' steps (not the MULF hold steps) and the end of every stage.")
} // namespace evar
