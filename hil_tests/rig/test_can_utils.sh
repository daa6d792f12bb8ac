#!/usr/bin/env bash
# HIL interop with can-utils, and legato's start-up errors.
#  1. candump records what `legato-sim play` puts on the buses while legato estimates live:
#     candump decodes every frame (legato's 48-byte FD IMU frames, the MIT replies).
#  2. canplayer replays that candump log onto the buses and drives a second legato: it ticks the
#     same samples and ends where the live run ended.
#  3. A missing interface, a down interface and a silent IMU bus are clear errors, not hangs.
#   test_can_utils.sh BIN WORK
BIN="$1" WORK="$2"
source "$(dirname "$0")/rig_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
SECONDS_TO_PLAY=12
samples=$((SECONDS_TO_PLAY * RATE))

make_config "$REPO/config/hyq.yaml" "$WORK/config.yaml" "${FOG_NOISE[@]}"
play_setup "$WORK/config.yaml" exp1 "$SECONDS_TO_PLAY" fog
prepared
require_vcan
command -v candump >/dev/null && command -v canplayer >/dev/null \
  || fail "can-utils missing (scripts/setup.sh installs it)"
# candump writes to the guest's tmpfs: a write to the 9p share can block long enough to
# overflow its socket.
DUMP=/tmp/rig_candump_$$.log
chrt -f 84 candump -L -r 8388608 vcan0 vcan1 vcan2 vcan3 vcan4 >"$DUMP" 2>"$WORK/candump.err" &
DUMP_PID=$!
PIDS+=("$DUMP_PID")
start_legato "$WORK/config.yaml" "$WORK/live"
play "$WORK/truth.csv"
settle
stop "$LEGATO_PID" || fail "live legato exited with $?"
kill -TERM "$DUMP_PID"; wait "$DUMP_PID" || true
cp "$DUMP" "$WORK/candump.log"

# 1. What candump decoded: per IMU sample one FD frame 0x010 of 48 bytes (flags nibble and 96 hex
# digits), per joint one 6-byte reply on 0x000 whose first byte is the motor id 1..3.
imu=$(grep -cE '^\([0-9.]+\) vcan0 010##[0-9A-F][0-9A-F]{96}$' "$WORK/candump.log" || true)
note "candump: $imu FD IMU frames on vcan0"
[ "$imu" = "$samples" ] || fail "candump decoded $imu legato FD IMU frames, expected $samples"
for i in 1 2 3 4; do
  n=$(grep -cE "^\([0-9.]+\) vcan$i 000#0[123][0-9A-F]{10}$" "$WORK/candump.log" || true)
  [ "$n" = $((3 * samples)) ] || fail "candump decoded $n MIT replies on vcan$i, expected $((3 * samples))"
done
note "candump: $((3 * samples)) MIT replies on each leg bus"

# 2. canplayer drives a second legato from the log.
start_legato "$WORK/config.yaml" "$WORK/replayed"
timeout 120 chrt -f 85 canplayer -I "$DUMP" || fail "canplayer failed or took over 120 s"
settle
stop "$LEGATO_PID" || fail "canplayer-driven legato exited with $?"
live_ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$WORK/live/legato.out")
ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$WORK/replayed/legato.out")
[ "$live_ticks" = "$samples" ] && [ "$ticks" = "$samples" ] \
  || fail "ticks: live $live_ticks, from canplayer $ticks, samples $samples"
"$BIN/legato" replay "$WORK/live" >/dev/null || fail "live run does not replay"
"$BIN/legato" replay "$WORK/replayed" >/dev/null || fail "canplayer run does not replay"
# Both runs saw the same samples; what differs is timing: the device clock's mapping onto the
# receive clock (microseconds) and which legs' joint data were fresh at each IMU sample (the
# sample assembly ages them by receive time). On a quiet machine the end positions agree to a
# few millimetres; a stall of the player or of canplayer re-pairs some legs' joint data with
# other IMU samples, and one CI run whose player was up to 49 ms late (604 late ticks) ended
# 2.2 cm apart. The bound, 4 cm over the 2.4 m played, is below the IMU-LO drift over that
# distance (about 7 cm at exp1's 2.8 cm/m); lost samples are caught by the tick counts above.
# The last StateRecord of states.bin (224 bytes); its position starts at byte 32.
end_of() { tail -c 224 "$1/states.bin" | od -A n -t f8 -j 32 -N 24 -w24; }
read -r ax ay az < <(end_of "$WORK/live")
read -r bx by bz < <(end_of "$WORK/replayed")
d=$(awk -v ax="$ax" -v ay="$ay" -v az="$az" -v bx="$bx" -v by="$by" -v bz="$bz" \
  'BEGIN { print sqrt((ax-bx)^2 + (ay-by)^2 + (az-bz)^2) }')
note "end positions: live ($ax $ay $az), canplayer ($bx $by $bz): $d m apart"
less "$d" 0.04 || fail "the canplayer-driven run ends $d m from the live one"

# 3. Start-up errors.
make_config "$REPO/config/hyq.yaml" "$WORK/missing.yaml" -e 's/interface: vcan3/interface: vcan9/'
rc=0; "$BIN/legato" run --config "$WORK/missing.yaml" --no-rt >"$WORK/missing.out" 2>&1 || rc=$?
cat "$WORK/missing.out"
[ "$rc" = 3 ] && grep -q "bus 'lh': vcan9: no such network interface" "$WORK/missing.out" \
  || fail "a missing interface: exit $rc"
ip link set vcan2 down
rc=0; "$BIN/legato" run --config "$WORK/config.yaml" --no-rt >"$WORK/down.out" 2>&1 || rc=$?
ip link set vcan2 up
cat "$WORK/down.out"
[ "$rc" = 3 ] && grep -q "vcan2 is down" "$WORK/down.out" || fail "a down interface: exit $rc"
make_config "$REPO/config/hyq.yaml" "$WORK/silent.yaml" -e 's/startup_timeout_s: 5.0/startup_timeout_s: 1.0/'
rc=0; timeout 20 "$BIN/legato" run --config "$WORK/silent.yaml" --no-rt >"$WORK/silent.out" 2>&1 || rc=$?
cat "$WORK/silent.out"
[ "$rc" = 4 ] && grep -q "no IMU sample within 1.0 s of start" "$WORK/silent.out" \
  || fail "a silent IMU bus: exit $rc"
grep -q "NOT REAL-TIME\|--no-rt" "$WORK/silent.out" || fail "--no-rt is not said"
note "pass"
