#!/usr/bin/env bash
# Adaptive steps ('Stage <name>/Step growth limit', 'Step growth iterations',
# 'Maximum Newton iterations'; modules/solver/simulation.cc, run_steps) on the
# thick-cylinder inflation (prm/default.prm: follower pressure ramped
# linearly, neo-Hooke, path independent). With a nominal step of 1/32:
#  - fixed: 32 equal steps (the limit's default 1 keeps every step nominal);
#  - adaptive (limit 16): the second step is still the nominal one (growth
#    needs two quick steps), the third 1.5 times it, the steps never shrink
#    without a cutback and never exceed 16 nominal steps (plus the last
#    step's rest of at most a quarter step), far fewer steps, the same final
#    state to the Newton tolerance;
#  - cut back (limit 32, at most 3 Newton iterations per step, growth after
#    steps of at most 3): steps grow until one fails, the stage's own
#    'Maximum Newton iterations' is what fails it, a step that needed a
#    cutback is not followed by a larger one, and the run still ends at t = 1
#    in the same state.
#   adaptive_steps_test.sh EVAR SOURCE_DIR
set -u
evar="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
run() { # name, then lines for subsection Stage inflate
  local name="$1"; shift
  sed "s#^set Output directory.*#set Output directory = $work/$name#" "$src/prm/default.prm" > "$work/$name.prm"
  { echo "subsection Stage inflate"; echo "  set Number of steps = 32"; printf '  %s\n' "$@"; echo "end"; } >> "$work/$name.prm"
  timeout 300 "$evar" "$work/$name.prm" > "$work/$name.log" 2>&1
  rc=$?
  [ $rc -eq 0 ] || { cat "$work/$name.log"; echo "FAIL: evar ($name) exited with $rc"; exit 1; }
}
run fixed
run adaptive "set Step growth limit = 16"
run cutback "set Step growth limit = 32" "set Step growth iterations = 3" "set Maximum Newton iterations = 3"
grep -q "did not converge in 3 iterations" "$work/cutback.log" ||
  { cat "$work/cutback.log"; echo "FAIL: no step failed at the stage's 'Maximum Newton iterations' = 3"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import csv, sys
work = sys.argv[1]
nominal = 1. / 32
def steps(name):
    with open(f"{work}/{name}/history.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] == "inflate"]
    t, out = 0., []
    for r in rows:
        out.append(dict(dt=float(r["time"]) - t, t=float(r["time"]), n=int(r["newton_iterations"]),
                        cutbacks=int(r["cutbacks"]), u=float(r["max_displacement"])))
        t = float(r["time"])
    return out
ok = True
def fail(msg):
    global ok
    print("FAIL: " + msg); ok = False
f, a, c = steps("fixed"), steps("adaptive"), steps("cutback")
for name, s in (("fixed", f), ("adaptive", a), ("cutback", c)):
    print(f"{name:8s} {len(s):2d} steps, {sum(x['n'] for x in s):3d} Newton, steps / nominal: "
          + " ".join(f"{x['dt'] / nominal:.3g}" + (f"({x['cutbacks']} cut)" if x["cutbacks"] else "") for x in s))
    if abs(s[-1]["t"] - 1.) > 1e-12:
        fail(f"{name} ends at t = {s[-1]['t']}, not 1")
    du = abs(s[-1]["u"] - f[-1]["u"])
    print(f"         final max |u| {s[-1]['u']:.12f} mm (fixed - this: {du:.2e})")
    if du > 1e-8 * abs(f[-1]["u"]):
        fail(f"{name}: the final state differs from the fixed steps'")
if len(f) != 32 or any(abs(x["dt"] - nominal) > 1e-12 for x in f):
    fail("'Step growth limit' = 1 must keep 32 nominal steps")
if not len(a) <= 12:
    fail(f"adaptive steps: {len(a)} steps, expected at most 12 of the 32 nominal ones")
if abs(a[1]["dt"] - nominal) > 1e-12:
    fail("the second step grew: growth needs two quick steps before it")
if a[0]["n"] <= 4 and a[1]["n"] <= 4 and abs(a[2]["dt"] - 1.5 * nominal) > 1e-12:
    fail("after two quick steps the third must be 1.5 nominal steps")
for k in range(1, len(a) - 2):  # the last step ends at the stage end
    if a[k + 1]["dt"] < a[k]["dt"] - 1e-12:
        fail(f"adaptive step {k + 2} shrank without a cutback")
for name, s, limit in (("adaptive", a, 16), ("cutback", c, 32)):
    if max(x["dt"] for x in s) > 1.25 * limit * nominal + 1e-12:
        fail(f"{name}: a step above the limit (and the last step's quarter)")
if sum(x["cutbacks"] for x in c) == 0:
    fail("the cut-back run has no cutback")
for k in range(len(c) - 1):
    if c[k]["cutbacks"] and c[k]["dt"] >= nominal - 1e-12 and c[k + 1]["dt"] > c[k]["dt"] + 1e-12:
        fail(f"cutback run: step {k + 2} grew right after a cut-back step")
sys.exit(0 if ok else 1)
PY
