#!/usr/bin/env bash
# clang-format check and clang-tidy (configs at the top of the repo) on every tracked C++ source.
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.cpp' '*.hpp')
if ! clang-format --dry-run --Werror $files; then
  echo "lint: formatting differs from .clang-format (run 'make format')" >&2
  exit 1
fi
# Translation units of the libraries and tools (tests and benchmarks follow the same headers).
sources=$(git ls-files '*/src/*.cpp' '*/tools/*.cpp' '*/cli/*.cpp')
# One translation unit per target (scripts/lint_units.py): clang-tidy then parses and matches
# each target's headers (Eigen, PCL, OpenCV) once instead of once per source.
units_dir=build/release/lint_units
rm -rf "$units_dir"
units=$(/usr/bin/python3 scripts/lint_units.py build/release "$units_dir" $sources)

# Lints one unit. A unit with a compiler diagnostic is linted again source by source, and says
# so: the merge itself can cause one (two sources of a target declaring one name in their
# anonymous namespaces; a using-directive of one source reaching the next one's headers), and a
# diagnostic of a source itself shows there too.
lint_unit() {
  local unit=$1 out rc=0
  out=$(clang-tidy -p "$units_dir" --quiet "$unit" 2>&1) || rc=$?
  if grep -q '\[clang-diagnostic-' <<<"$out"; then
    echo "lint: $(basename "$unit" .cpp) has a compiler diagnostic as one unit; its sources one by one:"
    grep '\[clang-diagnostic-' <<<"$out" | head -3
    rc=0
    xargs -n 1 clang-tidy -p build/release --quiet <"${unit%.cpp}.sources" 2>&1 || rc=$?
    return $rc
  fi
  printf '%s\n' "$out"
  return $rc
}
export -f lint_unit
export units_dir
# clang-tidy reports "N warnings generated" for the system headers it silences; drop those lines.
# Two at a time (this machine has two cores), the largest units first; xargs exits non-zero if
# any unit has a finding.
printf '%s\n' $units | xargs -d '\n' wc -l | sort -rn | awk '$2 != "total" {print $2}' \
  | xargs -P "${LINT_JOBS:-2}" -n 1 bash -c 'lint_unit "$1"' _ 2>&1 \
  | { grep -v 'warnings generated\.$' || true; }
echo "lint: clang-format and clang-tidy clean"
