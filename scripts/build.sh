#!/usr/bin/env bash
# Configures and builds evar (Release, ccache when present) in ${EVAR_BUILD_DIR:-build}.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EVAR_BUILD_DIR:-$here/build}"
jobs="${EVAR_JOBS:-$(nproc)}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# Paths relative to the checkout: clones in other folders share the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
# deal.II's flags have -g, and with -g ccache hashes the build directory too
# (hash_dir): every clone in another folder missed the cache (checked: the
# same object compiled in two clones hits only with this set). The price: the
# debug information names the folder of the first compile.
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDEAL_II_DIR=/usr/share/cmake/deal.II > "$build/configure.log" \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$jobs" "$@"
