#!/usr/bin/env bash
# legato-import (docs/offline.md): a CSV log through a YAML column map, and a ROS 1 bag written
# here with the rosbag API from a simulator run, imported and estimated: the trajectory is
# legato-sim run's on the same scenario and seed, to 1e-9 m. Bad maps, topics and messages are
# refused with where and why. Skipped (77) without Debian's python3-rosbag.
set -u
BIN=${LEGATO_BIN:?}
SRC=${LEGATO_SOURCE_DIR:?}
PY=${PYTHON:-/usr/bin/python3}
"$PY" -c "import rosbag, yaml, sensor_msgs.msg, geometry_msgs.msg, tf2_msgs.msg" 2>/dev/null || {
  echo "test_import: skipped: $PY lacks python3-rosbag / python3-yaml (scripts/setup.sh)"
  exit 77
}
. "$(dirname "$0")/lib.sh"
IMP="$BIN/legato-import"
EST="$BIN/legato-estimate"

# ---- CSV with a column map ---------------------------------------------------------------------
cat >"$TMP/log.csv" <<'CSV'
t_ms,wx,wy,wz,ax,ay,az,hip_pos,hip_vel,knee_pos,knee_vel,fz,px,py,pz,roll,pitch,yaw
0,1,0,0,0,0,1,10,0,20,0,100,0,0,0.5,0,0,90
10,0,0,0,0,0,1,11,100,21,100,110,0.01,0,0.5,0,0,90
20,0,0,0,0,0,1,12,100
30,0,0,0,0,0,nan,13,100,23,100,130,0.03,0,0.5,0,0,90
40,0,0,0,0,0,1,14,100,24,100,140,0.04,0,0.5,0,0,90
35,0,0,0,0,0,1,13,100,23,100,130,0.03,0,0.5,0,0,90
50,0,0,0,0,0,1,15,100,25,100,150,0.05,0,0.5,0,0,90
CSV
cat >"$TMP/map.yaml" <<'MAP'
time: {column: t_ms, unit: ms}
imu:
  gyro: [wx, wy, wz]
  gyro_unit: deg/s
  accel: [ax, ay, az]
  accel_unit: g
joints:
  names: [hip, knee]
  position: "{name}_pos"
  velocity: "{name}_vel"
  angle_unit: deg
feet:
  leg: {normal_force: fz}
truth:
  position: [px, py, pz]
  orientation: {rpy: [roll, pitch, yaw], unit: deg}
MAP
expect 0 "imu.csv: 4 samples" "CSV import" -- "$PY" "$IMP" csv --map "$TMP/map.yaml" "$TMP/log.csv" --out "$TMP/csv"
grep -q "refused: malformed 1, non_finite 1, time_not_increasing 1" "$TMP/o" || fail "CSV refusal counts: $(grep refused: "$TMP/o")"
grep -q "log.csv:4: 9 fields, the header has 18" "$TMP/e" || fail "short row not reported with file:line"
grep -q "log.csv:5: a NaN or infinite sensor value" "$TMP/e" || fail "NaN row not reported"
grep -q "log.csv:7: time 35000000 ns is not after the previous row's (40000000 ns)" "$TMP/e" ||
  fail "time going back not reported"
[ "$(sed -n 2p "$TMP/csv/imu.csv")" = "0,0.017453292519943295,0.0,0.0,0.0,0.0,9.80665" ] ||
  fail "imu.csv row 1 with units: $(sed -n 2p "$TMP/csv/imu.csv")"
[ "$(head -1 "$TMP/csv/joints.csv")" = "time_ns,hip_q,hip_qd,knee_q,knee_qd" ] || fail "joints.csv header"
[ "$(head -1 "$TMP/csv/contacts.csv")" = "time_ns,leg_fz" ] || fail "contacts.csv header"
# yaw 90 deg: qz = qw = sqrt(1/2)
sed -n 3p "$TMP/csv/ground_truth.tum" | grep -q "^0.010000000 0.01 0.0 0.5 0.0 0.0 0.707106781186547[56] 0.707106781186547[56]$" ||
  fail "truth row: $(sed -n 3p "$TMP/csv/ground_truth.tum")"
grep -q "^format_version: 2$" "$TMP/csv/dataset.yaml" || fail "dataset.yaml version"
# A map naming a column that is not there: the map's file and line.
sed 's/\[wx, wy, wz\]/[wx, wy, w_z]/' "$TMP/map.yaml" >"$TMP/badmap.yaml"
expect 2 "badmap.yaml:3: imu.gyro.2: column 'w_z' is not in" "missing column" -- "$PY" "$IMP" csv --map "$TMP/badmap.yaml" "$TMP/log.csv" --out "$TMP/x"
sed 's/unit: ms/unit: fortnights/' "$TMP/map.yaml" >"$TMP/badunit.yaml"
expect 2 "badunit.yaml:1: time.unit: unit 'fortnights'" "bad unit" -- "$PY" "$IMP" csv --map "$TMP/badunit.yaml" "$TMP/log.csv" --out "$TMP/x"
printf 'time: {column: t_ms}\nimu: {gyro: [wx]}\n' >"$TMP/short.yaml"
expect 2 "expected a list of 3 column names" "short gyro list" -- "$PY" "$IMP" csv --map "$TMP/short.yaml" "$TMP/log.csv" --out "$TMP/x"
expect 2 "cannot read" "missing log" -- "$PY" "$IMP" csv --map "$TMP/map.yaml" "$TMP/none.csv" --out "$TMP/x"

# ---- ROS 1 bag round trip ----------------------------------------------------------------------
CFG="$SRC/config/hyq.yaml"
"$BIN/legato-sim" record --scenario exp1 --duration 14 --imu fog --no-camera --no-lidar \
  --out "$TMP/rec" >/dev/null || { echo "FAIL: legato-sim record"; exit 1; }
"$PY" "$SRC/offline/tests/write_sim_bag.py" "$TMP/rec" "$CFG" "$TMP/run.bag" ||
  { echo "FAIL: writing the bag"; exit 1; }
expect 0 "/vicon/base" "bag --list" -- "$PY" "$IMP" bag "$TMP/run.bag" --list
grep -q "/joint_states  sensor_msgs/JointState  14000 messages" "$TMP/o" || fail "--list: $(cat "$TMP/o")"
expect 0 "wrote" "bag import" -- "$PY" "$IMP" bag "$TMP/run.bag" --out "$TMP/bag" --config "$CFG" \
  --imu-topic /imu/data --joints-topic /joint_states --truth-topic /vicon/base \
  --wrench-topic LF=/lf_foot/wrench --wrench-topic RF=/rf_foot/wrench \
  --wrench-topic LH=/lh_foot/wrench --wrench-topic RH=/rh_foot/wrench
grep -q "joints are not the config's; ignored\|l_shoulder_pitch are not the config's" "$TMP/e" ||
  fail "the arm joint was not reported as ignored: $(cat "$TMP/e")"
grep -q "imu.csv: 14000 samples" "$TMP/o" || fail "IMU samples: $(cat "$TMP/o")"
[ "$(head -1 "$TMP/bag/contacts.csv" | cut -d, -f1-4)" = "time_ns,LF_fx,LF_fy,LF_fz" ] || fail "contacts.csv"
# The estimator told the simulated IMU's noise, as legato-sim run tells it.
gyro=$(sed -n 's/^imu_noise: {gyro_noise_density: \([^,]*\), accel_noise_density: \([^}]*\)}/\1/p' "$TMP/rec/dataset.yaml")
accel=$(sed -n 's/^imu_noise: {gyro_noise_density: \([^,]*\), accel_noise_density: \([^}]*\)}/\2/p' "$TMP/rec/dataset.yaml")
[ -n "$gyro" ] && [ -n "$accel" ] || fail "dataset.yaml has no imu_noise"
sed -e "s/^    gyro_noise_density: [^ ]*/    gyro_noise_density: $gyro/" \
    -e "s/^    accel_noise_density: [^ ]*/    accel_noise_density: $accel/" "$CFG" >"$TMP/hyq_fog.yaml"
expect 0 "report:" "estimate of the bag" -- "$EST" --config "$TMP/hyq_fog.yaml" --dataset "$TMP/bag" --out "$TMP/est" --no-plots
"$BIN/legato-sim" run --scenario exp1 --duration 14 --imu fog --configs imu-lo --out "$TMP/sim" >/dev/null ||
  fail "legato-sim run"
"$PY" - "$TMP/sim/fog/estimate.tum" "$TMP/est/dataset/estimate.tum" <<'PY' || fail "round trip"
import sys
a = [l.split() for l in open(sys.argv[1]) if not l.startswith("#")]
b = [l.split() for l in open(sys.argv[2]) if not l.startswith("#")]
assert len(a) > 1000 and len(a) == len(b), (len(a), len(b))
worst = 0.0
for ra, rb in zip(a, b):
    assert ra[0] == rb[0], (ra[0], rb[0])
    worst = max(worst, max(abs(float(x) - float(y)) for x, y in zip(ra[1:4], rb[1:4])))
print(f"round trip: {len(a)} poses, largest position difference {worst:.3g} m")
assert worst <= 1e-9, worst
PY
# tf as the truth: the base's transform picked out by its child frame.
expect 0 "wrote" "tf truth" -- "$PY" "$IMP" bag "$TMP/run.bag" --out "$TMP/tf" --imu-topic /imu/data \
  --joints-topic /joint_states --truth-topic /tf --truth-frame base_link --quiet
grep -q "ground_truth.tum: 1400 poses" "$TMP/o" || fail "tf truth poses: $(cat "$TMP/o")"

# ---- bad bags ----------------------------------------------------------------------------------
"$PY" "$SRC/offline/tests/write_sim_bag.py" "$TMP/rec" "$CFG" "$TMP/bad.bag" --bad || fail "bad bag"
expect 0 "wrote" "bad messages" -- "$PY" "$IMP" bag "$TMP/bad.bag" --out "$TMP/badbag" --config "$CFG" \
  --imu-topic /imu/data --joints-topic /joint_states --truth-topic /vicon/base
grep -q "/imu/data @ [0-9]* ns: a NaN or infinite IMU value; refused" "$TMP/e" || fail "NaN message"
grep -q "/imu/data @ [0-9]* ns: stamp not after the previous" "$TMP/e" || fail "stamp going back"
grep -q "/joint_states @ [0-9]* ns: lacks joints RH_KFE; refused" "$TMP/e" || fail "joint missing: $(cat "$TMP/e")"
grep -q "/vicon/base @ [0-9]* ns: a NaN pose or a quaternion that is not unit" "$TMP/e" || fail "bad truth"
grep -q "refused: .*missing_joint 1.*non_finite 1.*time_not_increasing 1.*truth_bad 1" "$TMP/o" ||
  fail "bad bag counts: $(grep refused: "$TMP/o")"
expect 2 "no topic /imu (--imu-topic); the bag has: " "missing topic" -- "$PY" "$IMP" bag "$TMP/run.bag" \
  --out "$TMP/x" --imu-topic /imu --joints-topic /joint_states
expect 2 "topic /vicon/base (--joints-topic) is geometry_msgs/PoseStamped, not sensor_msgs/JointState" \
  "wrong type" -- "$PY" "$IMP" bag "$TMP/run.bag" --out "$TMP/x" --imu-topic /imu/data --joints-topic /vicon/base
sed 's/name: KFE/name: KNEE/' "$CFG" >"$TMP/hyq_knee.yaml"
expect 2 "the config's joints LF/KNEE" "unknown config joint" -- "$PY" "$IMP" bag "$TMP/run.bag" --out "$TMP/x" \
  --config "$TMP/hyq_knee.yaml" --imu-topic /imu/data --joints-topic /joint_states
echo "not a bag" >"$TMP/junk.bag"
expect 2 "not a readable ROS 1 bag" "not a bag" -- "$PY" "$IMP" bag "$TMP/junk.bag" --list

finish test_import
