#!/usr/bin/env bash
# An exception on some ranks of an MPI run (FatalError, apps/evar.cc):
#  1. one rank of two fails (EVAR_FAIL_ON_RANK=1, at the start of the first
#     stage, while rank 0 goes on into the solve): the job ends with a
#     non-zero exit code, not a signal and not a hang (a `timeout` of 300 s
#     would exit 124), the message is printed once and names rank 1;
#  2. both ranks fail at the same point: the message is printed once (by
#     rank 0), the exit code is 1 and there is no MPI abort (a clean end);
#  3. a parameter error on 2 ranks (every rank throws): once, clean.
#   fatal_error_test.sh EVAR SOURCE_DIR
set -u
evar="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
sed "s#^set Output directory.*#set Output directory = $work/out#" "$src/prm/sg_in_tube.prm" > "$work/case.prm"
fail=0
check() { # name condition message
  if eval "$2"; then echo "ok   $1: $3"; else echo "FAIL $1: $3"; fail=1; fi
}
run() { # label env... -- args
  local label="$1"; shift
  env "$@" timeout 300 mpirun -np 2 "$evar" "$work/case.prm" > "$work/$label.out" 2> "$work/$label.err"
  echo $?
}

rc=$(run one EVAR_FAIL_ON_RANK=1 EVAR_ERROR_WAIT_SECONDS=5)
n=$(grep -c "failure injected on this rank" "$work/one.err")
echo "--- one rank fails: exit $rc"; cat "$work/one.err"
check one "[ $rc -ne 0 ] && [ $rc -ne 124 ] && [ $rc -lt 128 ]" "non-zero exit, no hang, no signal (exit $rc)"
check one "[ $n -eq 1 ]" "the message once ($n times)"
check one "grep -q 'on rank 1 of 2' '$work/one.err'" "names rank 1"

rc=$(run both EVAR_FAIL_ON_RANK=0,1 EVAR_ERROR_WAIT_SECONDS=60)
n=$(grep -c "failure injected on this rank" "$work/both.err")
echo "--- both ranks fail: exit $rc"; cat "$work/both.err"
check both "[ $rc -eq 1 ]" "exit 1 (exit $rc)"
check both "[ $n -eq 1 ]" "the message once ($n times)"
check both "! grep -q MPI_ABORT '$work/both.err'" "a clean end, no MPI abort"

printf 'set Bodys = wall\n' >> "$work/case.prm"
rc=$(run prm EVAR_ERROR_WAIT_SECONDS=60)
n=$(grep -c "Bodys" "$work/prm.err")
echo "--- parameter error on 2 ranks: exit $rc"; cat "$work/prm.err"
check prm "[ $rc -eq 1 ]" "exit 1 (exit $rc)"
check prm "[ $n -ge 1 ] && [ $(grep -c 'evar stopped' "$work/prm.err") -eq 1 ]" "the message once"
check prm "! grep -q MPI_ABORT '$work/prm.err'" "a clean end, no MPI abort"
exit $fail
