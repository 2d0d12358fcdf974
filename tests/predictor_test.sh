#!/usr/bin/env bash
# 'Nonlinear solver/Predictor' (modules/solver/simulation.cc) on the
# thick-cylinder inflation (prm/default.prm: follower pressure ramped
# linearly in 8 steps, finite strain). The linear predictor starts each step
# from the last converged state plus the last step's motion: the same
# equilibrium path (max |u| of every step equal to the constant predictor's
# within the Newton tolerance), the same first step (no motion before it),
# and fewer Newton iterations in the steps after it (the step's start is
# nearer its solution). A stage set to 'constant' overrides the global
# 'linear'.
#   predictor_test.sh EVAR SOURCE_DIR
set -u
evar="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
run() { # name, global predictor, stage predictor
  sed "s#^set Output directory.*#set Output directory = $work/$1#" "$src/prm/default.prm" > "$work/$1.prm"
  cat >> "$work/$1.prm" <<PRM
subsection Nonlinear solver
  set Predictor = $2
end
subsection Stage inflate
  set Number of steps = 8
  set Predictor = $3
end
PRM
  timeout 300 "$evar" "$work/$1.prm" > "$work/$1.log" 2>&1
  rc=$?
  [ $rc -eq 0 ] || { cat "$work/$1.log"; echo "FAIL: evar ($1) exited with $rc"; exit 1; }
}
run constant constant default
run linear linear default
run override linear constant
/usr/bin/python3 - "$work" <<'PY'
import csv, sys
work = sys.argv[1]
def steps(name):
    with open(f"{work}/{name}/history.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] == "inflate"]
    return [(int(r["newton_iterations"]), float(r["max_displacement"])) for r in rows]
c, l, o = steps("constant"), steps("linear"), steps("override")
print("step  Newton (constant, linear)  max |u| (constant, linear) mm")
for i, (a, b) in enumerate(zip(c, l)):
    print(f"{i + 1:4d}  {a[0]:3d} {b[0]:3d}  {a[1]:.12f} {b[1]:.12f}")
ok = True
if len(c) != 8 or len(l) != 8:
    print("FAIL: expected 8 steps each"); sys.exit(1)
umax = max(abs(a[1]) for a in c)
du = max(abs(a[1] - b[1]) for a, b in zip(c, l))
print(f"max |u| differs by at most {du:.3e} mm (of {umax:.3f} mm)")
if du > 1e-7 * umax:
    print("FAIL: the linear predictor changed the solution"); ok = False
if c[0][0] != l[0][0]:
    print("FAIL: the first step has no motion to extrapolate; its Newton count must not change"); ok = False
nc, nl = sum(a[0] for a in c[1:]), sum(b[0] for b in l[1:])
print(f"Newton iterations of steps 2-8: constant {nc}, linear {nl}")
if not nl < nc:
    print("FAIL: the linear predictor saved no Newton iteration"); ok = False
if [a[0] for a in o] != [a[0] for a in c] or max(abs(a[1] - b[1]) for a, b in zip(c, o)) > 0:
    print("FAIL: 'Stage inflate/Predictor = constant' did not override the global 'linear'"); ok = False
sys.exit(0 if ok else 1)
PY
