#!/usr/bin/env bash
# HIL: AICP from the perception computer (paper §V-C), alone or with the VO: the whole system.
# The simulated robot on the vcan buses, its spinning LIDAR as a live stream (`legato-sim play
# --lidar-stream`) and, in mode vo-aicp, its camera too; legato (the counting build) estimating
# and streaming its state over the authenticated link; `legato-perception` in a network namespace
# of its own placing each LIDAR line with legato's state, aligning each spindle half-revolution
# and sending the aligned sweeps (and the VO's windows) back as corrections.
# Checks: every published line was read; sweeps were aligned and each one sent was acknowledged;
# legato attached every correction it queued and refused none; the RT thread allocated nothing;
# `legato replay` reproduces the run bit for bit; what the controller read ends within a quarter
# of the offline IMU-LO run's final error (AICP ties the estimate to the first cloud); and its
# drift (DDT, 10 s windows) is no worse than the offline IMU-LO's (mode aicp: between the sweeps
# leg odometry drifts as before, and the 30 s run's DDT moves by 15 % with the timing of 6
# corrections; the offline IMU-LO-AICP figure is reported beside it), or below 0.85 of it (mode
# vo-aicp; rendering the camera offline in the emulated VM would take hours).
# The report: the figures of this run, the AICP latency and legato's tick latency profile.
#   test_aicp.sh BIN WORK [aicp|vo-aicp] [SECONDS]
BIN="$1" WORK="$2" MODE="${3:-aicp}" SECONDS_TO_PLAY="${4:-30}"
# The robot at 250 Hz, as in the VO test: under TCG the perception computer's work costs ~30
# times the host's and shares the one CPU with the rig.
HIL_RATE="${HIL_RATE:-250}"
source "$(dirname "$0")/rig_lib.sh"
require_vcan
case "$MODE" in aicp | vo-aicp) ;; *) fail "mode $MODE: aicp or vo-aicp" ;; esac
rm -rf "$WORK" && mkdir -p "$WORK"
# The streams on the guest's tmpfs (the work folder is on the 9p share).
LSTREAM="$(mktemp -d /tmp/legato_lidar_stream.XXXXXX)"
CSTREAM="$(mktemp -d /tmp/legato_camera_stream.XXXXXX)"
NS=lgt_aicp
aicp_cleanup() {
  cleanup
  ip netns del "$NS" 2>/dev/null || true
  rm -rf "$LSTREAM" "$CSTREAM"
}
trap aicp_cleanup EXIT
ip netns del "$NS" 2>/dev/null || true
ip netns add "$NS"
ip link add lgtai0 type veth peer name lgtai1 netns "$NS"
ip addr add 10.79.0.1/30 dev lgtai0
ip link set lgtai0 up
ip -n "$NS" addr add 10.79.0.2/30 dev lgtai1
ip -n "$NS" link set lo up
ip -n "$NS" link set lgtai1 up

"$BIN/legato" keygen "$WORK/link.key" >/dev/null || fail "legato keygen"
make_config "$REPO/config/hyq.yaml" "$WORK/config.yaml"
cat >>"$WORK/config.yaml" <<YAML

link:
  enabled: true
  bind_address: 10.79.0.1
  bind_port: 17400
  peer_address: 10.79.0.2
  peer_port: 17401
  key_file: link.key
  thread_priority: 75
YAML
sed -e 's/^  bind_address: .*/  bind_address: 10.79.0.2/' -e 's/^  bind_port: .*/  bind_port: 17401/' \
    -e 's/^  peer_address: .*/  peer_address: 10.79.0.1/' -e 's/^  peer_port: .*/  peer_port: 17400/' \
    -e 's/^  auth: blake2b/  auth: blake2b\n  thread_priority: 70/' \
    "$REPO/config/perception.yaml" >"$WORK/perception.yaml"
grep -q "thread_priority: 70" "$WORK/perception.yaml" || fail "could not edit perception.yaml"

camera_args=()
source_args=()
if [ "$MODE" = vo-aicp ]; then
  camera_args=(--camera-stream "$CSTREAM" --camera-size 256x256 --camera-rate 5)
  source_args=(--source "$CSTREAM" --out "$WORK/windows.csv")
fi
chrt -f 85 "$BIN/legato-sim" play --scenario exp1 --config "$WORK/config.yaml" \
  --duration "$SECONDS_TO_PLAY" --imu mems --truth "$WORK/truth.csv" --start-delay 4 --rate "$RATE" \
  --lidar-stream "$LSTREAM" "${camera_args[@]}" >"$WORK/play.out" 2>&1 &
PLAY_PID=$!
PIDS+=("$PLAY_PID")
for _ in $(seq 600); do
  [ -f "$LSTREAM/dataset.yaml" ] && { [ "$MODE" = aicp ] || [ -f "$CSTREAM/dataset.yaml" ]; } && break
  kill -0 "$PLAY_PID" 2>/dev/null || fail "the player stopped: $(cat "$WORK/play.out")"
  sleep 0.5
done
[ -f "$LSTREAM/dataset.yaml" ] || fail "no LIDAR stream after 300 s"
LEGATO="$BIN/legato-alloc-count" start_legato "$WORK/config.yaml" "$WORK/log"
READER_RATE=100 READER_CHRT="chrt -f 65" start_reader "$WORK/config.yaml" "$WORK/reader.csv"
# The perception computer at SCHED_FIFO 60, below both links' threads (test_vo.sh).
ip netns exec "$NS" chrt -f 60 "$BIN/legato-perception" --lidar "$LSTREAM" "${source_args[@]}" \
  --config "$WORK/perception.yaml" --aicp-out "$WORK/sweeps.csv" >"$WORK/perception.out" 2>&1 &
PERCEPTION_PID=$!
PIDS+=("$PERCEPTION_PID")
wait "$PLAY_PID" || fail "the player failed: $(cat "$WORK/play.out")"
cat "$WORK/play.out"
wait "$PERCEPTION_PID" || fail "legato-perception failed: $(tail -5 "$WORK/perception.out")"
settle
stop "$READER_PID" || fail "the state reader failed ($(cat "$WORK/reader.csv.out"))"
stop "$LEGATO_PID" || fail "legato exited with $? ($(tail -5 "$WORK/log/legato.out"))"
grep -v "^legato \[" "$WORK/log/legato.out" || true
cat "$WORK/perception.out"

perc() { sed -n "s/.*$1 \([0-9]*\).*/\1/p" "$WORK/perception.out" | head -1; }
lines=$(perc "lines read")
published=$(sed -n 's/.*LIDAR stream .*: \([0-9]*\) lines published.*/\1/p' "$WORK/play.out")
[ "$lines" = "$published" ] || fail "legato-perception read ${lines:-0} of $published LIDAR lines"
sweeps=$(perc "aicp: sweeps")
aligned=$(perc "aligned")
aicp_sent=$(perc "AICP poses sent")
vo_sent=$(perc "windows sent")
acked=$(perc "acknowledged")
expired=$(perc "expired")
# 30 s at 10 rpm: 10 half-revolutions, less those before legato ran and the reference; eq. 7-9
# refuse 2-3 of the other 8 (as offline: 6 of 9 aligned), the drift checks below judge the rest.
[ "${aligned:-0}" -ge $((SECONDS_TO_PLAY / 10)) ] || fail "only ${aligned:-0} of $sweeps sweeps aligned"
[ "$aicp_sent" = "$aligned" ] || fail "$aligned sweeps aligned, $aicp_sent sent"
sent=$((aicp_sent + ${vo_sent:-0}))
[ "$acked" = "$sent" ] && [ "$expired" = 0 ] \
  || fail "$sent corrections sent, $acked acknowledged, $expired expired"

check_corrections_attached "$WORK/log" "$sent" "corrections"
note "$MODE: $aligned of $sweeps sweeps aligned and sent, ${vo_sent:-0} VO windows; all $sent acknowledged and attached; 0 RT allocations"

check_replay "$WORK/log" "$WORK/replay.out"

"$BIN/legato-sim" hil-compare --truth "$WORK/truth.csv" --estimate "$WORK/reader.csv" \
  --json "$WORK/hil.json"
offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" mems "$WORK/offline.json"
hil=$(json_get "$WORK/hil.json" ddt_xyz)
hil_final=$(json_get "$WORK/hil.json" final_error_m)
offline=$(json_get "$WORK/offline.json" xyz)
offline_final=$(json_get "$WORK/offline.json" translation_final_m)
note "final position error: HIL $MODE $hil_final m, offline IMU-LO $offline_final m"
less "$hil_final" "$(awk -v o="$offline_final" 'BEGIN { print 0.25 * o }')" \
  || fail "with $MODE the final error $hil_final m is not below a quarter of the IMU-LO's $offline_final m"
if [ "$MODE" = aicp ]; then
  OFFLINE_CONFIGS=imu-lo-aicp offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" mems \
    "$WORK/offline_aicp.json"
  offline_aicp=$(json_get "$WORK/offline_aicp.json" xyz)
  note "DDT XYZ: HIL $MODE $hil cm/m, offline IMU-LO-AICP $offline_aicp cm/m, IMU-LO $offline cm/m"
  less "$hil" "$(awk -v o="$offline" 'BEGIN { print 1.1 * o }')" \
    || fail "with $MODE the drift $hil cm/m is worse than the IMU-LO drift $offline cm/m"
else
  note "DDT XYZ: HIL $MODE $hil cm/m, offline IMU-LO $offline cm/m"
  less "$hil" "$(awk -v o="$offline" 'BEGIN { print 0.85 * o }')" \
    || fail "with $MODE the drift $hil cm/m is not below 0.85 of the IMU-LO drift $offline cm/m"
fi

"$BIN/legato" profile "$WORK/log" | tee "$WORK/profile.txt"
note "pass"
