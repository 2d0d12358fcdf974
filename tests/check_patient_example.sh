#!/usr/bin/env bash
# prm/patient_example.prm runs end to end: scripts/make_patient_example.sh
# writes its input files (from prm/paper.prm), evar_mesh meshes the vessel
# from them on 2 ranks, and mesh_stats.csv shows the reference case's
# geometry (METHOD 5: neck lumen 22.5 mm, outer diameter 48 mm, wall 1.5 mm;
# 2 %, as the round trip test) and well-shaped cells.
# Usage: check_patient_example.sh <build dir> <source dir> <work dir> <mpiexec>
set -euo pipefail
build="$1"; src="$2"; work="$3"; mpiexec="$4"
rm -rf "$work"; mkdir -p "$work"
"$src/scripts/make_patient_example.sh" "$build" "$work/patient_example"
sed "s|^set Output directory.*|set Output directory = $work/output|" "$src/prm/patient_example.prm" \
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
