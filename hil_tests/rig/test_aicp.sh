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
# of the offline IMU-LO run's final error (AICP ties the estimate to the first cloud); replayed
# without its corrections (the same inputs) the run ends farther off; and its drift (DDT, 10 s
# windows) is within 1.25 times that replay's (mode aicp: between the sweeps leg odometry drifts
# as before) or below 0.85 of it (mode vo-aicp). An offline IMU-LO-AICP run of the same
# scenario is not made here (about 80 s of the emulated CPU for a figure no check used; `make
# demo` has it).
# The report (report.md): the configurations of Table II on this run's own inputs (IMU-LO and
# IMU-LO-AICP; in mode vo-aicp all four), by `legato replay --without`, the perception computer's
# figures and legato's tick latency profile; with its corrections the replay must end nearer the
# truth than without.
#   test_aicp.sh BIN WORK [aicp|vo-aicp] [SECONDS]
BIN="$1" WORK="$2" MODE="${3:-aicp}" SECONDS_TO_PLAY="${4:-30}"
# The robot at 250 Hz, as in the VO test: under TCG the perception computer's work costs ~30
# times the host's and shares the one CPU with the rig.
HIL_RATE="${HIL_RATE:-250}"
source "$(dirname "$0")/rig_lib.sh"
case "$MODE" in aicp | vo-aicp) ;; *) fail "mode $MODE: aicp or vo-aicp" ;; esac
rm -rf "$WORK" && mkdir -p "$WORK"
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

offline "$WORK/config.yaml" "$SECONDS_TO_PLAY" mems "$WORK/offline.json"
# The player's run, LIDAR lines and (with the VO) camera frames, made before it plays: on the host
# when prepared (scripts/test_hil.sh), else here.
play_args=(--scenario exp1 --config "$WORK/config.yaml" --duration "$SECONDS_TO_PLAY" --imu mems
           --rate "$RATE" --stream-tail 3 --prepared "$RIG_CACHE/play_$MODE")
camera_spec=()
camera_on=0
if [ "$MODE" = vo-aicp ]; then
  camera_spec=(--camera-size 256x256 --camera-rate 5)
  camera_on=1
fi
prepare_play 1 "$camera_on" "${play_args[@]}" "${camera_spec[@]}"
prepared
require_vcan
# The streams on the guest's tmpfs, not on the 9p share (rig_lib.sh, RIG_STAGE).
LSTREAM="$(mktemp -d /tmp/legato_lidar_stream.XXXXXX)"
CSTREAM="$(mktemp -d /tmp/legato_camera_stream.XXXXXX)"
NS=lgt_aicp
aicp_cleanup() {
  cleanup
  ip netns del "$NS" 2>/dev/null || true
  rm -rf "$LSTREAM" "$CSTREAM"
}
trap aicp_cleanup EXIT
perception_netns "$NS" lgtai0 lgtai1 10.79.0

camera_args=()
source_args=()
if [ "$MODE" = vo-aicp ]; then
  camera_args=(--camera-stream "$CSTREAM" "${camera_spec[@]}")
  source_args=(--source "$CSTREAM" --out "$WORK/windows.csv")
fi
chrt -f 85 "$BIN/legato-sim" play "${play_args[@]}" --truth "$WORK/truth.csv" --start-delay 4 \
  --lidar-stream "$LSTREAM" "${camera_args[@]}" >"$WORK/play.out" 2>&1 &
PLAY_PID=$!
PIDS+=("$PLAY_PID")
for _ in $(seq 600); do
  [ -f "$LSTREAM/dataset.yaml" ] && { [ "$MODE" = aicp ] || [ -f "$CSTREAM/dataset.yaml" ]; } && break
  kill -0 "$PLAY_PID" 2>/dev/null || fail "the player stopped: $(cat "$WORK/play.out")"
  sleep 0.5
done
[ -f "$LSTREAM/dataset.yaml" ] || fail "no LIDAR stream after 300 s"
# The stream opens when the player has simulated the run ahead and starts playing it.
playback_uptime=$(cut -d' ' -f1 /proc/uptime)
LEGATO="$BIN/legato-alloc-count" start_legato "$WORK/config.yaml" "$WORK/log"
READER_RATE=100 READER_CHRT="chrt -f 65" start_reader "$WORK/config.yaml" "$WORK/reader.csv"
# The perception computer under SCHED_OTHER (its link thread at FIFO 70 from its config; the AICP
# thread 5 nice levels below the VO): on its own computer it would run under chrt, but here it
# shares the VM's one CPU with the robot, and an alignment at SCHED_FIFO (about 0.8 s in the VM)
# drove the real-time threads past the kernel's RT throttling limit (950 ms of each second):
# every one of them, the player's included, then waits up to 50 ms (late ticks), and the camera
# stream's publisher, at SCHED_OTHER, was starved (the VO dropped a fifth of its frames).
ip netns exec "$NS" "$BIN/legato-perception" --lidar "$LSTREAM" "${source_args[@]}" \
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
# 27 s of LIDAR at 10 rpm (the streams end 3 s before the robot stops, so that the last sweep's
# alignment, up to 2 s in the VM, reaches a ticking legato): 9 half-revolutions, less those
# before legato ran and the reference; eq. 7-9 refuse 2-3 of the rest; the drift checks below
# judge the others.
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
hil=$(json_get "$WORK/hil.json" ddt_xyz)
hil_final=$(json_get "$WORK/hil.json" final_error_m)
offline=$(json_get "$WORK/offline.json" xyz)
offline_final=$(json_get "$WORK/offline.json" translation_final_m)
note "final position error: HIL $MODE $hil_final m, offline IMU-LO $offline_final m"
less "$hil_final" "$(awk -v o="$offline_final" 'BEGIN { print 0.25 * o }')" \
  || fail "with $MODE the final error $hil_final m is not below a quarter of the IMU-LO's $offline_final m"
"$BIN/legato" profile "$WORK/log" | tee "$WORK/profile.txt"

# The report: the configurations of Table II on this run's inputs (legato replay leaving out
# corrections), the perception computer's figures and legato's latency profile, in report.md.
configs=(imu-lo imu-lo-aicp)
[ "$MODE" = vo-aicp ] && configs=(imu-lo imu-lo-vo imu-lo-aicp imu-lo-vo-aicp)
mkdir -p "$WORK/configurations"
{
  echo "# HIL $MODE: exp1, ${SECONDS_TO_PLAY} s at $RATE Hz, MEMS IMU"
  echo
  echo "The estimator on this run's inputs with the corrections it received, and without some"
  echo "(\`legato replay --without\`); what the controller read: DDT XYZ $hil cm/m, final error $hil_final m."
  echo
  configurations_report "$WORK/log" "$WORK/truth.csv" "$WORK/configurations" "${configs[@]}"
  echo
  echo "## The perception computer"
  echo
  echo '```'
  grep -E "^(aicp|vo|link|frames|lidar)" "$WORK/perception.out"
  echo '```'
  echo
  echo "## legato's latency profile"
  echo
  echo '```'
  cat "$WORK/profile.txt"
  echo '```'
  echo
  # The kernel throttles SCHED_FIFO/RR threads that use more than sched_rt_runtime_us of each
  # period (950 ms of 1 s), all of them at once: on the VM's one CPU a late player and a long
  # tick. It says so once per boot; the player's simulation ahead (at SCHED_FIFO 85) can trip it.
  throttled=$(dmesg 2>/dev/null | sed -n 's/^\[ *\([0-9.]*\)\] sched: RT throttling activated.*/\1/p' | head -1)
  if [ -z "$throttled" ]; then
    echo "The kernel's RT throttling was not activated in this boot (dmesg)."
  elif less "$throttled" "$playback_uptime"; then
    echo "The kernel's RT throttling was activated at ${throttled} s of uptime, before this run's playback began (${playback_uptime} s)."
  else
    echo "The kernel's RT throttling was activated at ${throttled} s of uptime, DURING this run's playback (from ${playback_uptime} s)."
  fi
} >"$WORK/report.md" || fail "could not write the report"
cat "$WORK/report.md"
# On the same inputs (the replays above), the corrections must have tied the estimate down: its
# final error below the uncorrected replay's. And the drift: with AICP alone no more than 1.25
# times the uncorrected replay's (over 30 s AICP hardly moves the DDT: each correction pulls the
# height back within a 10 s window, which the window counts, and it varied by 15 % from run to
# run; the 300 s exp1 of `legato-sim run` shows the fall, docs/aicp.md); with the VO too, below
# 0.85 of it.
uncorrected=$(json_get "$WORK/configurations/imu-lo.json" final_error_m)
uncorrected_ddt=$(json_get "$WORK/configurations/imu-lo.json" ddt_xyz)
all=$(json_get "$WORK/configurations/${configs[-1]}.json" final_error_m)
less "$all" "$uncorrected" \
  || fail "replayed with its corrections the run ends $all m off, without them $uncorrected m"
if [ "$MODE" = aicp ]; then
  note "DDT XYZ: HIL $MODE $hil cm/m, this run without its corrections $uncorrected_ddt, offline IMU-LO $offline cm/m"
  less "$hil" "$(awk -v o="$uncorrected_ddt" 'BEGIN { print 1.25 * o }')" \
    || fail "with $MODE the drift $hil cm/m is more than 1.25 times the run's without corrections, $uncorrected_ddt cm/m"
else
  note "DDT XYZ: HIL $MODE $hil cm/m, this run without its corrections $uncorrected_ddt, offline IMU-LO $offline cm/m"
  less "$hil" "$(awk -v o="$uncorrected_ddt" 'BEGIN { print 0.85 * o }')" \
    || fail "with $MODE the drift $hil cm/m is not below 0.85 of the run's without corrections, $uncorrected_ddt cm/m"
fi
note "report: $WORK/report.md"
note "pass"
