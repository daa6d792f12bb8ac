#!/usr/bin/env bash
# HIL: the simulated robot on the vcan buses in real time (Xsens MTi IMU bus + four MIT-mode leg
# buses, MEMS IMU), legato estimating, the example controller reading the shared memory.
# Checks: every IMU sample ticked, none lost; the RT thread allocated nothing after start-up
# (the counting build); the drift of what the controller read is within +-10 % of the offline
# run of the same scenario; `legato replay` reproduces the run bit for bit; the latency profile.
#   test_estimate.sh BIN WORK [SECONDS]
BIN="$1" WORK="$2" SECONDS_TO_PLAY="${3:-30}"
source "$(dirname "$0")/rig_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK"

make_config "$REPO/config/hyq.yaml" "$WORK/config.yaml" "${XSENS_IMU[@]}"
offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" mems "$WORK/offline.json"
play_setup "$WORK/config.yaml" exp1 "$SECONDS_TO_PLAY" mems
prepared
require_vcan
LEGATO="$BIN/legato-alloc-count" start_legato "$WORK/config.yaml" "$WORK/log"
start_reader "$WORK/config.yaml" "$WORK/reader.csv"
play "$WORK/truth.csv" | tee "$WORK/play.out"
settle
stop "$READER_PID" || fail "the state reader failed ($(cat "$WORK/reader.csv.out"))"
stop "$LEGATO_PID" || fail "legato exited with $? ($(tail -5 "$WORK/log/legato.out"))"
cat "$WORK/log/legato.out" | grep -v "^legato \[" || true

samples=$((SECONDS_TO_PLAY * RATE))
ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$WORK/log/legato.out")
[ "$ticks" = "$samples" ] || fail "legato ticked $ticks times for $samples IMU samples"
[ "$(summary_get "$WORK/log/legato.out" imu_lost)" = 0 ] || fail "IMU samples were lost"
allocs=$(summary_get "$WORK/log/legato.out" rt_thread_allocations_after_startup)
[ "$allocs" = 0 ] || fail "the RT thread allocated $allocs times after start-up"
note "zero heap allocations in the RT thread over $ticks ticks"

"$BIN/legato" replay "$WORK/log" | tee "$WORK/replay.out"
grep -q "^identical: $ticks of $ticks states" "$WORK/replay.out" || fail "the replay differs"

"$BIN/legato-sim" hil-compare --truth "$WORK/truth.csv" --estimate "$WORK/reader.csv" \
  --json "$WORK/hil.json"
hil=$(json_get "$WORK/hil.json" ddt_xyz)
offline=$(json_get "$WORK/offline.json" xyz)
note "DDT XYZ: HIL $hil cm/m, offline $offline cm/m"
within "$hil" "$offline" 0.10 || fail "HIL drift $hil is not within 10 % of the offline $offline"

"$BIN/legato" profile "$WORK/log" --png "$WORK/latency.png" | tee "$WORK/profile.txt"
[ -s "$WORK/latency.png" ] || fail "no latency histogram"
note "pass"
