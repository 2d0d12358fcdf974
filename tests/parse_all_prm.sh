#!/usr/bin/env bash
# Every prm/*.prm parses with the application named on its "# evar-app:" line
# (default evar) run as "<app> --parse-only file", or with the one on its
# "# evar-parse-only:" line.
set -u
bindir="$1"; prmdir="$2"
status=0; count=0
for f in "$prmdir"/*.prm; do
  app=$(sed -n 's/^# *evar-app: *\([A-Za-z0-9_]*\).*/\1/p' "$f" | head -n 1)
  app=${app:-evar}
  # A case whose input files are generated (prm/patient_example.prm) names
  # the application that checks it without them ('# evar-parse-only:').
  check=$(sed -n 's/^# *evar-parse-only: *\([A-Za-z0-9_]*\).*/\1/p' "$f" | head -n 1)
  app=${check:-$app}
  if "$bindir/$app" --parse-only "$f" > /tmp/parse_all_prm.$$ 2>&1; then
    echo "ok   $app $f"
  else
    echo "FAIL $app $f"; cat /tmp/parse_all_prm.$$; status=1
  fi
  count=$((count + 1))
done
rm -f /tmp/parse_all_prm.$$
[ "$count" -gt 0 ] || { echo "no prm files found in $prmdir"; exit 1; }
exit $status
