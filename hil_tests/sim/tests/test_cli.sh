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

"$SIM" run --scenario exp1 --duration 30 --imu fog --seed 3 --json "$tmp/r.json" \
  --out "$tmp/files" > "$tmp/out" || fail "run exited $?"
grep -q "IMU-LO" "$tmp/out" || fail "no table printed"
"$PY" - "$tmp/r.json" "$tmp/files" <<'PYEOF' || fail "JSON shape"
import csv, json, math, statistics, sys
d = json.load(open(sys.argv[1]))
assert d["scenario"] == "exp1", d
run = d["runs"][0]
assert run["config"] == "imu-lo" and run["imu"] == "fog", run
for k in ("xyz", "xy", "x", "y", "z"):
    assert isinstance(run["ddt_cm_per_m"][k], (int, float)), k
assert run["ddt_cm_per_m"]["xyz"] > 0.0
assert isinstance(run["yaw_drift_deg_per_s"], (int, float))
# The pass renders the camera and runs VO and AICP for two runs each: not real time here.
assert run["realtime_factor"] > 0.3
vo = [r for r in d["runs"] if r["config"] == "imu-lo-vo"]
assert len(vo) == 1 and vo[0]["imu"] == "fog" and vo[0]["dir"] == "fog-imu-lo-vo", d["runs"]
v = vo[0]["vo"]
assert v["windows"] >= 5 and v["attached"] + v["refused"] + v["pending"] == v["windows"], v
assert v["refused"] == 0 and v["attached"] >= v["windows"] - 1, v
# Each failed frame is counted under one reason.
assert sum(v["failed_by"].values()) == v["failed"] <= v["frames"] - v["tracked"], v
assert set(v["failed_by"]) == {"dark", "blurred", "no_depth", "too_few_features",
                               "too_few_inliers", "high_reprojection"}, v
assert vo[0]["correction_magnitude_m"] > 0.0, vo[0]
# The VO windows bring the drift down (paper Table II: 3.27 -> 1.67 cm/m).
assert vo[0]["ddt_cm_per_m"]["xyz"] < 0.7 * run["ddt_cm_per_m"]["xyz"], (vo[0], run)
# vo_windows.csv: a row per window sent, back to back in time, each against the truth; at
# exp1's trot the VO's scale error over the run is small and its covariance within a few times
# its errors.
w = list(csv.DictReader(open(sys.argv[2] + "/fog-imu-lo-vo/vo_windows.csv")))
assert len(w) == v["windows"], (len(w), v)
for a, b in zip(w, w[1:]):
    assert float(a["start_s"]) < float(a["end_s"]) <= float(b["start_s"]), (a, b)
for r in w:
    for k in ("true_m", "measured_m", "error_m", "sigma_along_m", "nees_translation"):
        assert math.isfinite(float(r[k])) and float(r[k]) >= 0.0, r
path = sum(float(r["true_m"]) for r in w)
along = sum(float(r["error_along_m"]) for r in w)
nees = statistics.median(float(r["nees_translation"]) for r in w)
print("vo_windows: %d windows over %.2f m, scale error %.2f %%, median NEES %.2f"
      % (len(w), path, 100 * along / path, nees))
# Seed 3: 11 windows over 5.91 m, 0.10 %, median NEES 1.45 (the 3-D mean is 3 when exact).
assert abs(along) < 0.03 * path and nees < 10.0, (along, path, nees)
# AICP: exp1's LIDAR at 10 RPM sweeps every 3 s; the first sweep is the reference and the others
# align to it and reach the estimator 610 ms after their end (seed 3: 8 and 8 of 9 aligned).
# Being localised against the reference, the pose error at each sweep (eq. 11) falls by more
# than half, and the drift with it.
for cfg in ("imu-lo-aicp", "imu-lo-vo-aicp"):
    a = [r for r in d["runs"] if r["config"] == cfg]
    assert len(a) == 1 and a[0]["dir"] == "fog-" + cfg, d["runs"]
    s = a[0]["aicp"]
    assert s["sweeps"] >= 8 and s["references"] == 1, s
    assert s["aligned"] >= s["sweeps"] // 2, s
    assert s["attached"] + s["refused"] + s["pending"] == s["aligned"], s
    assert s["refused"] == 0, s
    assert 0.0 < s["ms_per_alignment"] and 0.11 < s["mean_overlap"] <= 1.0, s
    assert a[0]["eq11"]["translation_median_m"] < 0.5 * run["eq11"]["translation_median_m"], (a[0], run)
    assert a[0]["ddt_cm_per_m"]["xyz"] < 0.7 * run["ddt_cm_per_m"]["xyz"], (a[0], run)
    # aicp_sweeps.csv: a row per sweep AICP took, its outcomes as counted in the JSON; where the
    # ICP put the aligned sweeps is nearer the truth than the estimator's poses they came with.
    rows = list(csv.DictReader(open(sys.argv[2] + "/fog-" + cfg + "/aicp_sweeps.csv")))
    assert 0 < len(rows) <= s["sweeps"], (len(rows), s)
    def count(*outcomes):
        return sum(1 for r in rows if r["outcome"] in outcomes)
    assert count("aligned") == s["aligned"] == sum(int(r["sent"]) for r in rows), s
    assert count("reference_set", "reference_reset") == s["references"], s
    assert count("residual_too_high") == s["residual_high"], s
    assert count("degenerate") == s["degenerate"], s
    sent = [r for r in rows if r["sent"] == "1"]
    for r in rows:
        for k in ("reading_error_m", "icp_error_m", "overlap"):
            assert math.isfinite(float(r[k])) and float(r[k]) >= 0.0, r
    before = statistics.median(float(r["reading_error_m"]) for r in sent)
    after = statistics.median(float(r["icp_error_m"]) for r in sent)
    # With AICP alone the ICP's poses are nearer (seed 3: 7.4 against 23.2 mm). With the VO too,
    # since the start-up levels the IMU mount, the estimator's own pose is as near as the ICP's
    # (5.8 and 5.9 mm): the ICP must not take it farther.
    if cfg == "imu-lo-aicp":
        assert after < 0.7 * before and after < 0.02, (cfg, before, after)
    else:
        assert after < 1.2 * before and after < 0.01, (cfg, before, after)
PYEOF

# Same seed, same JSON figures (the wall-clock keys aside).
"$SIM" run --scenario exp1 --duration 30 --imu fog --seed 3 --json "$tmp/r2.json" > /dev/null
strip() { sed -E 's/"(wall_s|realtime_factor|ms_per_frame|ms_per_alignment)":[^,}]*//g' "$1"; }
[ "$(strip "$tmp/r.json")" = "$(strip "$tmp/r2.json")" ] || fail "same seed gave other figures"

# log1 is a night log: the camera's auto exposure is at its limits (10 ms, gain 2), its frames are
# dim and twice as noisy, and the VO fails on many of them for too few inliers; the JSON
# counts each failure under its reason.
"$SIM" run --scenario log1 --duration 15 --imu fog --configs imu-lo-vo --camera-size 256x256 \
  --camera-rate 5 --json "$tmp/night.json" > /dev/null || fail "log1 run exited $?"
"$PY" - "$tmp/night.json" <<'PYEOF' || fail "log1's failed frames by reason"
import json, sys
v = [r for r in json.load(open(sys.argv[1]))["runs"] if r["config"] == "imu-lo-vo"][0]["vo"]
assert v["failed"] > 0.25 * v["frames"] > 0, v
assert sum(v["failed_by"].values()) == v["failed"], v
assert v["failed_by"]["too_few_inliers"] > 0.5 * v["failed"], v
PYEOF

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
expect_error "--configs takes imu-lo, imu-lo-vo, imu-lo-aicp and imu-lo-vo-aicp, got 'aicp'" run --configs aicp
expect_error "--imu must be mems, fog" record --scenario exp1 --imu both --out "$tmp/d"
expect_error "--prepare-only needs --prepared DIR" play --scenario exp1 --prepare-only

# play --prepared (the HIL tests' run made on the host): saved, loaded back with the same
# images, made anew under another seed; no bus is opened with --prepare-only.
prep=(play --scenario exp1 --duration 12 --rate 250 --lidar-stream "$tmp/pl"
      --camera-size 64x64 --camera-rate 2 --prepared "$tmp/prepared" --prepare-only)
"$SIM" "${prep[@]}" --camera-stream "$tmp/pc1" > "$tmp/p1" || fail "play --prepare-only exited $?"
grep -q "no prepared run in .*; simulated" "$tmp/p1" || fail "first prepare: $(cat "$tmp/p1")"
"$SIM" "${prep[@]}" --camera-stream "$tmp/pc2" > "$tmp/p2" || fail "play --prepare-only exited $?"
grep -q "the run prepared in .* loaded" "$tmp/p2" || fail "second prepare: $(cat "$tmp/p2")"
[ "$(ls "$tmp/pc2/camera/grey" | wc -l)" -ge 20 ] || fail "the loaded run has too few images"
diff -r "$tmp/pc1/camera/grey" "$tmp/pc2/camera/grey" > /dev/null || fail "loaded images differ"
"$SIM" "${prep[@]}" --seed 2 --camera-stream "$tmp/pc3" > "$tmp/p3" || fail "exited $?"
grep -q "prepared with other options" "$tmp/p3" || fail "another seed: $(cat "$tmp/p3")"
echo "test_cli.sh: all checks passed"
