#!/usr/bin/env bash
# HIL faults, with legato's own CAN FD IMU frame (FOG IMU) and MIT-mode legs: the IMU silent for
# 20 ms, one leg bus silent for 1 s, garbage frames at 5 kHz for 3 s, a bus error-passive and
# another bus-off for 1.5 s. legato must keep publishing, flag each fault in the state the
# controller reads, count it, recover, and never crash; the walk must still be estimated.
#   test_faults.sh BIN WORK
BIN="$1" WORK="$2"
source "$(dirname "$0")/rig_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
SECONDS_TO_PLAY=26

make_config "$REPO/config/hyq.yaml" "$WORK/config.yaml" "${FOG_NOISE[@]}"
grep -q "protocol: legato_fd" "$WORK/config.yaml" || fail "hyq.yaml's IMU is not legato_fd"
offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" fog "$WORK/offline.json"
play_setup "$WORK/config.yaml" exp1 "$SECONDS_TO_PLAY" fog
prepared
require_vcan
start_legato "$WORK/config.yaml" "$WORK/log"
start_reader "$WORK/config.yaml" "$WORK/reader.csv"
play "$WORK/truth.csv" \
  --fault imu-gap@12:0.02 --fault bus-silent@15:1:lf --fault garbage@18:3:5000 \
  --fault error-passive@22:1:rf --fault bus-off@24:1.5:rh | tee "$WORK/play.out"
settle
stop "$READER_PID" || fail "the state reader failed"
stop "$LEGATO_PID" || fail "legato exited with $? ($(tail -5 "$WORK/log/legato.out"))"
out="$WORK/log/legato.out"
grep -v "^legato \[" "$out" || true
grep "^legato \[" "$out" | grep -v "stale joints" | head -20 || true

# IMU gap: 20 ms of samples lost by the FD frame's sequence counter, the watchdog fired (1.5
# periods pass before the first expiry), the next sample integrated with its true dt.
gap=$((RATE / 50))
[ "$(summary_get "$out" imu_lost)" = "$gap" ] || fail "expected $gap lost IMU samples"
expiries=$(sed -n 's/.* \([0-9]*\) watchdog expiries.*/\1/p' "$out")
[ "$expiries" -ge $((gap - 4)) ] || fail "only $expiries watchdog expiries for a 20 ms IMU gap"
[ "$(summary_get "$out" imu_late)" -ge 1 ] || fail "the sample after the gap was not flagged late"
ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$out")
[ "$ticks" = $((SECONDS_TO_PLAY * RATE - gap)) ] || fail "legato ticked $ticks times"

# Leg bus lf silent for 1 s: that leg out of leg odometry for a second of ticks. A leg is stale
# by the age of its last frame at the IMU frame's arrival (SampleAssembly): samples the player
# sent late, in a burst, arrive within that age and count as fresh. So the count may fall short
# by the samples of the player's worst lateness (its "max ... ms"; a loaded host under -icount
# sleep=on), besides 1 % for the age threshold.
late_ms=$(sed -n 's/.*late ticks (max \([0-9.]*\) ms).*/\1/p' "$WORK/play.out")
late_samples=$(awk -v ms="${late_ms:-0}" -v r="$RATE" 'BEGIN { n = ms / 1000 * r; printf "%d", n == int(n) ? n : int(n) + 1 }')
read -r lf rf lh rh < <(sed -n 's/^assembly: .* leg_stale \([0-9 ]*\)$/\1/p' "$out")
note "ticks with each leg stale: LF $lf RF $rf LH $lh RH $rh (the player up to ${late_ms:-?} ms late: $late_samples samples)"
[ "$lf" -ge $((RATE * 99 / 100 - late_samples)) ] || fail "LF stale for only $lf ticks in a 1 s silence"

# Garbage: refused by the kernel's filters or by the decoders, counted.
refused=$(( $(summary_get "$out" imu_frames_refused) + $(summary_get "$out" joint_frames_refused) ))
[ "$refused" -gt 100 ] || fail "only $refused garbage frames reached the decoders and were refused"

# Error-passive on rf, bus-off on rh: seen, counted, recovered.
grep -q "^bus rf (vcan2): state active .* error_passive 1 " "$out" || fail "rf: error-passive not seen or not recovered"
grep -q "^bus rh (vcan4): state active .* bus_off 1 restarts [1-9]" "$out" || fail "rh: bus-off not seen or not recovered"
[ "$rh" -ge $((RATE * 14 / 10 - late_samples)) ] || fail "RH (bus-off 1.5 s) stale for only $rh ticks"

# What the controller saw: every fault flagged at some point, and none at the end.
col() { awk -F, -v c="$1" 'NR > 1 { print $c }' "$WORK/reader.csv"; }
flag_rows() { awk -F, -v bit="$1" 'NR > 1 && int($5 / bit) % 2 == 1 { n++ } END { print n + 0 }' "$WORK/reader.csv"; }
note "reader rows flagged: IMU missing $(flag_rows 256), legs stale $(flag_rows 512), bus fault $(flag_rows 1024)"
[ "$(flag_rows 256)" -ge 1 ] || fail "the controller never saw kStateImuMissing"
[ "$(flag_rows 512)" -ge 50 ] || fail "the controller never saw kStateLegsStale"
[ "$(flag_rows 1024)" -ge 50 ] || fail "the controller never saw kStateBusFault"
# The last state published from an IMU sample (after the player stops, the watchdog rightly
# flags every state IMU-missing): running, no bus fault.
last=$(awk -F, 'NR > 1 && int($5 / 256) % 2 == 0 { s = $4; f = $5 } END { print s, f }' "$WORK/reader.csv")
read -r last_status last_flags <<<"$last"
[ "$last_status" = 1 ] || fail "not running at the end"
(( (last_flags & 1024) == 0 )) || fail "still flagged at the end: flags $last_flags"

# And the walk is still estimated: drift within twice the offline run without faults.
"$BIN/legato-sim" hil-compare --truth "$WORK/truth.csv" --estimate "$WORK/reader.csv" --json "$WORK/hil.json"
hil=$(json_get "$WORK/hil.json" ddt_xyz)
offline=$(json_get "$WORK/offline.json" xyz)
note "DDT XYZ with faults $hil cm/m, offline without $offline cm/m"
less "$hil" "$(awk -v o="$offline" 'BEGIN { print 2 * o }')" || fail "drift $hil with faults is over twice $offline"
note "pass"
