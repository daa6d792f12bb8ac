#!/usr/bin/env bash
# legato-urdf and legato-xacro as a user types them (docs/new_robot.md): the tree, a robot:
# section that legato's loader takes, every exit code, and HyQ's xacro when ../shared/data is
# there.
set -u
BIN=${LEGATO_BIN:?}
SRC=${LEGATO_SOURCE_DIR:?}
DATA=$SRC/config/urdf/tests/data
. "$SRC/offline/tests/lib.sh"

hex=$DATA/hexapod.urdf
legs=(--leg l1=l1_foot --leg l2=l2_foot --leg l3=l3_foot --leg r1=r1_foot --leg r2=r2_foot
      --leg r3=r3_foot)
expect 0 "l1_foot" "--tree lists the links" -- "$BIN/legato-urdf" "$hex" --tree
grep -q "r3_tibia, continuous" "$TMP/o" || fail "--tree: joint types: $(head -5 "$TMP/o")"
expect 0 "wrote $TMP/robot.yaml (6 legs)" "a robot: section" -- \
  "$BIN/legato-urdf" "$hex" --base base_link --imu imu_link "${legs[@]}" -o "$TMP/robot.yaml"
grep -q "^robot:" "$TMP/robot.yaml" || fail "no robot: section"
grep -q "r3_tibia   # continuous" "$TMP/robot.yaml" || fail "continuous joint not marked"
# The section is a config legato loads: with an estimator section it checks clean.
{ cat "$TMP/robot.yaml"; printf 'estimator:\n  nominal_dt_s: 0.002\n'; } >"$TMP/config.yaml"
expect 0 "" "legato-config-check takes it" -- "$BIN/legato-config-check" "$TMP/config.yaml"
# Bad input: usage 1, a URDF that cannot be imported 2 (naming the link or joint).
expect 1 "give --base" "no legs" -- "$BIN/legato-urdf" "$hex"
expect 1 "NAME=FOOT_LINK" "bad --leg" -- "$BIN/legato-urdf" "$hex" --base base_link --leg l1
expect 2 "no link 'l1_toe' (the foot link)" "unknown foot link" -- \
  "$BIN/legato-urdf" "$hex" --base base_link --leg l1=l1_toe
expect 2 "joint 'left_slide' (prismatic" "prismatic joint in a leg" -- \
  "$BIN/legato-urdf" "$DATA/bad_prismatic_leg.urdf" --base base_link --leg left=left_foot
expect 2 "link 'shin' is the child of two joints" "a loop" -- \
  "$BIN/legato-urdf" "$DATA/bad_loop.urdf" --base base_link --leg left=foot
expect 2 "cannot read" "missing file" -- "$BIN/legato-urdf" "$TMP/none.urdf" --tree
expect 0 "flat sole" "a box-soled biped" -- "$BIN/legato-urdf" "$DATA/biped_flat.urdf" \
  --base pelvis --leg left=l_sole --leg right=r_sole
grep -q "contact: flat" "$TMP/o" || fail "biped soles are not flat"

# legato-xacro: HyQ's own description (realdata), and a xacro file refused by legato-urdf.
hyq=${LEGATO_SHARED_DIR:-$SRC/../shared}/data/hyq_description/robots/hyq.urdf.xacro
if [ -f "$hyq" ]; then
  expect 2 "is a xacro file: expand it first" "xacro given to legato-urdf" -- \
    "$BIN/legato-urdf" "$hyq" --tree
  expect 0 "not found" "HyQ expanded (its gazebo files are not in the data)" -- \
    python3 "$BIN/legato-xacro" "$hyq" -o "$TMP/hyq.urdf"
  expect 0 "wrote" "HyQ's robot: section" -- "$BIN/legato-urdf" "$TMP/hyq.urdf" --base trunk \
    --leg LF=lf_foot --leg RF=rf_foot --leg LH=lh_foot --leg RH=rh_foot -o "$TMP/hyq.yaml"
  grep -q "radius: 0.02175" "$TMP/hyq.yaml" || fail "HyQ's foot sphere"
else
  echo "test_urdf_cli: HyQ's xacro part skipped: $hyq is absent (the realdata folder)"
fi
finish test_urdf_cli
