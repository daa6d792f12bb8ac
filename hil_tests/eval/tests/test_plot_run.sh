#!/usr/bin/env bash
# Test for hil_tests/eval/plot_run.py: builds a synthetic legato-sim output directory,
# checks the PNGs it writes and its exit code 2 on bad input. Exit 77 (skip) without matplotlib.
# Usage: hil_tests/eval/tests/test_plot_run.sh   (PYTHON=... to choose the interpreter)
set -u
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SCRIPT="$HERE/../plot_run.py"

PY="${PYTHON:-python3}"
if ! "$PY" -c 'import matplotlib, numpy' 2>/dev/null; then
  # a pyenv/venv python3 may shadow the system one that has the apt packages
  if [ -z "${PYTHON:-}" ] && /usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null; then
    PY=/usr/bin/python3
  else
    echo "test_plot_run: SKIP: matplotlib/numpy not importable by $PY"
    exit 77
  fi
fi

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "test_plot_run: FAIL: $*"; fails=$((fails + 1)); }

is_png() {  # non-empty file starting with the 8-byte PNG signature
  [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]
}

# synthetic run: circle walk at 100 Hz with drifting estimates, random DDT windows, eq11 for fog
"$PY" - "$TMP/run" <<'EOF' || { echo "test_plot_run: FAIL: no synthetic run"; exit 1; }
import json, os, sys
import numpy as np
out = sys.argv[1]
rng = np.random.default_rng(1)
n, dt, r = 30000, 0.01, 5.0
t = np.arange(n) * dt
a = 0.1 * t
gt = np.column_stack([t, r * np.cos(a), r * np.sin(a), 0.6 + 0 * t])
gyaw = a + np.pi / 2
runs = []
for imu, drift, ddt_mu in (("mems", 0.004, 3.6), ("fog", 0.001, 3.3)):
    d = os.path.join(out, imu)
    os.makedirs(d)
    est = gt.copy()
    est[:, 1:4] += drift * np.column_stack([t, 0.5 * t, 0.1 * t]) + rng.normal(0, 0.005, (n, 3))
    eyaw = gyaw + np.radians(drift * 20 * t)
    for name, p, y in (("estimate.tum", est, eyaw), ("ground_truth.tum", gt, gyaw)):
        q = np.column_stack([0 * t, 0 * t, np.sin(y / 2), np.cos(y / 2)])
        np.savetxt(os.path.join(d, name), np.column_stack([p, q]), fmt="%.9f",
                   header="timestamp tx ty tz qx qy qz qw")
    ddt = np.abs(rng.normal(ddt_mu, 0.8, int(t[-1] // 10)))
    np.savetxt(os.path.join(d, "ddt_windows.csv"),
               np.column_stack([10.0 * np.arange(1, ddt.size + 1), ddt]), fmt="%.6f",
               delimiter=",", header="end_time_s,ddt_xyz_cm_per_m", comments="")
    if imu == "fog":
        ts = np.arange(0, t[-1], 1.0)
        np.savetxt(os.path.join(d, "eq11.csv"),
                   np.column_stack([ts, 0.002 * ts, 0.01 * ts]), fmt="%.6f", delimiter=",",
                   header="time_s,translation_m,rotation_deg", comments="")
    runs.append({"config": "imu-lo", "imu": imu,
                 "ddt_cm_per_m": {"xyz": float(np.median(ddt)), "xy": 0.3, "x": 0.2, "y": 0.2,
                                  "z": 1.1},
                 "yaw_drift_deg_per_s": drift * 20})
json.dump({"scenario": "synthetic", "duration_s": float(t[-1]), "runs": runs},
          open(os.path.join(out, "results.json"), "w"))
EOF

"$PY" "$SCRIPT" "$TMP/run" >"$TMP/stdout" 2>"$TMP/stderr"
rc=$?
[ "$rc" -eq 0 ] || fail "exit $rc on a valid directory: $(cat "$TMP/stderr")"
for f in top_view height_over_time error_over_time ddt_histogram eq11; do
  is_png "$TMP/run/$f.png" || fail "$f.png missing or not a PNG"
  grep -q "plot_run.py: wrote $TMP/run/$f.png" "$TMP/stdout" || fail "no 'wrote' line for $f.png"
done

# eq11.png is only written when some eq11.csv exists
rm "$TMP/run/fog/eq11.csv" "$TMP/run/eq11.png"
"$PY" "$SCRIPT" "$TMP/run" >/dev/null 2>&1 || fail "exit non-zero without eq11.csv"
[ ! -e "$TMP/run/eq11.png" ] || fail "eq11.png written without any eq11.csv"

expect_2() {  # expect_2 DESCRIPTION DIR
  "$PY" "$SCRIPT" "$2" >/dev/null 2>"$TMP/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$1: exit $rc, expected 2"
  [ "$(wc -l <"$TMP/err")" -eq 1 ] || fail "$1: expected a one-line error, got: $(cat "$TMP/err")"
}
mkdir "$TMP/empty"
expect_2 "empty directory" "$TMP/empty"
expect_2 "missing directory" "$TMP/does-not-exist"
cp -r "$TMP/run" "$TMP/bad"
echo "1 2 3" >>"$TMP/bad/mems/estimate.tum"
expect_2 "malformed estimate.tum" "$TMP/bad"

if [ "$fails" -ne 0 ]; then
  echo "test_plot_run: $fails failure(s)"
  exit 1
fi
echo "test_plot_run: OK"
