#!/usr/bin/env bash
# Checks the tube demonstrator's output series: tube.pvd and markers.pvd
# list at least two vtu files, each present and complete. The values of
# torsion.csv are compared by tube_demonstrator.mpirun=1.results
# (tests/reference/tube_demonstrator.mpirun=1.results).
set -u
dir="$1"
fail() { echo "FAIL: $*"; exit 1; }
for series in tube markers; do
  pvd="$dir/$series.pvd"
  [ -s "$pvd" ] || fail "$pvd missing or empty"
  n=0
  for f in $(sed -n 's/.*file="\([^"]*\)".*/\1/p' "$pvd"); do
    [ -s "$dir/$f" ] || fail "$f listed in $pvd is missing"
    grep -q "</VTKFile>" "$dir/$f" || fail "$f is truncated"
    n=$((n + 1))
  done
  [ "$n" -ge 2 ] || fail "$pvd lists $n files"
  echo "ok   $pvd: $n steps"
done
