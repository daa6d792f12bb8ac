#!/usr/bin/env bash
# HIL, the CANopen variant: an Xsens MTi and CiA 402 drives sending TPDOs (config
# config/examples/hyq_canopen.yaml on vcan). Every sample ticked, drift within +-10 % of the
# offline run, a clean shutdown on SIGTERM.
#   test_canopen.sh BIN WORK [SECONDS]
BIN="$1" WORK="$2" SECONDS_TO_PLAY="${3:-20}"
source "$(dirname "$0")/rig_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK"

make_config "$REPO/config/examples/hyq_canopen.yaml" "$WORK/config.yaml"
offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" mems "$WORK/offline.json"
play_setup "$WORK/config.yaml" exp1 "$SECONDS_TO_PLAY" mems
prepared
require_vcan
grep -q "protocol: canopen402" "$WORK/config.yaml" || fail "the example is not CANopen"
start_legato "$WORK/config.yaml" "$WORK/log"
start_reader "$WORK/config.yaml" "$WORK/reader.csv"
play "$WORK/truth.csv"
settle
stop "$READER_PID" || fail "the state reader failed"
kill -TERM "$LEGATO_PID"
rc=0; wait "$LEGATO_PID" || rc=$?
[ "$rc" = 0 ] || fail "legato exited with $rc on SIGTERM"
grep -q "Terminated: clean shutdown" "$WORK/log/legato.out" || fail "no clean shutdown on SIGTERM"
grep "^decoder\|^devices" "$WORK/log/legato.out"

ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$WORK/log/legato.out")
[ "$ticks" = $((SECONDS_TO_PLAY * RATE)) ] || fail "legato ticked $ticks times"
# Three drives with two TPDOs each on each leg's bus.
for bus in lf rf lh rh; do
  grep -q "^decoder cia402@$bus frames_accepted $((SECONDS_TO_PLAY * RATE * 6))$" "$WORK/log/legato.out" \
    || fail "the $bus drives' TPDOs were not all decoded"
done
"$BIN/legato-sim" hil-compare --truth "$WORK/truth.csv" --estimate "$WORK/reader.csv" \
  --json "$WORK/hil.json"
hil=$(json_get "$WORK/hil.json" ddt_xyz)
offline=$(json_get "$WORK/offline.json" xyz)
note "DDT XYZ: HIL $hil cm/m, offline $offline cm/m"
within "$hil" "$offline" 0.10 || fail "HIL drift $hil is not within 10 % of the offline $offline"
note "pass"
