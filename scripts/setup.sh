#!/usr/bin/env bash
# Installs with apt whatever evar needs and is missing; does nothing when all
# is present (idempotent). Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  libdeal.ii-dev   # deal.II 9.4 with Trilinos (ML, Amesos, Sacado), PETSc, p4est, MPI, Gmsh
  libgtest-dev     # unit tests
  libbenchmark-dev # benchmarks (not tests)
  libeigen3-dev
  # Optimised BLAS/LAPACK under MUMPS (single-threaded: one process per core
  # under MPI). Debian's default is the reference BLAS: its dgemm made the
  # direct solver 3.3 times slower on the SG-in-tube case.
  libopenblas0-serial
  libboost-dev
  cmake
  g++
  make
  ccache
  clang-format-14  # the format check (tests/check_format.sh): deal.II's .clang-format, one pinned version
  openmpi-bin
  gmsh             # meshes the import test's .geo
  python3-matplotlib # scripts/report.py plots and renders (Debian's /usr/bin/python3)
  python3-numpy
  python3-vtk9     # reads the .pvtu for the renders (scripts/render_evar.py, scripts/report.py)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -q
$sudo_cmd apt-get install -y -q "${missing[@]}"
