#!/usr/bin/env bash
# Weak scaling: the vessel of prm/vessel_prestress.prm (wall and ILT, F-bar,
# AMG-GMRES) inflated to 80 mmHg in 2 load steps (an equilibrium stage, so
# every size takes the same algorithm), with the axial element size halved
# for each doubling of the ranks: 1, 2 and 4 ranks at about 17,000 dofs per
# rank. On a machine with fewer cores than 4 the 4-rank run is
# oversubscribed (its wall time then measures the cores, not the code); what
# weak scaling must show there too is the memory per rank (no array of global
# size) and the linear iterations (an optimal preconditioner keeps them
# flat). Benchmarks measure: nothing here asserts.
#   benchmarks/weak_scaling.sh [BUILD_DIR] [OUT.csv]
set -eu
here="$(cd "$(dirname "$0")" && pwd)"; root="$(dirname "$here")"
build="${1:-$root/build}"; out="${2:-weak_scaling.csv}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "ranks,dofs,dofs_per_rank,newton_iterations,linear_iterations,wall_s,assembly_s,linear_setup_s,linear_solve_s,peak_memory_rank_mb,peak_memory_mean_mb,mpirun_wall_s" > "$out"
for spec in "1 2.5" "2 1.25" "4 0.625"; do
  set -- $spec; np=$1; h=$2
  /usr/bin/python3 - "$root/prm/vessel_prestress.prm" "$work/case_$np.prm" "$work/out_$np" "$h" <<'PY'
import re, sys
src, dst, outdir, h = sys.argv[1:]
s = open(src).read()
s = re.sub(r"set Output directory.*", "set Output directory = " + outdir, s)
s = re.sub(r"set Axial element size\s*=.*", "set Axial element size = " + h, s)
s = s[:s.index("subsection Stage prestress")]
s += "subsection Stage prestress\n  set Type = equilibrium\n  set End time = 1\n  set Number of steps = 2\nend\n"
open(dst, "w").write(s)
PY
  start=$(/usr/bin/python3 -c 'import time; print(time.time())')
  mpirun -np "$np" --oversubscribe "$build/bin/evar" "$work/case_$np.prm" > "$work/log_$np" 2>&1 ||
    { cat "$work/log_$np"; echo "weak_scaling: evar on $np ranks failed"; exit 1; }
  elapsed=$(/usr/bin/python3 -c "import time; print(time.time() - $start)")
  /usr/bin/python3 - "$work/out_$np/timing.csv" "$work/log_$np" "$np" "$elapsed" >> "$out" <<'PY'
import csv, re, sys
timing, log, np, elapsed = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
rows = [r for r in csv.DictReader(open(timing)) if r["stage"] != "setup"]
dofs = int(re.search(r"(\d+) dofs", open(log).read()).group(1))
S = lambda k: sum(float(r[k]) for r in rows)
M = lambda k: max(float(r[k]) for r in rows)
print(f"{np},{dofs},{dofs // np},{S('newton_iterations'):.0f},{S('linear_iterations'):.0f},"
      f"{S('wall'):.1f},{S('assembly'):.1f},{S('linear_setup'):.1f},{S('linear_solve'):.1f},"
      f"{M('peak_memory_max_mb'):.0f},{M('peak_memory_sum_mb') / np:.0f},{elapsed:.1f}")
PY
done
{ echo "# $(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u +%F)"; cat "$out"; } | { column -t -s, 2>/dev/null || cat; }
