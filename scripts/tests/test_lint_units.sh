#!/usr/bin/env bash
# scripts/lint_units.py on a compile database made up here: the units it writes, their
# includes and source lists, and what it refuses.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
script="$here/../lint_units.py"
py="${PYTHON:-/usr/bin/python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir -p build src tools
touch src/a.cpp src/b.cpp src/c.cpp tools/main.cpp
fail() { echo "FAIL: $*" >&2; exit 1; }

# lib: a.cpp and b.cpp with one command, c.cpp with another define (a second unit of lib);
# main.cpp built by two executables with the same command (once is enough) and the library's
# b.cpp listed again by an executable with other flags.
entry() {  # directory-relative output, flags, file
  printf '{"directory": "%s/build", "file": "%s/%s", "command": "/usr/bin/c++ %s -o %s -c %s/%s"}' \
    "$work" "$work" "$3" "$2" "$1" "$work" "$3"
}
{
  echo '['
  entry "CMakeFiles/lib.dir/src/a.cpp.o" "-DX=1 -O2" src/a.cpp; echo ,
  entry "CMakeFiles/lib.dir/src/c.cpp.o" "-DX=2 -O2" src/c.cpp; echo ,
  entry "CMakeFiles/lib.dir/src/b.cpp.o" "-DX=1 -O2" src/b.cpp; echo ,
  entry "CMakeFiles/tool.dir/tools/main.cpp.o" "-DT -O2" tools/main.cpp; echo ,
  entry "CMakeFiles/tool-count.dir/tools/main.cpp.o" "-DT -O2" tools/main.cpp; echo ,
  entry "CMakeFiles/other.dir/src/b.cpp.o" "-DY -O2" src/b.cpp
  echo ']'
} >build/compile_commands.json

"$py" "$script" build out src/b.cpp src/a.cpp src/c.cpp tools/main.cpp >units.txt
[ "$(wc -l <units.txt)" = 4 ] || fail "expected 4 units, got: $(cat units.txt)"
for u in lib lib_2 tool other; do
  [ -f "out/$u.cpp" ] || fail "no unit out/$u.cpp"
done
# Sources in the order given on the command line, each once, with the include check silenced.
[ "$(cat out/lib.sources)" = "$(printf 'src/b.cpp\nsrc/a.cpp')" ] || fail "lib.sources: $(cat out/lib.sources)"
[ "$(cat out/lib_2.sources)" = "src/c.cpp" ] || fail "lib_2.sources: $(cat out/lib_2.sources)"
[ "$(cat out/tool.sources)" = "tools/main.cpp" ] || fail "tool.sources: $(cat out/tool.sources)"
[ "$(grep -c '#include' out/lib.cpp)" = 2 ] || fail "lib.cpp includes: $(cat out/lib.cpp)"
grep -q "^#include \"$work/src/b.cpp\"  // NOLINT(bugprone-suspicious-include)$" out/lib.cpp \
  || fail "lib.cpp: $(cat out/lib.cpp)"

# The database of the units: each unit compiled with its sources' flags, less -o and the source.
"$py" - "$work" <<'PY'
import json, sys
work = sys.argv[1]
units = {u["file"].rsplit("/", 1)[1]: u for u in json.load(open("out/compile_commands.json"))}
assert sorted(units) == ["lib.cpp", "lib_2.cpp", "other.cpp", "tool.cpp"], sorted(units)
lib = units["lib.cpp"]
assert lib["directory"] == work + "/build", lib
assert lib["arguments"] == ["/usr/bin/c++", "-DX=1", "-O2", "-c", work + "/out/lib.cpp"], lib
assert units["lib_2.cpp"]["arguments"][1] == "-DX=2", units["lib_2.cpp"]
assert units["other.cpp"]["arguments"][1] == "-DY", units["other.cpp"]
PY

# A source the database does not hold is refused, by name.
if "$py" "$script" build out2 src/a.cpp src/missing.cpp >/dev/null 2>err.txt; then
  fail "a source missing from the database was accepted"
fi
grep -q 'src/missing.cpp' err.txt || fail "the refusal does not name the source: $(cat err.txt)"
echo "test_lint_units: all checks passed"
