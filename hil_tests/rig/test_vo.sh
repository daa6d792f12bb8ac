#!/usr/bin/env bash
# HIL: visual odometry from the perception computer. The simulated robot on the vcan buses and its
# camera as a live stream (`legato-sim play --camera-stream`); legato (the counting build)
# estimating and streaming its state over the authenticated link; `legato-perception` in a network
# namespace of its own (the perception computer, joined to legato's by a veth pair) running the VO
# on the stream with legato's state as its prior and sending each window back as a VO correction.
# Checks: windows were sent and every one was acknowledged; legato attached every window it
# queued and refused none; most frames had a state prior; the RT thread allocated nothing;
# `legato replay` reproduces the run bit for bit; and the drift of what the controller read is
# below 0.75 of that of the offline IMU-LO run of the same scenario (VO removes most of the
# leg-odometry drift: paper Table II).
#   test_vo.sh BIN WORK [SECONDS]
BIN="$1" WORK="$2" SECONDS_TO_PLAY="${3:-30}"
# The robot at 250 Hz here: under TCG the VO costs ~30 times the host's, and at the rig's 500 Hz
# the buses and legato leave it too little of the one CPU to keep up with the camera.
HIL_RATE="${HIL_RATE:-250}"
source "$(dirname "$0")/rig_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
"$BIN/legato" keygen "$WORK/link.key" >/dev/null || fail "legato keygen"
make_config "$REPO/config/hyq.yaml" "$WORK/config.yaml"
# The link's threads above the perception computer's (which stands for a computer of its own in
# this one-CPU VM) and below the tick (80).
cat >>"$WORK/config.yaml" <<YAML

link:
  enabled: true
  bind_address: 10.78.0.1
  bind_port: 17400
  peer_address: 10.78.0.2
  peer_port: 17401
  key_file: link.key
  thread_priority: 75
YAML
sed -e 's/^  bind_address: .*/  bind_address: 10.78.0.2/' -e 's/^  bind_port: .*/  bind_port: 17401/' \
    -e 's/^  peer_address: .*/  peer_address: 10.78.0.1/' -e 's/^  peer_port: .*/  peer_port: 17400/' \
    -e 's/^  auth: blake2b/  auth: blake2b\n  thread_priority: 70/' \
    "$REPO/config/perception.yaml" >"$WORK/perception.yaml"
grep -q "thread_priority: 70" "$WORK/perception.yaml" || fail "could not edit perception.yaml"

offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" mems "$WORK/offline.json"
# The player's run and camera, simulated and rendered before it plays: made on the host when
# prepared (scripts/test_hil.sh), else here (about a minute in the emulated VM).
play_args=(--scenario exp1 --config "$WORK/config.yaml" --duration "$SECONDS_TO_PLAY" --imu mems
           --rate "$RATE" --camera-size 256x256 --camera-rate 5 --prepared "$RIG_CACHE/play_vo")
prepare_play 0 1 "${play_args[@]}"
prepared
require_vcan
# The stream on the guest's tmpfs, not on the 9p share (rig_lib.sh, RIG_STAGE).
STREAM="$(mktemp -d /tmp/legato_vo_stream.XXXXXX)"
NS=lgt_vo
vo_cleanup() {
  cleanup
  ip netns del "$NS" 2>/dev/null || true
  rm -rf "$STREAM"
}
trap vo_cleanup EXIT
perception_netns "$NS" lgtvo0 lgtvo1 10.78.0

# The player loads (or renders) the camera first, then plays: legato and legato-perception start
# once the stream is ready, within the player's start delay.
chrt -f 85 "$BIN/legato-sim" play "${play_args[@]}" --truth "$WORK/truth.csv" --start-delay 4 \
  --camera-stream "$STREAM" >"$WORK/play.out" 2>&1 &
PLAY_PID=$!
PIDS+=("$PLAY_PID")
for _ in $(seq 600); do
  [ -f "$STREAM/dataset.yaml" ] && break
  kill -0 "$PLAY_PID" 2>/dev/null || fail "the player stopped: $(cat "$WORK/play.out")"
  sleep 0.5
done
[ -f "$STREAM/dataset.yaml" ] || fail "no camera stream after 300 s"
LEGATO="$BIN/legato-alloc-count" start_legato "$WORK/config.yaml" "$WORK/log"
# The controller at 100 Hz above the VO (as a controller is real-time on the robot): the drift is
# measured on what it read.
READER_RATE=100 READER_CHRT="chrt -f 65" start_reader "$WORK/config.yaml" "$WORK/reader.csv"
# The VO at SCHED_FIFO 60 (below both links' threads): the perception computer has a CPU of its
# own on the robot; here it must not wait behind legato's logging and the controller.
ip netns exec "$NS" chrt -f 60 "$BIN/legato-perception" --source "$STREAM" --config "$WORK/perception.yaml" \
  --out "$WORK/windows.csv" --log "$WORK/frames.csv" >"$WORK/perception.out" 2>&1 &
PERCEPTION_PID=$!
PIDS+=("$PERCEPTION_PID")
wait "$PLAY_PID" || fail "the player failed: $(cat "$WORK/play.out")"
cat "$WORK/play.out"
# legato-perception ends at the stream's end row, once its last windows are acknowledged.
wait "$PERCEPTION_PID" || fail "legato-perception failed: $(tail -5 "$WORK/perception.out")"
settle
stop "$READER_PID" || fail "the state reader failed ($(cat "$WORK/reader.csv.out"))"
stop "$LEGATO_PID" || fail "legato exited with $? ($(tail -5 "$WORK/log/legato.out"))"
grep -v "^legato \[" "$WORK/log/legato.out" || true
cat "$WORK/perception.out"

perc() { sed -n "s/.*$1 \([0-9]*\).*/\1/p" "$WORK/perception.out" | head -1; }
read_frames=$(perc "frames read")
dropped=$(perc "frames dropped")
sent=$(perc "windows sent")
acked=$(perc "acknowledged")
expired=$(perc "expired")
with_prior=$(perc "frames with a state prior")
frames=$(sed -n 's/.*camera stream .*: \([0-9]*\) frames published.*/\1/p' "$WORK/play.out")
[ $((read_frames + dropped)) = "$frames" ] \
  || fail "legato-perception read $read_frames and dropped $dropped of $frames frames"
# Falling behind is allowed (the newest frame is read): in the one-CPU VM the VO gets what the
# rig leaves, and stalls of up to a second come and go (a quarter of the frames dropped is
# common). Not as the rule: the drift check below says whether what it sent was good.
[ $((dropped * 2)) -le "$frames" ] || fail "$dropped of $frames frames dropped: the VO fell behind"
# 30 s of 2.5 s windows, less the one that began while legato initialised.
[ "${sent:-0}" -ge $((SECONDS_TO_PLAY / 5)) ] || fail "only ${sent:-0} VO windows were sent"
[ "$acked" = "$sent" ] && [ "$expired" = 0 ] \
  || fail "$sent windows sent, $acked acknowledged, $expired expired"
[ $((with_prior * 10)) -ge $((read_frames * 8)) ] \
  || fail "only $with_prior of $read_frames frames had legato's state as their prior"

check_corrections_attached "$WORK/log" "$sent" "VO windows"
note "$sent VO windows over the link, all acknowledged and attached; $with_prior of $read_frames frames with a state prior; 0 RT allocations"

check_replay "$WORK/log" "$WORK/replay.out"

"$BIN/legato-sim" hil-compare --truth "$WORK/truth.csv" --estimate "$WORK/reader.csv" \
  --json "$WORK/hil.json"
hil=$(json_get "$WORK/hil.json" ddt_xyz)
offline=$(json_get "$WORK/offline.json" xyz)
note "DDT XYZ: HIL with VO $hil cm/m, offline IMU-LO $offline cm/m"
# Without VO the HIL drift is within 10 % of the offline one (hil_rig_estimate); offline, VO at
# this image size and rate cuts it to 0.15 of it. In the one-CPU VM the VO drops frames (fewer
# frames per window, now and then one gated): 0.30-0.58 of it in our runs. Required: below 0.75.
less "$hil" "$(awk -v o="$offline" 'BEGIN { print 0.75 * o }')" \
  || fail "with VO the drift $hil cm/m is not below 0.75 of the IMU-LO drift $offline cm/m"

"$BIN/legato" profile "$WORK/log" | tee "$WORK/profile.txt"
note "pass"
