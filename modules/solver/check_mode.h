#pragma once

namespace evar
{
  /**
   * 'evar --check': whether Simulation::setup() starts the step observers
   * (default true). Off, setup() builds and checks everything but writes no
   * output file: the observers would start the files of the Output
   * directory anew (history.csv, solution.pvd), overwriting an earlier run.
   */
  void
  set_setup_starts_observers(const bool start);

  bool
  setup_starts_observers();
} // namespace evar
