#!/usr/bin/env bash
# Writes the input files of prm/patient_example.prm (lumen.stl, outer.stl,
# centreline.csv, hounsfield.vtk) from the synthetic reference case
# prm/paper.prm into prm/patient_example/ (or into $2), with evar_mesh
# --write-surfaces. Usage: scripts/make_patient_example.sh [build dir] [out dir]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${EVAR_BUILD_DIR:-$here/build}}"
out="${2:-$here/prm/patient_example}"
"$build/bin/evar_mesh" --write-surfaces "$out" --voxel-size 0.75 "$here/prm/paper.prm"
