#!/usr/bin/env bash
# Every C++ source and header of the repository is formatted with its
# .clang-format (deal.II's style file) by clang-format-14; prints the files
# that are not and how to fix them.
# Usage: check_format.sh <source dir>
set -euo pipefail
cd "$1"
format=clang-format-14
command -v "$format" > /dev/null || { echo "$format not found (scripts/setup.sh installs it)"; exit 1; }
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o \( -name '*.cc' -o -name '*.h' \) -print | grep -v '/build')
fi
bad=()
for f in "${files[@]}"; do
  "$format" --style=file "$f" | cmp -s - "$f" || bad+=("$f")
done
echo "${#files[@]} files checked, ${#bad[@]} not formatted"
if [ "${#bad[@]}" -gt 0 ]; then
  printf '  %s\n' "${bad[@]}"
  echo "fix: $format -i --style=file <file> (deal.II's .clang-format)"
  exit 1
fi
