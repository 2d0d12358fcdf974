#!/usr/bin/env bash
# 'Nonlinear solver/Tangent check' (modules/solver/newton_solver.cc) on the
# thick-cylinder inflation (prm/default.prm: follower pressure, whose tangent
# is not symmetric, and finite strain): at every Newton iteration whose
# residual is above round-off, the linearisation defect along the increment
# falls linearly with a, |d(1e-4)| <= 0.05 (|d(1e-2)| + |d(1e-6)|) (the
# second term: round-off, which grows like 1/a), as a
# consistent tangent gives (an inconsistent one leaves it at O(|R|)); and the
# printed curvature is O(|d(1e-2)| / 1e-2), as d(a) = a R''(du, du)/2 + O(a^2).
#   tangent_check_test.sh EVAR SOURCE_DIR
set -u
evar="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
sed "s#^set Output directory.*#set Output directory = $work/out#" "$src/prm/default.prm" > "$work/case.prm"
cat >> "$work/case.prm" <<'PRM'
set Verbose = true
subsection Nonlinear solver
  set Tangent check = true
end
PRM
timeout 300 "$evar" "$work/case.prm" > "$work/log.txt" 2>&1
rc=$?
[ $rc -eq 0 ] || { cat "$work/log.txt"; echo "FAIL: evar exited with $rc"; exit 1; }
/usr/bin/python3 - "$work/log.txt" <<'PY'
import re, sys
lines = open(sys.argv[1]).read().splitlines()
checked = fail = 0
for i, l in enumerate(lines):
    m = re.search(r"tangent check, \|R\| (\S+), .*a = 1e-02: (\S+)\s+a = 1e-04: (\S+)\s+a = 1e-06: (\S+)", l)
    if not m:
        continue
    R, d2, d4, d6 = map(float, m.groups())
    curv = None
    for k in lines[i + 1:i + 4]:
        c = re.search(r"curvature \|R''\(du, du\)\| / 2 of everything: (\S+)", k)
        if c:
            curv = float(c.group(1))
    if R < 1e-8 * 1e3:  # near round-off: nothing to check
        continue
    checked += 1
    # round-off grows like 1/a: at a = 1e-4 it is 1e-2 of that at 1e-6
    ok = d4 <= 0.05 * d2 + 0.05 * d6
    okc = curv is not None and (d2 < 1e-9 * R or 0.5 * d2 / 1e-2 <= curv <= 2 * d2 / 1e-2)
    print(("ok  " if ok and okc else "FAIL") + f" |R| {R:.3e}: defect {d2:.3e} -> {d4:.3e} -> {d6:.3e}, curvature {curv}")
    fail += not (ok and okc)
print(f"{checked} iterations checked, {fail} failed")
sys.exit(1 if fail or checked < 3 else 0)
PY
