#!/usr/bin/env bash
# legato-estimate on a recorded simulator log (docs/offline.md): the report and its files, the
# summary, and each kind of bad input refused with a message naming where, counted, with the
# documented exit code (1 usage, 2 config or dataset, 3 no estimate) and never a crash.
set -u
BIN=${LEGATO_BIN:?}
SRC=${LEGATO_SOURCE_DIR:?}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
EST="$BIN/legato-estimate"
CFG="$SRC/config/hyq.yaml"

"$BIN/legato-sim" record --scenario exp1 --duration 20 --imu fog --no-camera --no-lidar \
  --out "$TMP/rec" >/dev/null || { echo "FAIL: legato-sim record"; exit 1; }

# 1. The report, from a terminal-less run: no progress line, the summary on stdout.
"$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/out" --no-plots >"$TMP/stdout" 2>"$TMP/stderr"
rc=$?
[ "$rc" -eq 0 ] || fail "exit $rc on a good recording: $(cat "$TMP/stderr")"
for f in estimate.tum report.md results.json dataset/estimate.tum dataset/ground_truth.tum \
         dataset/ddt_windows.csv; do
  [ -s "$TMP/out/$f" ] || fail "$f missing or empty"
done
grep -q "IMU: 20000 rows, 20000 used" "$TMP/stdout" || fail "summary: IMU rows ($(head -3 "$TMP/stdout"))"
grep -q "joints: 20000 rows, 20000 used" "$TMP/stdout" || fail "summary: joint rows"
grep -q "^start-up: standing window done at +2.0" "$TMP/stdout" || fail "summary: start-up"
grep -q "contact (share of running ticks in stance" "$TMP/stdout" || fail "summary: contact"
grep -q "x real time" "$TMP/stdout" || fail "summary: real-time factor"
grep -q "DDT eq. 10, XYZ" "$TMP/out/report.md" || fail "report.md: DDT"
grep -q "% of the IMU stream" "$TMP/stderr" && fail "progress printed although stderr is no terminal"
# Every tick the estimator ran is a TUM row: 20 s at 1 kHz less the 2 s standing window.
rows=$(grep -vc '^#' "$TMP/out/estimate.tum")
[ "$rows" -ge 17900 ] && [ "$rows" -le 18000 ] || fail "estimate.tum has $rows rows"
"$PYTHON" - "$TMP/out/results.json" <<'PY' || fail "results.json"
import json, math, sys
r = json.load(open(sys.argv[1]))
run = r["runs"][0]
assert r["paper_reference"] is False and run["config"] == "imu-lo" and run["dir"] == "dataset"
for k in ("ate_m", "distance_m", "yaw_drift_deg_per_s", "end_point_drift_cm_per_m",
          "realtime_factor"):
    assert math.isfinite(run[k]), k
assert 0 < run["ddt_cm_per_m"]["xyz"] < 20, run["ddt_cm_per_m"]
assert run["samples"]["imu_used"] == 20000 and run["refused"]["malformed"] == 0
assert run["realtime_factor"] > 20, run["realtime_factor"]
PY
# The same inputs give the same online estimate, bit for bit.
"$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/out2" --no-plots --quiet >/dev/null 2>&1
cmp -s "$TMP/out/estimate.tum" "$TMP/out2/estimate.tum" || fail "two runs differ"
# Plots: the four PNGs of plot_run.py (when Debian's matplotlib is there).
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/plots" --quiet >/dev/null 2>&1
  for p in top_view height_over_time error_over_time ddt_histogram; do
    [ "$(head -c 4 "$TMP/plots/$p.png" 2>/dev/null | od -An -tx1 | tr -d ' ')" = "89504e47" ] ||
      fail "$p.png not drawn"
  done
fi
# --no-truth: only the online estimate.
"$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/nt" --no-truth >/dev/null 2>&1 ||
  fail "--no-truth"
[ -s "$TMP/nt/estimate.tum" ] && [ ! -e "$TMP/nt/report.md" ] || fail "--no-truth wrote a report"

expect() {  # expect CODE PATTERN DESCRIPTION -- command...
  local code=$1 pattern=$2 what=$3
  shift 4
  "$@" >"$TMP/o" 2>"$TMP/e"
  local rc=$?
  [ "$rc" -eq "$code" ] || { fail "$what: exit $rc, expected $code ($(tail -2 "$TMP/e"))"; return; }
  grep -q -- "$pattern" "$TMP/e" "$TMP/o" || fail "$what: no '$pattern' in: $(tail -3 "$TMP/e")"
}
bad() {  # bad NAME: a copy of the recording to spoil
  rm -rf "$TMP/$1"
  mkdir "$TMP/$1"
  cp "$TMP/rec/dataset.yaml" "$TMP/rec/imu.csv" "$TMP/rec/joints.csv" "$TMP/rec/ground_truth.csv" \
     "$TMP/$1/"
  echo "$TMP/$1"
}

# 2. Rows refused with file:line and counted; the run goes on.
d=$(bad rows)
sed -i '5000s/^\([0-9]*\),[^,]*,/\1,nan,/' "$d/imu.csv"             # NaN
sed -i '6000s/,[^,]*$//' "$d/imu.csv"                                # a field short
sed -i '7000s/^[0-9]*/1000000/' "$d/joints.csv"                      # time goes back
sed -i '8000s/,[^,]*,/,1.0.0,/' "$d/joints.csv"                      # not a number
expect 0 "imu.csv:5000: a NaN" "NaN IMU row" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/o1" --no-plots
grep -q "imu.csv:6000: 6 fields, the header has 7" "$TMP/e" || fail "short row not reported"
grep -q "joints.csv:7000: time 1000000 ns is not after" "$TMP/e" || fail "time going back not reported"
grep -q "joints.csv:8000: column .*'1.0.0' is not a number" "$TMP/e" || fail "malformed joint row"
grep -q "refused rows: 4 (malformed 2, NaN or infinite 1, time not increasing 1)" "$TMP/o" ||
  fail "refusal counts: $(grep refused "$TMP/o")"

# 3. A dataset that cannot be used: exit 2 and what is missing.
expect 2 "not a legato dataset (no dataset.yaml" "no dataset" -- "$EST" --config "$CFG" --dataset "$TMP" --out "$TMP/o2"
expect 2 "not a directory" "missing folder" -- "$EST" --config "$CFG" --dataset "$TMP/none" --out "$TMP/o2"
d=$(bad nojoint)
sed -i '1s/LF_1_q/LF_1_angle/' "$d/joints.csv"
expect 2 "joints.csv:1: no column for the config's joint HFE of leg LF" "unknown joint" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/o3"
d=$(bad noimu)
rm "$d/imu.csv"
expect 2 "imu.csv: cannot open" "no imu.csv" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/o4"
d=$(bad version)
sed -i 's/^format_version: .*/format_version: 9/' "$d/dataset.yaml"
expect 2 "format_version: must be 1 or 2" "format version" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/o5"
expect 2 "hyq_missing.yaml" "missing config" -- "$EST" --config "$TMP/hyq_missing.yaml" --dataset "$TMP/rec" --out "$TMP/o6"
sed 's/^  max_dt_s: 0.05 /  max_dt_s: -1 /' "$CFG" >"$TMP/bad.yaml"
expect 2 "bad.yaml:[0-9]*: estimator.max_dt_s" "bad config value" -- "$EST" --config "$TMP/bad.yaml" --dataset "$TMP/rec" --out "$TMP/o7"
d=$(bad truth)
expect 2 "nothing.tum: cannot open" "missing truth" -- "$EST" --config "$CFG" --dataset "$d" --truth "$TMP/nothing.tum" --out "$TMP/o8"

# 4. No estimate: an IMU that is never still (the standing window never completes): exit 3.
d=$(bad shaking)
awk -F, 'BEGIN{OFS=","} NR>1{$5 = $5 + ((NR % 2) ? 2 : -2)} {print}' "$TMP/rec/imu.csv" >"$d/imu.csv"
expect 3 "no estimate: the estimator never started" "never still" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/o9"
grep -q "start-up: the estimator never started" "$TMP/o" || fail "summary lacks the start-up reason"

# 5. Usage.
expect 1 "required" "no arguments" -- "$EST"
expect 1 "not a positive number" "bad budget" -- "$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/o" --refilter-budget x
expect 1 "unknown argument" "unknown flag" -- "$EST" --frobnicate

if [ "$fails" -ne 0 ]; then
  echo "test_estimate_cli: $fails failure(s)"
  exit 1
fi
echo "test_estimate_cli: OK"
