#!/usr/bin/env bash
# legato-estimate on a recorded simulator log (docs/offline.md): the report and its files, the
# summary, and each kind of bad input refused with a message naming where, counted, with the
# documented exit code (1 usage, 2 config or dataset, 3 no estimate) and never a crash.
set -u
BIN=${LEGATO_BIN:?}
SRC=${LEGATO_SOURCE_DIR:?}
. "$(dirname "$0")/lib.sh"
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

bad() {  # bad NAME: a copy of the recording to spoil
  rm -rf "$TMP/$1"
  mkdir "$TMP/$1"
  cp "$TMP/rec/dataset.yaml" "$TMP/rec/imu.csv" "$TMP/rec/joints.csv" "$TMP/rec/ground_truth.csv" \
     "$TMP/$1/"
  echo "$TMP/$1"
}

# 2. Delayed corrections: VO windows of the true motion (2 s long, every second, reaching the
# estimator 167 ms after their end as on the robot) attached with the RT budget, and a row of an
# unknown source refused with its line.
d=$(bad corrections)
"$PYTHON" - "$TMP/rec/ground_truth.csv" "$d/corrections.csv" <<'PY' || fail "writing corrections.csv"
import csv, sys
import numpy as np
rows = list(csv.reader(open(sys.argv[1])))[1:]
t = np.array([int(r[0]) for r in rows])
p = np.array([[float(v) for v in r[1:4]] for r in rows])
q = np.array([[float(v) for v in r[4:8]] for r in rows])  # w x y z
def rot(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
def qmul(a, b):
    w1, x1, y1, z1 = a; w2, x2, y2, z2 = b
    return [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]
cov = [1e-4 if r == c and r < 3 else (1e-5 if r == c else 0.0) for r in range(6) for c in range(r, 6)]
with open(sys.argv[2], "w") as f:
    f.write("arrival_ns,source,t_start_ns,t_end_ns,tx,ty,tz,qw,qx,qy,qz," +
            ",".join(f"c{r}{c}" for r in range(6) for c in range(r, 6)) + "\n")
    for k in range(4000, len(t) - 2200, 1000):
        a, b = k, k + 2000
        d = rot(q[a]).T @ (p[b] - p[a])
        dq = qmul([q[a][0], -q[a][1], -q[a][2], -q[a][3]], q[b])
        f.write(",".join(str(v) for v in [t[b] + 167000000, "vo", t[a], t[b], *d, *dq, *cov]) + "\n")
        if k == 8000:
            f.write(",".join(str(v) for v in [t[b] + 167000000, "lidar", t[a], t[b], *d, *dq, *cov]) + "\n")
PY
expect 0 "corrections.csv:[0-9]*: source 'lidar' is neither vo nor aicp" "corrections" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/oc" --no-plots
grep -q "^corrections: 14 read (VO 14, AICP 0), 14 attached, 0 refused" "$TMP/o" ||
  fail "corrections summary: $(grep corrections "$TMP/o")"
grep -q "imu-lo-vo" "$TMP/o" || fail "the run is not named imu-lo-vo"
[ -s "$TMP/oc/dataset-imu-lo-vo/estimate.tum" ] || fail "no dataset-imu-lo-vo/ run folder"
"$PYTHON" - "$TMP/out/results.json" "$TMP/oc/results.json" <<'PY' || fail "VO windows did not lower the drift"
import json, sys
lo, vo = (json.load(open(f))["runs"][0] for f in sys.argv[1:])
print(f"ATE IMU-LO {lo['ate_m']:.4f} m, with the true VO windows {vo['ate_m']:.4f} m")
assert vo["config"] == "imu-lo-vo" and vo["ate_m"] < 0.8 * lo["ate_m"], (lo["ate_m"], vo["ate_m"])
PY

# 3. Rows refused with file:line and counted; the run goes on.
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

# 4. A dataset that cannot be used: exit 2 and what is missing.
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

# 5. No estimate: an IMU that is never still (the standing window never completes): exit 3.
d=$(bad shaking)
awk -F, 'BEGIN{OFS=","} NR>1{$5 = $5 + ((NR % 2) ? 2 : -2)} {print}' "$TMP/rec/imu.csv" >"$d/imu.csv"
expect 3 "no estimate: the estimator never started" "never still" -- "$EST" --config "$CFG" --dataset "$d" --out "$TMP/o9"
grep -q "start-up: the estimator never started" "$TMP/o" || fail "summary lacks the start-up reason"

# 6. Usage.
expect 1 "required" "no arguments" -- "$EST"
expect 1 "not a positive number" "bad budget" -- "$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/o" --refilter-budget x
expect 1 "a whole number >= 2" "fractional budget" -- "$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/o" --refilter-budget 2.5
expect 1 "a whole number >= 2" "budget of one" -- "$EST" --config "$CFG" --dataset "$TMP/rec" --out "$TMP/o" --refilter-budget 1
expect 1 "unknown argument" "unknown flag" -- "$EST" --frobnicate

finish test_estimate_cli
