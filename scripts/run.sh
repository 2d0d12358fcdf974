#!/usr/bin/env bash
# Set-up, build, then run a case with MPI on all cores:
#   scripts/run.sh [case.prm]     (default: prm/evar_demo.prm, the six-stage EVAR run on the synthetic AAA)
# Output goes to the "Output directory" of the case (relative to the current
# directory; default output/<case name>).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prm="${1:-$here/prm/evar_demo.prm}"
"$here/scripts/setup.sh"
"$here/scripts/build.sh"
build="${EVAR_BUILD_DIR:-$here/build}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
app="${EVAR_APP:-evar}"
mpirun -np "${EVAR_NP:-$(nproc)}" --oversubscribe "$build/bin/$app" "$prm"
