#!/usr/bin/env bash
# The real iCub walking log (../shared/data/icub_walking) from its CSV to a report with the two
# commands of docs/offline.md, and the report's figures printed. Skipped (77) without the data.
set -u
BIN=${LEGATO_BIN:?}
SRC=${LEGATO_SOURCE_DIR:?}
DATA=${LEGATO_SHARED_DIR:?}/data/icub_walking
PY=${PYTHON:-/usr/bin/python3}
if [ ! -f "$DATA/walking_front_back.csv" ]; then
  echo "test_icub: skipped: $DATA/walking_front_back.csv is absent (the realdata folder)"
  exit 77
fi
"$PY" -c "import yaml" 2>/dev/null || { echo "test_icub: skipped: $PY lacks python3-yaml"; exit 77; }
. "$(dirname "$0")/lib.sh"

# The two commands of docs/offline.md.
"$PY" "$BIN/legato-import" csv --map "$SRC/offline/examples/icub/walking_csv_map.yaml" \
  "$DATA/walking_front_back.csv" --out "$TMP/icub" >"$TMP/import.txt" 2>&1 ||
  { cat "$TMP/import.txt"; echo "FAIL: legato-import"; exit 1; }
grep -q "imu.csv: 8851 samples" "$TMP/import.txt" || fail "import: $(cat "$TMP/import.txt")"
grep -q "refused: none" "$TMP/import.txt" || fail "import refused rows: $(cat "$TMP/import.txt")"
"$BIN/legato-estimate" --config "$SRC/config/examples/icub.yaml" --dataset "$TMP/icub" \
  --out "$TMP/report" >"$TMP/estimate.txt" 2>&1 ||
  { cat "$TMP/estimate.txt"; echo "FAIL: legato-estimate"; exit 1; }
cat "$TMP/estimate.txt"
[ -s "$TMP/report/report.md" ] || fail "no report.md"
grep -q "IMU: 8851 rows, 8851 used" "$TMP/estimate.txt" || fail "IMU rows"
grep -q "refused rows: 0" "$TMP/estimate.txt" || fail "refused rows"
grep -q "naive odometry (reference)" "$TMP/report/report.md" || fail "no reference odometry in report.md"
grep -q "the estimator's period 10.0[0-9]* ms (from the data" "$TMP/estimate.txt" ||
  fail "the IMU period was not taken from the data"
grep -q "warning:" "$TMP/estimate.txt" && fail "warnings on the documented set-up"
"$PY" - "$TMP/report/results.json" <<'PY' || fail "results.json"
import json, math, sys
run = json.load(open(sys.argv[1]))["runs"][0]
# The whole walk evaluated (5.9 m of base path) and the estimate started within the first
# seconds: the standing window of a balancing robot is taken.
assert 5.5 < run["distance_m"] < 6.5, run["distance_m"]
assert run["ddt_windows"] > 600, run["ddt_windows"]
assert run["counters"]["lo_updates"] > 5000, run["counters"]
for k in ("ate_m", "ate_yaw_aligned_m", "end_point_drift_cm_per_m", "yaw_drift_deg_per_s"):
    assert math.isfinite(run[k]), k
# The naive foot-anchored odometry beside it, from the Xsens's own attitude and the feet's
# forces: the reference to beat (its README measures DDT 2.1 cm/m, end-point 1.6 cm/m, ATE 2.3 cm).
naive = run["baseline_naive_odometry"]
assert naive["poses"] > 8000, naive["poses"]
assert 0.5 < naive["ddt_cm_per_m"]["xyz"] < 5.0, naive["ddt_cm_per_m"]
# legato beats the reference on all three (flat soles, config from legato-urdf); Order 9's
# targets are met for end-point drift and ATE (DDT's 1.8 cm/m is not reached yet: 2.07).
assert run["ddt_cm_per_m"]["xyz"] < naive["ddt_cm_per_m"]["xyz"], "DDT"
assert run["end_point_drift_cm_per_m"] < naive["end_point_drift_cm_per_m"], "end-point drift"
assert run["ate_m"] < naive["ate_m"], "ATE"
assert run["end_point_drift_cm_per_m"] <= 1.2, run["end_point_drift_cm_per_m"]
assert run["ate_m"] <= 0.020, run["ate_m"]
assert run["counters"]["sole_rolling"] > 0, "flat soles: no rolling sole seen"
assert run["mount_levelling"]["outcome"] == "applied", run["mount_levelling"]  # the soles' plane
for name, r in (("legato", run), ("naive odometry", naive)):
    print("iCub %s: DDT %.2f cm/m, end-point drift %.2f cm/m, ATE %.2f cm, yaw drift %.4f deg/s"
          % (name, r["ddt_cm_per_m"]["xyz"], r["end_point_drift_cm_per_m"], 100 * r["ate_m"],
             r["yaw_drift_deg_per_s"]))
print("%.0f x real time" % run["realtime_factor"])
PY
finish test_icub
