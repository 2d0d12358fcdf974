// Stage "equilibrium": plain quasi-static load stepping.
#include <modules/solver/stage.h>

namespace evar
{
  /**
   * Load stepping: the loads (their 'Value' or the stage's 'Load values')
   * and the prescribed displacements at each step's pseudo-time, Newton to
   * equilibrium. Nothing else changes.
   */
  class EquilibriumStage : public Stage
  {};

  EVAR_REGISTER_STAGE(
    EquilibriumStage,
    "equilibrium",
    "Quasi-static load stepping: loads and prescribed displacements at each step's "
    "pseudo-time, Newton to equilibrium.")
} // namespace evar
