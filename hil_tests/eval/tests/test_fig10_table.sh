#!/usr/bin/env bash
# Test for hil_tests/eval/fig10_table.py: two logs of synthetic results.json (log3 trotting, log1
# crawling), three missing; checks the table's figures, the paper's beside them, the missing logs
# listed as not run, the PNG, and exit code 2 without logs or on a malformed file.
# Exit 77 (skip) without matplotlib.
set -u
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SCRIPT="$HERE/../fig10_table.py"
PY="${PYTHON:-/usr/bin/python3}"
"$PY" -c 'import matplotlib' 2>/dev/null || { echo "test_fig10_table: SKIP: no matplotlib"; exit 77; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "test_fig10_table: FAIL: $*"; exit 1; }

run() {  # run CONFIG EQ11_M CORRECTION_M
  printf '{"config":"%s","imu":"fog","eq11":{"translation_median_m":%s},"correction_magnitude_m":%s}' "$1" "$2" "$3"
}
mkdir -p "$TMP/out/log3" "$TMP/out/log1"
printf '{"scenario":"log3","duration_s":313,"runs":[%s,%s,%s]}\n' "$(run imu-lo 1.091 null)" \
  "$(run imu-lo-aicp 0.0491 0.0123)" "$(run imu-lo-vo-aicp 0.0325 0.0042)" > "$TMP/out/log3/results.json"
printf '{"scenario":"log1","duration_s":869,"runs":[%s,%s]}\n' "$(run imu-lo 0.5 null)" \
  "$(run imu-lo-aicp 0.031 0.0029)" > "$TMP/out/log1/results.json"
"$PY" "$SCRIPT" "$TMP/out" > "$TMP/table.out" 2>&1 || fail "exit $?: $(cat "$TMP/table.out")"
cat "$TMP/table.out"
grep -qF "| log3 | trot | 313 | 109.1 | 4.9 (4.9) | 3.2 (3.2) | 12.3 / 4.2 |" "$TMP/table.out" \
  || fail "log3's row"
grep -qF "| log1 | crawl | 869 | 50.0 | 3.1 (3.0) | — (3.0) | 2.9 / — |" "$TMP/table.out" \
  || fail "log1's row (no IMU-LO-VO-AICP run)"
grep -qF "| log2 | crawl | not run |" "$TMP/table.out" || fail "log2 not listed as not run"
cmp -s "$TMP/out/fig10.md" <(tail -n +1 "$TMP/table.out") || fail "fig10.md differs from the output"
head -c 8 "$TMP/out/fig10.png" | od -An -tx1 | grep -q "89 50 4e 47" || fail "fig10.png is not a PNG"

mkdir -p "$TMP/empty"
"$PY" "$SCRIPT" "$TMP/empty" > /dev/null 2>&1
[ $? = 2 ] || fail "no logs: expected exit 2"
echo '{"runs": [' > "$TMP/out/log3/results.json"
"$PY" "$SCRIPT" "$TMP/out" > "$TMP/bad.out" 2>&1
[ $? = 2 ] && grep -q "log3/results.json" "$TMP/bad.out" || fail "malformed: $(cat "$TMP/bad.out")"
echo "test_fig10_table: PASS"
