#!/usr/bin/env bash
# Parameter studies of the EVAR run (issue 13; doc/report.md):
#
#   scripts/study.sh <study> [base.prm]
#
# study: oversizing | predeformation | free_sg | all
#   oversizing      continuation from 10 % to 30 % oversizing (one run, cont)
#                   and direct runs with the SG generated at 10, 20, 30 %
#                   (direct_10, direct_20, direct_30; their continuation has
#                   nothing left to change)
#   predeformation  direct runs at 10 % with the stent predeformed by 15 % and
#                   without predeformation (pre_15, pre_0)
#   free_sg         prestress + predeformation only (the free SG on the very
#                   soft spring of the predeformation stage) at 0, 5, 10, 15,
#                   20 % predeformation (pre_00 ... pre_20)
# base.prm: the case the studies change (default prm/sg_in_tube.prm; the
#   full demo prm/evar_demo.prm works the same once its deployment finishes).
#   Its stages must be named as in the EVAR prm files: prestress,
#   predeformation, ..., continuation.
#
# Each run is a generated parameter file <out>/<study>/<run>/case.prm that
# includes the base (absolute path), then prm/studies/observers.prm and the
# study's prm/studies/<study>_*.prm (or the base's own version of such a file,
# prm/studies/<base name>/<file>, where there is one), then sets what this run changes (the SG's
# nominal diameter D = (1 + oversizing) D_Ao, the final oversizing,
# the predeformation). It runs as
#   cd <out>/<study> && evar <run>/case.prm      (Output directory = <run>)
# one run at a time, on 1 rank unless EVAR_NP > 1 (mpirun). <out>/<study>/
# study.json lists the runs, their parameters, exit status and wall time; a
# run whose case.prm is unchanged and that finished with status 0 is not run
# again (STUDY_FORCE=1 runs it anyway), and a run whose case equals one that
# already ran under <out> (e.g. oversizing/direct_10 and predeformation/pre_15)
# gets a copy of that output. Then: scripts/report.py <out>.
#
# Environment:
#   STUDY_OUTPUT      output folder (default output/studies/<base name>)
#   EVAR_BIN          the evar binary (default ${EVAR_BUILD_DIR:-build}/bin/evar)
#   EVAR_NP           MPI ranks (default 1: no mpirun)
#   STUDY_D_AO        lumen diameter D_Ao (mm) the oversizing refers to
#                     (default: the base's 'Tube vessel' or 'Synthetic AAA'
#                     'Lumen diameter', by its 'Geometry/Vessel source')
#   STUDY_OVERSIZING  oversizing levels (default "0.10 0.20 0.30"): the
#                     continuation runs from the first to the last, the
#                     direct runs at each
#   STUDY_DIRECT_LEVELS        oversizings of the direct runs (default: STUDY_OVERSIZING)
#   STUDY_CONT_STEPS  continuation steps (default 8: 2.5 % each for 10-30 %; an
#                     even number puts a step on 20 %; on the tube a 5 % step
#                     inverts a graft element and is cut back)
#   STUDY_PREDEFORMATION       predeformation of the predeformation study's
#                              "with" run (default: the base's, 0.15)
#   STUDY_PREDEFORMATION_OVERSIZING  oversizing of the predeformation study
#                              (default: the first of STUDY_OVERSIZING)
#   STUDY_FREE_SG_LEVELS       free_sg predeformations (default "0 0.05 0.10 0.15 0.20")
#   STUDY_DRY_RUN=1   write (and parse-check) the prm files, run nothing
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'
  exit "${1:-2}"
}
[ $# -ge 1 ] || usage
case "$1" in -h | --help) usage 0 ;; esac
study="$1"
base="${2:-$here/prm/sg_in_tube.prm}"
[ -f "$base" ] || { echo "study: no base parameter file '$base'" >&2; exit 2; }
base="$(cd "$(dirname "$base")" && pwd)/$(basename "$base")"
case "$base" in *'#'*) echo "study: the base path '$base' contains '#', which ends a prm line" >&2; exit 2 ;; esac
evar="${EVAR_BIN:-${EVAR_BUILD_DIR:-$here/build}/bin/evar}"
out="${STUDY_OUTPUT:-output/studies/$(basename "$base" .prm)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
studies_prm="$here/prm/studies"
dry="${STUDY_DRY_RUN:-0}"
if [ "$dry" != 1 ] && [ ! -x "$evar" ]; then
  echo "study: no evar binary at '$evar' (build it: scripts/build.sh, or set EVAR_BIN / EVAR_BUILD_DIR)" >&2
  exit 2
fi

# --- the base's values ------------------------------------------------------
# Flatten a prm file (following 'include', relative to the current directory
# as deal.II does) into lines "subsection/.../entry=value"; later lines win.
flatten() {
  local file="$1" line
  while IFS= read -r line || [ -n "$line" ]; do
    line="${line%%#*}"
    line="$(echo "$line" | sed 's/^[[:space:]]*//; s/[[:space:]]*$//')"
    case "$line" in
      include\ * | INCLUDE\ *) flatten "$(echo "${line#* }" | sed 's/^[[:space:]]*//')" ;;
      *) [ -n "$line" ] && printf '%s\n' "$line" ;;
    esac
  done < "$file"
}
base_values="$(flatten "$base" | awk '
  function trim(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }
  /^subsection / { path[++d] = trim(substr($0, 12)); next }
  $0 == "end" { d--; next }
  /^set / { kv = substr($0, 5); i = index(kv, "="); p = "";
            for (j = 1; j <= d; j++) p = p path[j] "/";
            print p trim(substr(kv, 1, i - 1)) "=" trim(substr(kv, i + 1)) }')"
# value <path> <default>: the base's last setting of an entry, else the default.
value() {
  local v
  v="$(printf '%s\n' "$base_values" | awk -v k="$1" 'index($0, k "=") == 1 { v = substr($0, length(k) + 2) } END { print v }')"
  printf '%s' "${v:-$2}"
}
calc() { awk "BEGIN { printf \"%.10g\", $1 }"; }

source_kind="$(value 'Geometry/Vessel source' synthetic)"
case "$source_kind" in
  tube) d_ao_default="$(value 'Tube vessel/Lumen diameter' 22.5)" ;;
  synthetic) d_ao_default="$(value 'Synthetic AAA/Lumen diameter' 22.5)" ;;
  *) d_ao_default="" ;;
esac
d_ao="${STUDY_D_AO:-$d_ao_default}"
[ -n "$d_ao" ] || { echo "study: the base's vessel source is '$source_kind': give STUDY_D_AO (mm)" >&2; exit 2; }
levels=(${STUDY_OVERSIZING:-0.10 0.20 0.30})
direct_levels=(${STUDY_DIRECT_LEVELS:-${levels[*]}})
cont_steps="${STUDY_CONT_STEPS:-8}"
predeformation="${STUDY_PREDEFORMATION:-$(value 'Stage predeformation/Predeformation' 0.15)}"
free_levels=(${STUDY_FREE_SG_LEVELS:-0 0.05 0.10 0.15 0.20})
nominal_base="$(value 'Stent-graft/Nominal diameter' 25)"

# In a tube the model's landing regions span the whole tube past the inlet
# (both the same); the studies take the landing zones the continuation stage
# checks instead: 'Landing zone lengths' from the SG's proximal end (at the
# tube's 'Inlet length', where the placement lands it) and from its distal end.
landing_block=""
if [ "$source_kind" = tube ]; then
  inlet="$(value 'Tube vessel/Inlet length' 10)"
  sg_length="$(value 'Stent-graft/Length' 102.5)"
  zones="$(value 'Stage continuation/Landing zone lengths' '20, 20')"
  lp="$(echo "$zones" | cut -d, -f1 | tr -d ' ')"
  ld="$(echo "$zones" | cut -d, -f2 | tr -d ' ')"
  p0="$inlet"; p1="$(calc "$inlet + $lp")"; d1="$(calc "$inlet + $sg_length")"; d0="$(calc "$d1 - $ld")"
  landing_block="# Tube: landing zones of the continuation stage (s along the vessel centreline, mm).
subsection Step observer vessel stress
  set Regions = proximal_landing: $p0, $p1; distal_landing: $d0, $d1
end
subsection Step observer vessel slices
  set Slices = proximal_landing: $(calc "0.5 * ($p0 + $p1)"); distal_landing: $(calc "0.5 * ($d0 + $d1)")
end"
fi

# --- one run -------------------------------------------------------------------
# The case without the lines that name its folder.
canonical() { grep -v -e '^set Output directory' -e '^# Generated by' -e '^# Run as' "$1"; }
# find_twin <run dir>: another run folder under $out with the same case that finished with status 0.
find_twin() {
  local dir="$1" other
  for other in "$out"/*/*/; do
    other="${other%/}"
    [ "$other" != "$dir" ] && [ -f "$other/case.prm" ] && [ -f "$other/status" ] && [ ! -f "$other/copied_from" ] ||
      continue
    [ "$(cut -d' ' -f1 "$other/status")" = 0 ] || continue
    if cmp -s <(canonical "$dir/case.prm") <(canonical "$other/case.prm"); then
      echo "$other"
      return
    fi
  done
}

# run_case <study> <run> <kind> <oversizing|""> <predeformation|""> <prm files...> -- <extra prm text>
runs_json=""
failed=()
keep_stages=""   # non-empty: the run keeps only these stages of the base (a copy, not an include)
run_case() {
  local st="$1" name="$2" kind="$3" os="$4" pre="$5"
  shift 5
  local includes=() extra=""
  while [ $# -gt 0 ]; do
    if [ "$1" = -- ]; then extra="$2"; break; fi
    includes+=("$1"); shift
  done
  local dir="$out/$st/$name"
  mkdir -p "$dir"
  local prm="$dir/case.prm.new"
  {
    echo "# evar-app: evar"
    echo "# Generated by scripts/study.sh $st (run $name) from $base; D_Ao = $d_ao mm."
    echo "# Run as: cd $out/$st && evar $name/case.prm"
    if [ -n "$keep_stages" ]; then
      # deal.II refuses the subsection of a stage that 'Stages' does not list:
      # a copy of the base without the other stages' subsections.
      echo "# The base with includes expanded, comments dropped and only the subsections of the stages"
      echo "# $keep_stages (set Stages below):"
      flatten "$base" | awk -v keep="$keep_stages" '
        BEGIN { n = split(keep, k, /, */); for (i = 1; i <= n; i++) want["Stage " k[i]] = 1 }
        /^subsection / { d++; name = substr($0, 12); sub(/^[ \t]+/, "", name); sub(/[ \t]+$/, "", name)
                         if (d == 1 && name ~ /^Stage / && !(name in want)) skip = 1 }
        { if (!skip) print }
        $0 == "end" { d--; if (d == 0) skip = 0 }'
      echo "set Stages = $keep_stages"
    else
      echo "include $base"
    fi
    for f in "${includes[@]}"; do
      # A base may bring its own version of a study file:
      # prm/studies/<base name>/<file> (e.g. the demo's direct runs keep its
      # deployment settings, tuned for the AAA, where the tube's need others).
      if [ -f "$studies_prm/$(basename "$base" .prm)/$f" ]; then
        echo "include $studies_prm/$(basename "$base" .prm)/$f"
      else
        echo "include $studies_prm/$f"
      fi
    done
    echo "set Output directory = $name"
    [ -n "$landing_block" ] && printf '%s\n' "$landing_block"
    [ -n "$extra" ] && printf '%s\n' "$extra"
  } > "$prm"
  local status="" wall="" skipped=false
  if [ -f "$dir/case.prm" ] && cmp -s "$prm" "$dir/case.prm" && [ -f "$dir/status" ] &&
     [ "$(cut -d' ' -f1 "$dir/status")" = 0 ] && [ "${STUDY_FORCE:-0}" != 1 ] && [ "$dry" != 1 ]; then
    rm "$prm"
    read -r status wall < "$dir/status"
    skipped=true
    echo "study: $st/$name is up to date (status 0, ${wall} s); STUDY_FORCE=1 runs it again"
  else
    mv "$prm" "$dir/case.prm"
    rm -f "$dir/status"
    if [ -x "$evar" ]; then
      (cd "$out/$st" && "$evar" --parse-only "$name/case.prm" > "$dir/parse.log" 2>&1) ||
        { echo "study: $st/$name/case.prm does not parse:" >&2; cat "$dir/parse.log" >&2; exit 1; }
    fi
    local twin
    twin="$(find_twin "$dir")"
    if [ "$dry" = 1 ]; then
      echo "study: wrote $dir/case.prm (dry run)"
      status=""; wall=""
    elif [ -n "$twin" ]; then
      # The same case (but its output directory) has run: copy its output.
      find "$dir" -mindepth 1 -maxdepth 1 ! -name case.prm ! -name parse.log -exec rm -rf {} +
      (cd "$twin" && find . -mindepth 1 -maxdepth 1 ! -name case.prm ! -name parse.log ! -name status \
         ! -name copied_from -exec cp -a {} "$dir/" \;)
      read -r status wall < "$twin/status"
      echo "$status $wall" > "$dir/status"
      echo "$twin" > "$dir/copied_from"
      skipped=true
      echo "study: $st/$name is the same case as $twin (status 0): output copied, not run again"
    else
      # Stale output of an earlier run of this folder would mix into the report.
      find "$dir" -mindepth 1 -maxdepth 1 ! -name case.prm ! -name parse.log -exec rm -rf {} +
      echo "study: running $st/$name ($kind${os:+, oversizing $os}${pre:+, predeformation $pre}) ..."
      local t0 t1 cmd=("$evar")
      if [ "${EVAR_NP:-1}" -gt 1 ]; then
        export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
        cmd=(mpirun -np "$EVAR_NP" --oversubscribe "$evar")
      fi
      t0="$(date +%s.%N)"
      set +e
      (cd "$out/$st" && "${cmd[@]}" "$name/case.prm") > "$dir/evar.log" 2>&1
      status=$?
      set -e
      t1="$(date +%s.%N)"
      wall="$(calc "$t1 - $t0")"
      echo "$status $wall" > "$dir/status"
      if [ "$status" -eq 0 ]; then
        echo "study: $st/$name done in ${wall} s"
      else
        failed+=("$st/$name")
        echo "study: $st/$name FAILED (exit status $status after ${wall} s); last lines of $dir/evar.log:" >&2
        tail -n 15 "$dir/evar.log" >&2
      fi
    fi
  fi
  runs_json+="${runs_json:+,
}    {\"name\": \"$name\", \"kind\": \"$kind\", \"oversizing\": ${os:-null}, \"predeformation\": ${pre:-null}, \"status\": ${status:-null}, \"wall_time_s\": ${wall:-null}, \"reused\": $skipped}"
}

write_study_json() {
  local st="$1" extra="$2"
  cat > "$out/$st/study.json" << EOF
{
  "study": "$st",
  "base": "$base",
  "vessel_source": "$source_kind",
  "D_Ao_mm": $d_ao,
  "dry_run": $([ "$dry" = 1 ] && echo true || echo false),
$extra
  "runs": [
$runs_json
  ]
}
EOF
  runs_json=""
  echo "study: wrote $out/$st/study.json"
}

# --- the studies ------------------------------------------------------------
study_oversizing() {
  local first="${levels[0]}" last="${levels[${#levels[@]} - 1]}" o
  run_case oversizing cont continuation "$first" "$predeformation" observers.prm oversizing_continuation.prm -- \
"subsection Stent-graft
  set Nominal diameter = $(calc "(1 + $first) * $d_ao")
end
subsection Stage predeformation
  set Predeformation = $predeformation
end
subsection Stage continuation
  set Vessel diameter  = $d_ao
  set Final oversizing = $last
  set Number of steps  = $cont_steps
end"
  for o in "${direct_levels[@]}"; do
    run_case oversizing "direct_$(calc "100 * $o")" direct "$o" "$predeformation" observers.prm direct.prm -- \
"$(direct_settings "$o" "$predeformation")"
  done
  write_study_json oversizing "  \"levels\": [$(IFS=,; echo "${levels[*]}")],
  \"continuation_steps\": $cont_steps,"
}

# The settings of a direct run: the SG built at oversizing $1, predeformation $2.
direct_settings() {
  echo "subsection Stent-graft
  set Nominal diameter = $(calc "(1 + $1) * $d_ao")
end
subsection Stage predeformation
  set Predeformation = $2
end
subsection Stage continuation
  set Vessel diameter  = $d_ao
  set Final oversizing = $1
end"
}

study_predeformation() {
  local o="${STUDY_PREDEFORMATION_OVERSIZING:-${levels[0]}}" p
  for p in "$predeformation" 0; do
    run_case predeformation "pre_$(calc "100 * $p")" direct "$o" "$p" observers.prm direct.prm -- \
"$(direct_settings "$o" "$p")"
  done
  write_study_json predeformation "  \"oversizing\": $o,"
}

study_free_sg() {
  local p
  keep_stages="prestress, predeformation"
  for p in "${free_levels[@]}"; do
    run_case free_sg "pre_$(printf '%02d' "$(calc "100 * $p")")" free_sg "" "$p" observers.prm free_sg.prm -- \
"subsection Stage predeformation
  set Predeformation = $p
end"
  done
  keep_stages=""
  write_study_json free_sg "  \"nominal_diameter_mm\": $nominal_base,"
}

case "$study" in
  oversizing) study_oversizing ;;
  predeformation) study_predeformation ;;
  free_sg) study_free_sg ;;
  all) study_oversizing; study_predeformation; study_free_sg ;;
  *) echo "study: unknown study '$study' (oversizing, predeformation, free_sg, all)" >&2; exit 2 ;;
esac
echo "study: output in $out; report: /usr/bin/python3 $here/scripts/report.py $out"
if [ ${#failed[@]} -gt 0 ]; then
  echo "study: ${#failed[@]} run(s) failed: ${failed[*]} (the report shows what they wrote)" >&2
  exit 1
fi
