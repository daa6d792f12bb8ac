#!/usr/bin/env bash
# legato-sim's command line: `run` writes the JSON shape the simulator issue names, `list` names
# the paper's scenarios, and bad arguments fail with a one-line reason and exit 1.
# Usage: test_cli.sh path/to/legato-sim
set -u
SIM="$1"
PY="${PYTHON:-/usr/bin/python3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$SIM" list > "$tmp/list" || fail "list exited $?"
for s in exp1 log1 log2 log3 log4 log5; do grep -q "^$s " "$tmp/list" || fail "list lacks $s"; done

"$SIM" run --scenario exp1 --duration 30 --imu fog --seed 3 --json "$tmp/r.json" > "$tmp/out" \
  || fail "run exited $?"
grep -q "IMU-LO" "$tmp/out" || fail "no table printed"
"$PY" - "$tmp/r.json" <<'PYEOF' || fail "JSON shape"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["scenario"] == "exp1", d
run = d["runs"][0]
assert run["config"] == "imu-lo" and run["imu"] == "fog", run
for k in ("xyz", "xy", "x", "y", "z"):
    assert isinstance(run["ddt_cm_per_m"][k], (int, float)), k
assert run["ddt_cm_per_m"]["xyz"] > 0.0
assert isinstance(run["yaw_drift_deg_per_s"], (int, float))
assert run["realtime_factor"] > 1.0
vo = [r for r in d["runs"] if r["config"] == "imu-lo-vo"]
assert len(vo) == 1 and vo[0]["imu"] == "fog" and vo[0]["dir"] == "fog-imu-lo-vo", d["runs"]
v = vo[0]["vo"]
assert v["windows"] >= 5 and v["attached"] + v["refused"] + v["pending"] == v["windows"], v
assert v["refused"] == 0 and v["attached"] >= v["windows"] - 1, v
assert vo[0]["correction_magnitude_m"] > 0.0, vo[0]
# The VO windows bring the drift down (paper Table II: 3.27 -> 1.67 cm/m).
assert vo[0]["ddt_cm_per_m"]["xyz"] < 0.7 * run["ddt_cm_per_m"]["xyz"], (vo[0], run)
PYEOF

# Same seed, same JSON figures (the wall-clock keys aside).
"$SIM" run --scenario exp1 --duration 30 --imu fog --seed 3 --json "$tmp/r2.json" > /dev/null
strip() { sed -E 's/"(wall_s|realtime_factor|ms_per_frame)":[^,}]*//g' "$1"; }
[ "$(strip "$tmp/r.json")" = "$(strip "$tmp/r2.json")" ] || fail "same seed gave other figures"

expect_error() {  # expect_error "message part" args...
  local want="$1"; shift
  "$SIM" "$@" > /dev/null 2> "$tmp/err"; local rc=$?
  [ $rc -eq 1 ] || fail "'$*' exited $rc, expected 1"
  grep -qF -- "$want" "$tmp/err" || fail "'$*' said: $(head -1 "$tmp/err")"
}
expect_error "unknown scenario 'nope'" run --scenario nope
expect_error "--imu must be" run --imu gyro
expect_error "--duration must be" run --duration abc
expect_error "record needs --out" record --scenario exp1 --duration 12
expect_error "unknown command" walk
expect_error "--configs takes imu-lo and imu-lo-vo, got 'imu-lo-aicp'" run --configs imu-lo-aicp
expect_error "--imu must be mems, fog" record --scenario exp1 --imu both --out "$tmp/d"
echo "test_cli.sh: all checks passed"
