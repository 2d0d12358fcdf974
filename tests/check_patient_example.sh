#!/usr/bin/env bash
# prm/patient_example.prm end to end: scripts/make_patient_example.sh writes
# its input files (from prm/paper.prm), evar_mesh meshes the vessel from them
# on 2 ranks, and mesh_stats.csv shows the reference case's geometry
# (METHOD 5: neck lumen 22.5 mm, outer diameter 48 mm, wall 1.5 mm; 2 %, as
# the round trip test) and well-shaped cells; evar then checks the whole
# pipeline case (--parse-only: parameters, mesh, bodies, stages' set-up).
# With "pipeline" as fifth argument it runs the six stages on 2 ranks (a
# heavy test: about 6 minutes) and checks that the SG is free after
# deployment and that the continuation reached its last step.
# Usage: check_patient_example.sh <build dir> <source dir> <work dir> <mpiexec> [pipeline]
set -euo pipefail
build="$1"; src="$2"; work="$3"; mpiexec="$4"; mode="${5:-mesh}"
rm -rf "$work"; mkdir -p "$work"
"$src/scripts/make_patient_example.sh" "$build" "$work/patient_example"
# The copy lives in $work (its input files beside it); the case it includes
# stays in prm/.
sed -e "s|^set Output directory.*|set Output directory = $work/output|" \
    -e "s|^include \([^/].*\)|include $src/prm/\1|" "$src/prm/patient_example.prm" \
  > "$work/patient_example.prm"
"$mpiexec" -np 2 --oversubscribe "$build/bin/evar_mesh" "$work/patient_example.prm" > "$work/evar_mesh.log"
stats="$work/output/mesh_stats.csv"
[ -s "$stats" ] || { echo "no $stats"; cat "$work/evar_mesh.log"; exit 1; }
check() { # name expected relative_tolerance
  awk -F, -v n="$1" -v e="$2" -v t="$3" '$1 == n { found = 1; d = ($2 - e) / e; if (d < 0) d = -d;
    printf "%s = %s (expected %s, %.2f %%)\n", n, $2, e, 100 * d; if (d > t) bad = 1 }
    END { if (!found) { print "missing row " n; exit 1 } exit bad }' "$stats"
}
check lumen_diameter_neck_mm 22.5 0.02
check outer_diameter_max_mm 48 0.02
check wall_thickness_mm 1.5 0.02
awk -F, '$1 == "min_scaled_jacobian_wall" || $1 == "min_scaled_jacobian_ilt" { print; if ($2 < 0.2) bad = 1 }
  END { exit bad }' "$stats"
"$build/bin/evar" --parse-only "$work/patient_example.prm"
[ "$mode" = pipeline ] || exit 0

"$mpiexec" -np 2 --oversubscribe "$build/bin/evar" "$work/patient_example.prm" > "$work/evar.log" \
  || { tail -40 "$work/evar.log"; exit 1; }
results="$work/output/results.csv"
# After deployment no SG dof is constrained; the continuation ends at xi = 1.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  $c["stage"] == "deployment equilibrium" { deployed = 1; free = ($c["constrained_sg_dofs"] == 0)
    printf "after deployment: F_prox %s N, F_dist %s N, constrained SG dofs %s\n", $c["F_prox"], $c["F_dist"], $c["constrained_sg_dofs"] }
  $c["stage"] == "continuation" { last = $0; xi = $c["xi"]; os = $c["oversizing"]; fp = $c["F_prox"]; fd = $c["F_dist"] }
  END { printf "continuation end: xi %s, oversizing %s, F_prox %s N, F_dist %s N\n", xi, os, fp, fd
        exit !(deployed && free && xi == 1) }' "$results"
