#!/usr/bin/env bash
# ctest report_sg_in_tube (label report): reduced studies of scripts/study.sh
# on the SG-in-tube case, then scripts/report.py, then checks of what the
# figures show (tests/report/check_report.py) and of the report without
# matplotlib/numpy/VTK (python3 -S: no site packages), which must still write
# the same CSV files, say that it cannot draw, and exit 0.
#
#   tests/report/report_test.sh <evar binary> <work folder>
#
# The reduced study (the SG-in-tube case itself: its deployment needs its
# steps): oversizing with the continuation run only, 10 % -> 12.5 % in one
# continuation step (no direct run: each six-stage run costs minutes), and
# free_sg at 0 and 15 % (prestress + predeformation only). The direct runs,
# the diameter comparison and the predeformation study are not run here.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
evar="$1"
work="$2"
py=/usr/bin/python3
rm -rf "$work"
mkdir -p "$work"
export EVAR_BIN="$evar" STUDY_OUTPUT="$work/studies"
export STUDY_OVERSIZING="0.10 0.125" STUDY_CONT_STEPS=1 STUDY_DIRECT_LEVELS=" "
export STUDY_FREE_SG_LEVELS="0 0.15"
for study in oversizing free_sg; do
  "$here/scripts/study.sh" "$study" "$here/prm/sg_in_tube.prm"
done

echo "== report"
"$py" "$here/scripts/report.py" "$work/studies" --strict
echo "== checks of the figures"
status=0
"$py" "$here/tests/report/check_report.py" "$work/studies" "$work/studies/report" || status=1

echo "== the report without matplotlib, numpy and VTK (python3 -S)"
passed=0 failed=0
ok() { if "$@"; then passed=$((passed + 1)); echo "ok   ${label}"; else failed=$((failed + 1)); echo "FAIL ${label}"; fi; }
set +e
"$py" -S "$here/scripts/report.py" "$work/studies" --output "$work/report_nodraw" > "$work/nodraw.log" 2>&1
rc=$?
set -e
cat "$work/nodraw.log"
label="exit status 0 without matplotlib (got $rc)"; ok test "$rc" -eq 0
label="says it cannot draw the plots"; ok grep -q "cannot draw the plots" "$work/nodraw.log"
label="says it cannot render"; ok grep -q "cannot render" "$work/nodraw.log"
label="report.md names the failed drawing steps"; ok grep -q "Drawing steps that failed" "$work/report_nodraw/report.md"
label="no PNG written"; ok test -z "$(find "$work/report_nodraw" -name '*.png')"
n=0
for f in $(cd "$work/studies/report" && find . -name '*.csv' | sort); do
  n=$((n + 1))
  label="CSV $f equals the full report's"; ok cmp -s "$work/studies/report/$f" "$work/report_nodraw/$f"
done
label="$n CSV files (>= 4)"; ok test "$n" -ge 4
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] || status=1
exit $status
